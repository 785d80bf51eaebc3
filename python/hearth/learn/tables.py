"""The JARVIS paper's perception table (Table 3) and module table (Table 4) from ``hearth
eval`` folders.

``python -m hearth.learn.tables DIR [--table 3|4]`` reads ``DIR/<row>_<benchmark>/``
(benchmark ``edh`` or ``tfd``; rows :data:`TABLE3` as ``scripts/run_perception.sh`` writes
them, :data:`TABLE4` as ``scripts/run_modules.sh`` does) and prints, in Markdown, SR [TLW]
and GC [TLW] per row, the failed actions per episode by reason category, and the
evaluator's wall time per step.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

#: Table 3 rows: folder prefix, what is learned.
TABLE3 = (
    ("oracle", "GT seg + GT depth"),
    ("gt_depth", "learned seg + GT depth"),
    ("gt_seg", "GT seg + learned depth"),
    ("learned", "learned seg + learned depth"),
)
#: Table 4 rows: folder prefix, the module ablated.
TABLE4 = (
    ("full", "JARVIS (frontier explorer)"),
    ("ideal_executor", "language planner + ideal executor"),
    ("gt_subgoals", "ground-truth subgoals"),
    ("gt_subgoals_oracle_success", "ground-truth subgoals + oracle success"),
    ("goal_transformer", "Goal Transformer explorer"),
    ("no_exploration", "random explorer (no Goal Transformer)"),
    ("no_commonsense", "no task-level common sense"),
)


def _summary(folder: Path) -> dict[str, Any] | None:
    path = folder / "summary.json"
    return json.loads(path.read_text()) if path.exists() else None


def _cell(s: dict[str, Any] | None) -> str:
    if s is None:
        return "- | -"
    o = {k: 100 * v for k, v in s["overall"].items() if k in ("sr", "tlw_sr", "gc", "tlw_gc")}
    return f"{o['sr']:.1f} [{o['tlw_sr']:.1f}] | {o['gc']:.1f} [{o['tlw_gc']:.1f}]"


def render(root: str | Path, rows: Sequence[tuple[str, str]] = TABLE3) -> str:
    """The tables, in Markdown."""
    root = Path(root)
    sums = {(p, b): _summary(root / f"{p}_{b}") for p, _ in rows for b in ("edh", "tfd")}
    head = "perception" if rows is TABLE3 else "JARVIS"
    n = {b: next((s["overall"]["n"] for (_, bb), s in sums.items() if bb == b and s), 0)
         for b in ("edh", "tfd")}  # fmt: skip
    out = [
        f"| {head} | EDH SR [TLW] (n={n['edh']}) | EDH GC [TLW] | "
        f"TfD SR [TLW] (n={n['tfd']}) | TfD GC [TLW] |",
        "|---|---:|---:|---:|---:|",
    ]
    for p, name in rows:
        if sums[(p, "edh")] is None and sums[(p, "tfd")] is None:
            continue
        out.append(f"| {name} | {_cell(sums[(p, 'edh')])} | {_cell(sums[(p, 'tfd')])} |")
    cats: dict[str, None] = {}
    for s in sums.values():
        for v in (s or {}).get("failure_reasons", {}).values():
            cats.setdefault(v["category"], None)
    out += [
        "",
        "Failed actions per episode by reason (EDH and TfD together), and evaluator time per step",
        "",
        f"| {head} | " + " | ".join(cats) + " | all | ms/step |",
        "|---|" + "---:|" * (len(cats) + 2),
    ]
    for p, name in rows:
        both = [s for b in ("edh", "tfd") if (s := sums[(p, b)]) is not None]
        if not both:
            continue
        eps = sum(s["overall"]["n"] for s in both)
        per = dict.fromkeys(cats, 0)
        for s in both:
            for v in s["failure_reasons"].values():
                per[v["category"]] += v["count"]
        steps = sum(s["mean_steps"] * s["overall"]["n"] for s in both)
        ms = 1000 * sum(s["wall_s"] for s in both) / max(steps, 1)
        cells = " | ".join(f"{per[c] / eps:.2f}" for c in cats)
        out.append(f"| {name} | {cells} | {sum(per.values()) / eps:.2f} | {ms:.1f} |")
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    """Prints the tables of the folder named on the command line."""
    p = argparse.ArgumentParser(prog="python -m hearth.learn.tables", description=__doc__)
    p.add_argument("dir", help="folder of hearth eval folders")
    p.add_argument("--table", type=int, choices=(3, 4), default=3)
    args = p.parse_args(argv)
    print(render(args.dir, TABLE3 if args.table == 3 else TABLE4))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
