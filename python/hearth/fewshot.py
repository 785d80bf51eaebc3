"""``hearth fewshot``: the few-shot comparison of the JARVIS paper (its Table 1) in one command.

It draws the few-shot subset (``per_family`` train games of each of the 12 task families,
seeded: :func:`hearth.learn.fewshot_subset`), trains every learned policy on it (E.T., on
the subset's EDH instances, with ``python -m hearth.train.et``), evaluates the learned
policies trained on all data (the checkpoint given, by default the shipped E.T.), their
few-shot versions and JARVIS on EDH and TfD valid_seen and valid_unseen with ``hearth
eval``'s evaluator, and writes ``table1.md``, ``table1.json`` and ``table1.png``. Both E.T.
models are trained on EDH instances and play TfD too (a TfD episode is an EDH episode with
the whole dialog and no history).

JARVIS's learned module is its language planner: the full-data row uses the shipped
planners (``--jarvis-planner``, default ``learned``), the few-shot row planners trained
here on the subset (``python -m hearth.train.planner --per-family N``, EDH and TfD, into
``planner_fewshot/``). Its perception is ``--jarvis-perception`` (default the oracle):
with a learned one (``learned``, ``gt_depth``, ``gt_seg``) the full-data row uses the
shipped network and the few-shot row one trained here on the subset's frames
(``python -m hearth.train.perception --per-family N``, into ``perception_fewshot/``), in
the same mode. Its explorer is ``--jarvis-explorer`` (default the frontier one): with
``goal_transformer`` the full-data row uses the shipped Goal Transformer and the few-shot
row one trained here on the subset (``python -m hearth.train.goal_transformer
--per-family N`` over the encoder of a few-shot perception network, trained here too), as
the table notes.

Everything lands under ``OUT``: ``subset.json`` (the drawn game ids), ``et_fewshot/``
(checkpoint and curve; the checkpoint names the game ids it saw) and
``eval/<row>_<bench>_<split>/`` (``hearth eval`` folders). A rerun reuses what is there,
so an interrupted run resumes; the same command and seed give the same subset and, on
the same machine, the same numbers (training runs a fixed number of epochs and is
deterministic on the CPU).
"""

from __future__ import annotations

import argparse
import io
import json
import os
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from hearth import data
from hearth import evaluation as ev
from hearth._core import DatasetError, InvalidOptionError

#: The benchmarks and splits of the table.
BENCHMARKS = ("edh", "tfd")
SPLITS = ("valid_seen", "valid_unseen")
#: The paper's Table 1 (JARVIS paper, TEACh validation), SR [TLW] in %, for reference.
PAPER = {
    ("E.T.", "full"): {"edh": ("8.4-10.2", "6.1-7.8"), "tfd": ("1.0", "0.5")},
    ("E.T.", "few-shot"): {"edh": ("6.1 [1.0]", "6.0 [0.9]"), "tfd": ("0.0", "0.0")},
    ("JARVIS", "full"): {"edh": ("15.1 [3.3]", "15.8 [2.6]"), "tfd": ("1.7 [0.2]", "1.8 [0.3]")},
    ("JARVIS", "few-shot"): {
        "edh": ("10.7 [1.5]", "13.7 [1.7]"),
        "tfd": ("0.6 [0.0]", "0.3 [0.0]"),
    },
}


def _atomic_json(path: Path, obj: Any) -> None:
    data.atomic_write(path, json.dumps(obj, indent=1, sort_keys=True) + "\n")


def _subset(out: Path, per_family: int, seed: int, dataset: Any) -> list[str]:
    from hearth.learn import fewshot_subset, manifest_sha256

    ids = fewshot_subset("train", per_family=per_family, seed=seed, data=dataset)
    record = {
        "per_family": per_family,
        "seed": seed,
        "dataset": data.DATASET_VERSION,
        "manifest_sha256": manifest_sha256(dataset),
        "games": ids,
    }
    path = out / "subset.json"
    if path.exists():
        old = json.loads(path.read_text(encoding="utf-8"))
        if old != record:
            raise DatasetError(
                f"{path} holds another few-shot draw (per_family/seed/dataset differ); "
                "use a new --out folder"
            )
    else:
        _atomic_json(path, record)
    return ids


