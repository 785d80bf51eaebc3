#!/bin/bash
# JARVIS with the lexicon planner and with the learned planner, side by side: EDH and TfD
# valid_unseen (whole splits), the hand-written dialogs (all, held out, and the same
# instances with generated dialogs), the planner + ideal executor row (first 300 EDH), and
# the planner-accuracy tables. Into DIR (default runs/planner_tables), timings in
# DIR/times.txt. Needs the default dataset and the built extension. About 30 minutes on 2 cores.
set -u
cd "$(dirname "$0")/.."
D=$(.venv/bin/python -c "import hearth.data; print(hearth.data.data_dir())")
R=${1:-runs/planner_tables}
mkdir -p $R
E=".venv/bin/python -m hearth eval --data $D --workers 2 --quiet --agent jarvis"
t() { local name=$1; shift; local s=$(date +%s); "$@" > $R/$name.log 2>&1; echo "$name $(( $(date +%s) - s )) s" >> $R/times.txt; }
for P in lexicon learned; do
  t ${P}_edh $E --planner $P --benchmark edh --split valid_unseen --out $R/${P}_edh
  t ${P}_tfd $E --planner $P --benchmark tfd --split valid_unseen --out $R/${P}_tfd
  for d in human human-heldout human-generated; do
    t ${P}_tfd_$d $E --planner $P --benchmark tfd --split valid_unseen --dialogs $d --out $R/${P}_tfd_$d
  done
  t ${P}_edh_ideal $E --planner $P --benchmark edh --split valid_unseen --ablation ideal_executor --limit 300 --out $R/${P}_edh_ideal
done
t planner .venv/bin/python -m hearth planner --split valid_unseen --data $D --planner learned
echo done >> $R/times.txt
