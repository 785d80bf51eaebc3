#!/bin/bash
# The module table (the JARVIS paper's Table 4) with the Goal Transformer row: JARVIS
# (lexicon planner, oracle perception) as it is, with the language planner's subgoals
# carried out by the ideal executor, with ground-truth subgoals (and oracle success), with
# the shipped Goal Transformer, with random exploration and without task-level common sense,
# on EDH valid_unseen (first 300) and TfD valid_unseen (first 100); then the table. Into DIR
# (default runs/module_tables), timings in DIR/times.txt. About 15 minutes on 2 cores.
set -u
cd "$(dirname "$0")/.."
D=$(.venv/bin/python -c "import hearth.data; print(hearth.data.data_dir())")
R=${1:-runs/module_tables}
mkdir -p $R
E=".venv/bin/python -m hearth eval --data $D --workers 2 --quiet --agent jarvis"
t() { local name=$1; shift; local s=$(date +%s); "$@" > $R/$name.log 2>&1; echo "$name $(( $(date +%s) - s )) s" >> $R/times.txt; }
for B in edh tfd; do
  L=$([ $B = edh ] && echo 300 || echo 100)
  A="--benchmark $B --split valid_unseen --limit $L"
  t full_$B $E $A --out $R/full_$B
  for X in ideal_executor gt_subgoals gt_subgoals_oracle_success no_exploration no_commonsense; do
    t ${X}_$B $E $A --ablation $X --out $R/${X}_$B
  done
  t goal_transformer_$B $E $A --explorer goal_transformer --out $R/goal_transformer_$B
done
.venv/bin/python -m hearth.learn.tables $R --table 4 > $R/table4.md
echo done >> $R/times.txt
