#!/bin/bash
# Every evaluation table of the README (EDH/TfD seen and unseen, sanity rows, TATC at three
# commander levels, the ablations, hand-written dialogs, planner accuracy) into DIR (default
# runs/), with timings in DIR/times.txt. Needs the default dataset (`hearth generate`) and
# the built extension (`make build`). About 75 minutes on 2 cores (the few-shot table: 35,
# TATC on all 600 instances at three levels: 20).
set -u
cd "$(dirname "$0")/.."
D=$(.venv/bin/python -c "import hearth.data; print(hearth.data.data_dir())")
R=${1:-runs}
mkdir -p $R
E=".venv/bin/python -m hearth eval --data $D --workers 2 --quiet"
.venv/bin/python -m hearth generate --out $D --quiet > /dev/null
t() { local name=$1; shift; local s=$(date +%s); "$@" > $R/$name.log 2>&1; echo "$name $(( $(date +%s) - s )) s" >> $R/times.txt; }
t jarvis_edh_valid_unseen $E --agent jarvis --benchmark edh --split valid_unseen --out $R/jarvis_edh_valid_unseen
t jarvis_edh_valid_seen $E --agent jarvis --benchmark edh --split valid_seen --out $R/jarvis_edh_valid_seen
t jarvis_tfd_valid_seen $E --agent jarvis --benchmark tfd --split valid_seen --out $R/jarvis_tfd_valid_seen
t jarvis_tfd_valid_unseen $E --agent jarvis --benchmark tfd --split valid_unseen --out $R/jarvis_tfd_valid_unseen
for a in expert random; do
  t ${a}_edh_valid_unseen $E --agent $a --benchmark edh --split valid_unseen --out $R/${a}_edh_valid_unseen
  t ${a}_tfd_valid_unseen $E --agent $a --benchmark tfd --split valid_unseen --out $R/${a}_tfd_valid_unseen
done
for l in full no_segmentation no_location; do
  t jarvis_tatc_$l $E --agent jarvis --benchmark tatc --split valid_unseen --commander-info $l --out $R/jarvis_tatc_$l
done
t expert_tatc_full $E --agent expert --benchmark tatc --split valid_unseen --limit 120 --out $R/expert_tatc_full
for ab in ideal_executor gt_subgoals gt_subgoals_oracle_success no_exploration no_commonsense; do
  t jarvis_edh_abl_$ab $E --agent jarvis --benchmark edh --split valid_unseen --ablation $ab --limit 300 --out $R/jarvis_edh_abl_$ab
done
t jarvis_edh_valid_unseen_300 $E --agent jarvis --benchmark edh --split valid_unseen --limit 300 --out $R/jarvis_edh_valid_unseen_300
for d in human human-generated human-heldout human-heldout-generated; do
  t jarvis_tfd_$d $E --agent jarvis --benchmark tfd --split valid_unseen --dialogs $d --out $R/jarvis_tfd_$d
done
t planner .venv/bin/python -m hearth planner --split valid_unseen --data $D
# Table 1 (few-shot): trains the few-shot E.T. (about 10 min) and planners (7 min), evaluates on
# the first 300 instances. The learned planner's rows: scripts/run_planner.sh.
t fewshot .venv/bin/python -m hearth fewshot --out $R/fewshot --limit 300 --workers 2 --data $D --quiet
echo done >> $R/times.txt
