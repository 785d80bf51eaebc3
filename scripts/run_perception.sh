#!/bin/bash
# The perception table (the JARVIS paper's Table 3): JARVIS (lexicon planner, frontier
# explorer) with true depth and segmentation, learned segmentation + true depth, true
# segmentation + learned depth, and both learned, on EDH valid_unseen (first 300) and TfD
# valid_unseen (first 100); then the table with failure reasons and the per-step timing.
# Into DIR (default runs/perception_tables), timings in DIR/times.txt. Needs the default
# dataset, the built extension and the shipped perception network. About 25 minutes on 2 cores.
set -u
cd "$(dirname "$0")/.."
D=$(.venv/bin/python -c "import hearth.data; print(hearth.data.data_dir())")
R=${1:-runs/perception_tables}
mkdir -p $R
E=".venv/bin/python -m hearth eval --data $D --workers 2 --quiet --agent jarvis"
t() { local name=$1; shift; local s=$(date +%s); "$@" > $R/$name.log 2>&1; echo "$name $(( $(date +%s) - s )) s" >> $R/times.txt; }
for P in oracle gt_depth gt_seg learned; do
  t ${P}_edh $E --perception $P --benchmark edh --split valid_unseen --limit 300 --out $R/${P}_edh
  t ${P}_tfd $E --perception $P --benchmark tfd --split valid_unseen --limit 100 --out $R/${P}_tfd
done
.venv/bin/python -m hearth.learn.tables $R --table 3 > $R/table3.md
echo done >> $R/times.txt