#: Few-shot training of E.T.: a fixed number of epochs (no time limit, so it is reproducible).
TRAIN_ARGS = ("--epochs", "20")
#: Few-shot training of the planners (a fixed number of epochs).
PLANNER_ARGS = ("--epochs", "40", "--no-measure")


def _train_planners(
    out: Path, per_family: int, seed: int, dataset: Any, planner_args: Sequence[str]
) -> Path:
    folder = out / "planner_fewshot"
    from hearth.train import planner as train_planner

    for bench in BENCHMARKS:
        if (folder / f"planner_{bench}" / "manifest.json").exists():
            continue
        argv = ["--benchmark", bench, "--per-family", str(per_family), "--seed", str(seed)]
        argv += ["--out", str(folder), "--quiet", *PLANNER_ARGS, *planner_args]
        if dataset is not None:
            argv += ["--data", str(dataset)]
        code = train_planner.main(argv)
        if code != 0:
            raise DatasetError(f"few-shot planner training failed (exit {code}); see {folder}")
    return folder


#: Few-shot training of the perception network (a fixed number of epochs).
PERCEPTION_ARGS = ("--epochs", "6", "--grid", "0", "--cache", "none")


def _train_perception(
    out: Path, per_family: int, seed: int, dataset: Any, perception_args: Sequence[str]
) -> Path:
    folder = out / "perception_fewshot"
    if (folder / "perception" / "manifest.json").exists():
        return folder / "perception"
    from hearth.train import perception as train_perception

    argv = ["--per-family", str(per_family), "--seed", str(seed), "--out", str(folder)]
    argv += ["--quiet", *PERCEPTION_ARGS, *perception_args]
    if dataset is not None:
        argv += ["--data", str(dataset)]
    code = train_perception.main(argv)
    if code != 0:
        raise DatasetError(f"few-shot perception training failed (exit {code}); see {folder}")
    return folder / "perception"


#: Few-shot training of the Goal Transformer (a fixed number of epochs).
GOAL_ARGS = ("--epochs", "6")


def _train_goal(
    out: Path, per_family: int, seed: int, dataset: Any, perception: Path, args: Sequence[str]
) -> Path:
    folder = out / "goal_transformer_fewshot"
    if (folder / "goal_transformer" / "manifest.json").exists():
        return folder / "goal_transformer"
    from hearth.train import goal_transformer as train_goal

    argv = ["--per-family", str(per_family), "--seed", str(seed), "--out", str(folder)]
    argv += ["--perception", str(perception), "--quiet", *GOAL_ARGS, *args]
    if dataset is not None:
        argv += ["--data", str(dataset)]
    code = train_goal.main(argv)
    if code != 0:
        raise DatasetError(f"few-shot Goal Transformer training failed (exit {code}); see {folder}")
    return folder / "goal_transformer"


def _train_et(
    out: Path, per_family: int, seed: int, dataset: Any, train_args: Sequence[str]
) -> Path:
    folder = out / "et_fewshot"
    ckpt = folder / "et.pt"
    if ckpt.exists():
        return ckpt
    from hearth.train import et as train_et

    argv = ["--benchmark", "edh", "--per-family", str(per_family), "--seed", str(seed)]
    argv += ["--out", str(folder), *TRAIN_ARGS, *train_args]
    if dataset is not None:
        argv += ["--data", str(dataset)]
    code = train_et.main(argv)
    if code != 0 or not ckpt.exists():
        raise DatasetError(f"few-shot E.T. training failed (exit {code}); see {folder}")
    return ckpt


def _row_cells(s: dict[str, Any]) -> dict[str, float]:
    o = s["overall"]
    return {k: float(o[k]) for k in ("sr", "tlw_sr", "gc", "tlw_gc")} | {"n": int(o["n"])}


def run(
    out: str | os.PathLike[str],
    *,
    per_family: int = 10,
    seed: int = 0,
    limit: int | None = None,
    workers: int = 0,
    full: str | None = None,
    train_args: Sequence[str] = (),
    dataset: str | os.PathLike[str] | None = None,
    progress: bool = True,
    jarvis_planner: str = "learned",
    planner_args: Sequence[str] = (),
    jarvis_perception: str = "oracle",
    perception_args: Sequence[str] = (),
    jarvis_explorer: str = "frontier",
    goal_args: Sequence[str] = (),
) -> dict[str, Any]:
    """Runs the few-shot comparison into `out`; returns the table as a dict.

    Args:
        out: the output folder (resumed if it exists).
        per_family: train games per task family in the few-shot subset.
        seed: the subset draw's seed and the training seed.
        limit: evaluate only the first `limit` instances of each split.
        workers: evaluation workers (0: one per core).
        full: the full-data E.T. checkpoint (default: the shipped one, ``--agent et``).
        train_args: extra arguments of ``python -m hearth.train.et`` for the few-shot
            training, after :data:`TRAIN_ARGS` (e.g. ``["--epochs", "5"]``).
        dataset: a dataset folder (default: the cache).
        progress: progress bars.
        jarvis_planner: the full-data JARVIS's planner ("learned": the shipped ones,
            "learned:DIR", or "lexicon").
        planner_args: extra arguments of ``python -m hearth.train.planner`` for the
            few-shot planners, after :data:`PLANNER_ARGS`.
        jarvis_perception: JARVIS's perception ("oracle", or a learned mode: "learned",
            "gt_depth", "gt_seg"; the few-shot row trains its own network).
        perception_args: extra arguments of ``python -m hearth.train.perception`` for the
            few-shot network, after :data:`PERCEPTION_ARGS`.
        jarvis_explorer: JARVIS's explorer ("frontier", "goal_transformer" or
            "goal_transformer:DIR"; the few-shot row trains its own).
        goal_args: extra arguments of ``python -m hearth.train.goal_transformer`` for the
            few-shot Goal Transformer, after :data:`GOAL_ARGS`.
    """
    if per_family < 1:
        raise InvalidOptionError("per_family must be a positive number of games")
    if limit is not None and limit < 1:
        raise InvalidOptionError("limit must be a positive number of instances")
    mode = jarvis_perception.partition(":")[0]
    if mode not in ("oracle", "learned", "gt_depth", "gt_seg"):
        raise InvalidOptionError(
            f"unknown perception {jarvis_perception!r}: expected oracle, learned, learned:DIR, "
            "gt_depth or gt_seg"
        )
    learned_explorer = jarvis_explorer.partition(":")[0] == "goal_transformer"
    if jarvis_explorer != "frontier" and not learned_explorer:
        raise InvalidOptionError(
            f"unknown explorer {jarvis_explorer!r}: expected frontier, goal_transformer or "
            "goal_transformer:DIR"
        )
    full_agent = "et" if full is None else str(full)
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    t0 = time.monotonic()
    games = _subset(folder, per_family, seed, dataset)
    timings: dict[str, float] = {}
    t = time.monotonic()
    few = str(_train_et(folder, per_family, seed, dataset, train_args))
    timings["train et_fewshot"] = time.monotonic() - t
    t = time.monotonic()
    few_planner = f"learned:{_train_planners(folder, per_family, seed, dataset, planner_args)}"
    timings["train planner_fewshot"] = time.monotonic() - t
    few_perception, few_explorer = "oracle", "frontier"
    if mode != "oracle" or learned_explorer:
        t = time.monotonic()
        seeing = _train_perception(folder, per_family, seed, dataset, perception_args)
        timings["train perception_fewshot"] = time.monotonic() - t
        if mode != "oracle":
            few_perception = f"{mode}:{seeing}"
        if learned_explorer:
            t = time.monotonic()
            goal = _train_goal(folder, per_family, seed, dataset, seeing, goal_args)
            few_explorer = f"goal_transformer:{goal}"
            timings["train goal_transformer_fewshot"] = time.monotonic() - t
    rows: list[dict[str, Any]] = []
    plan = [
        ("E.T.", "full", full_agent, "lexicon", "oracle", "frontier"),
        ("E.T.", "few-shot", few, "lexicon", "oracle", "frontier"),
        ("JARVIS", "full", "jarvis", jarvis_planner, jarvis_perception, jarvis_explorer),
        ("JARVIS", "few-shot", "jarvis", few_planner, few_perception, few_explorer),
    ]
    results: dict[tuple[str, str], dict[str, Any]] = {}
    for model, regime, agent, planner, perception, explorer in plan:
        cells: dict[str, Any] = {}
        for bench in BENCHMARKS:
            for split in SPLITS:
                name = f"{model.replace('.', '').lower()}_{regime.replace('-', '')}"
                target = folder / "eval" / f"{name}_{bench}_{split}"
                t = time.monotonic()
                s = ev.run(agent, bench, split, target, limit=limit, workers=workers,
                           seed=seed, dataset=dataset, progress=progress,
                           planner=planner, perception=perception,
                           explorer=explorer)  # fmt: skip
                timings[f"eval {name} {bench} {split}"] = time.monotonic() - t
                cells[f"{bench} {split}"] = _row_cells(s) | {"folder": str(target)}
        results[(model, regime)] = cells
    for (model, regime), cells in results.items():
        rows.append({"model": model, "regime": regime, "cells": cells})
    table = {
        "per_family": per_family,
        "seed": seed,
        "limit": limit,
        "subset_games": len(games),
        "dataset": data.DATASET_VERSION,
        "rows": rows,
        "notes": {
            "JARVIS": f"learned language planner (full: {jarvis_planner}; few-shot: trained "
            "on the subset), "
            + (
                "oracle perception"
                if mode == "oracle"
                else f"{mode} perception (full: {jarvis_perception}; few-shot: trained on the "
                "subset's frames)"
            )
            + (
                ", frontier exploration."
                if not learned_explorer
                else f", Goal Transformer exploration (full: {jarvis_explorer}; few-shot: "
                "trained on the subset)."
            ),
        },
        "jarvis_planner": jarvis_planner,
        "jarvis_perception": jarvis_perception,
        "jarvis_explorer": jarvis_explorer,
        "drop": _drops(results),
        "timings_s": {k: round(v, 1) for k, v in timings.items()},
        "total_s": round(time.monotonic() - t0, 1),
    }
    _atomic_json(folder / "table1.json", table)
    data.atomic_write(folder / "table1.md", render(table) + "\n")
    plot(table, folder / "table1.png")
    return table


def _drops(results: dict[tuple[str, str], dict[str, Any]]) -> dict[str, dict[str, float]]:
    """Full-data SR minus few-shot SR per model and column (the paper's finding: E.T.
    loses more than JARVIS)."""
    out: dict[str, dict[str, float]] = {}
    for model in ("E.T.", "JARVIS"):
        f, s = results[(model, "full")], results[(model, "few-shot")]
        out[model] = {col: f[col]["sr"] - s[col]["sr"] for col in f}
    return out


def _pct(x: float) -> str:
    return f"{100 * x:.1f}"


def render(table: dict[str, Any]) -> str:
    """Table 1 as Markdown: SR [TLW] and GC [TLW] per benchmark and split, the paper's
    numbers beside, and the full minus few-shot drop."""
    cols = [f"{b} {s}" for b in BENCHMARKS for s in SPLITS]
    head = " | ".join(f"{c.upper().replace('VALID_', '')} SR [TLW] / GC [TLW]" for c in cols)
    lim = f"first {table['limit']} instances of each split" if table["limit"] else "whole splits"
    out = [
        f"# Few-shot comparison ({table['per_family']} train games per family, seed "
        f"{table['seed']}; {table['subset_games']} games; {lim}; dataset {table['dataset']})",
        "",
        f"| model | data | {head} |",
        "|---|---|" + "---|" * len(cols),
    ]
    for r in table["rows"]:
        cells = []
        for c in cols:
            v = r["cells"][c]
            cells.append(
                f"{_pct(v['sr'])} [{_pct(v['tlw_sr'])}] / {_pct(v['gc'])} [{_pct(v['tlw_gc'])}]"
            )
        out.append(f"| {r['model']} | {r['regime']} | " + " | ".join(cells) + " |")
    for k, v in table.get("notes", {}).items():
        out += ["", f"{k}: {v}"]
    out += ["", "Published (JARVIS paper, TEACh validation, SR [TLW]):", ""]
    out.append("| model | data | EDH SEEN | EDH UNSEEN | TFD SEEN | TFD UNSEEN |")
    out.append("|---|---|---|---|---|---|")
    for (model, regime), v in PAPER.items():
        out.append(f"| {model} | {regime} | {' | '.join((*v['edh'], *v['tfd']))} |")
    out += ["", "SR drop, full data minus few-shot (points):", ""]
    out.append("| model | " + " | ".join(cols) + " |")
    out.append("|---|" + "---:|" * len(cols))
    for model, d in table["drop"].items():
        out.append(f"| {model} | " + " | ".join(f"{100 * d[c]:.1f}" for c in cols) + " |")
    return "\n".join(out)


def plot(table: dict[str, Any], path: Path) -> Path:
    """A bar chart of SR per column for every row (needs matplotlib)."""
    try:
        import matplotlib
    except ImportError:
        raise DatasetError("the few-shot chart needs matplotlib: pip install matplotlib") from None

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cols = [f"{b} {s}" for b in BENCHMARKS for s in SPLITS]
    rows = table["rows"]
    fig, ax = plt.subplots(figsize=(8, 4))
    width = 0.8 / len(rows)
    for i, r in enumerate(rows):
        ys = [100 * r["cells"][c]["sr"] for c in cols]
        ax.bar([j + i * width for j in range(len(cols))], ys, width,
               label=f"{r['model']} {r['regime']}")  # fmt: skip
    ax.set_xticks([j + 0.4 - width / 2 for j in range(len(cols))])
    ax.set_xticklabels(cols)
    ax.set_ylabel("SR (%)")
    ax.set_title(f"Full data vs few-shot ({table['per_family']} games per family)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    plt.close(fig)
    return data.atomic_write(path, buf.getvalue())


def cmd_fewshot(args: argparse.Namespace) -> int:
    """Runs ``hearth fewshot``."""
    table = run(
        args.out,
        per_family=args.per_family,
        seed=args.seed,
        limit=args.limit,
        workers=args.workers,
        full=args.full,
        train_args=args.train_args.split() if args.train_args else (),
        dataset=args.data,
        progress=not args.quiet,
        jarvis_planner=args.jarvis_planner,
        planner_args=args.planner_args.split() if args.planner_args else (),
        jarvis_perception=args.jarvis_perception,
        perception_args=args.perception_args.split() if args.perception_args else (),
        jarvis_explorer=args.jarvis_explorer,
        goal_args=args.goal_args.split() if args.goal_args else (),
    )
    print(render(table))
    print()
    print(f"table in {Path(args.out) / 'table1.md'} ({table['total_s']:.0f} s)")
    return 0


def add_parser(sub: Any) -> None:
    """Adds ``fewshot`` to the subcommands."""
    f = sub.add_parser("fewshot", help="the paper's few-shot comparison (Table 1)")
    f.add_argument("--out", required=True, help="output folder (resumed if it exists)")
    f.add_argument("--per-family", type=int, default=10, help="train games per family")
    f.add_argument("--seed", type=int, default=0, help="subset draw and training seed")
    f.add_argument("--limit", type=int, help="only the first N instances of each split")
    f.add_argument("--workers", type=int, default=0, help="evaluation workers")
    f.add_argument(
        "--full", metavar="CHECKPOINT", help="the full-data E.T. (default: the shipped one)"
    )
    f.add_argument(
        "--train-args",
        help='extra arguments of python -m hearth.train.et, e.g. "--epochs 5"',
    )
    f.add_argument(
        "--jarvis-planner",
        default="learned",
        metavar="PLANNER",
        help="the full-data JARVIS's planner: learned (default), learned:DIR or lexicon",
    )
    f.add_argument(
        "--jarvis-perception",
        default="oracle",
        metavar="PERCEPTION",
        help="JARVIS's perception: oracle (default), learned, gt_depth or gt_seg (the few-shot "
        "row trains its own network on the subset)",
    )
    f.add_argument(
        "--jarvis-explorer",
        default="frontier",
        metavar="EXPLORER",
        help="JARVIS's explorer: frontier (default) or goal_transformer[:DIR] (the few-shot "
        "row trains its own on the subset)",
    )
    f.add_argument(
        "--goal-args",
        help='extra arguments of python -m hearth.train.goal_transformer, e.g. "--epochs 2"',
    )
    f.add_argument(
        "--perception-args",
        help='extra arguments of python -m hearth.train.perception, e.g. "--epochs 2"',
    )
    f.add_argument(
        "--planner-args",
        help='extra arguments of python -m hearth.train.planner, e.g. "--epochs 5"',
    )
    f.add_argument("--data", help="dataset folder (default: the cache; generated if missing)")
    f.add_argument("--quiet", action="store_true", help="no progress bars")
    f.set_defaults(func=cmd_fewshot)
