"""``hearth eval`` and ``hearth report``.

``hearth eval`` runs an agent on a benchmark split (see :mod:`hearth.evaluation`)
and prints the paper's tables; ``hearth report DIR...`` puts several runs side by
side (Markdown, and bar charts with ``--plots`` when matplotlib is installed).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

from hearth import data, ray_backend
from hearth import evaluation as evaluate
from hearth._core import DatasetError, InvalidOptionError


def cmd_eval(args: argparse.Namespace) -> int:
    """Runs ``hearth eval``."""
    t0 = time.monotonic()
    if args.follower is not None:
        if args.agent is not None and args.agent != args.follower:
            raise InvalidOptionError("--follower stands for --agent: give one of them")
        if args.benchmark != "tatc":
            raise InvalidOptionError("--follower is for --benchmark tatc (elsewhere use --agent)")
        args.agent = args.follower
    if args.agent is None:
        raise InvalidOptionError("give the agent: --agent AGENT (or --follower for TATC)")
    if args.commander != "oracle" and args.benchmark != "tatc":
        raise InvalidOptionError("--commander is for --benchmark tatc")
    summary = evaluate.run(
        args.agent,
        args.benchmark,
        args.split,
        args.out,
        limit=args.limit,
        workers=args.workers,
        seed=args.seed,
        ablation=args.ablation,
        commander=args.commander_info,
        dialogs=args.dialogs,
        dataset=args.data,
        progress=not args.quiet,
        planner=args.planner,
        perception=args.perception,
        explorer=args.explorer,
        commander_policy=args.commander,
        backend=args.backend,
        address=args.address,
    )
    print(evaluate.render_summary(summary))
    print()
    print(f"results in {args.out} ({time.monotonic() - t0:.1f} s)")
    return 0


def _load_summary(folder: str) -> dict[str, Any]:
    path = Path(folder) / "summary.json"
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise DatasetError(f"{path}: missing (is {folder} a `hearth eval --out` folder?)") from None
    except json.JSONDecodeError as e:
        raise DatasetError(f"{path}: not valid JSON ({e})") from None


def _label(s: dict[str, Any]) -> str:
    c = s["config"]
    tail = f" ({c['ablation']})" if c["ablation"] else ""
    for k in evaluate.LEARNED_MODULES:
        if c.get(k):
            tail += f" [{k}: {c[k]}]"
    if c.get("dialogs", "generated") != "generated":
        tail += f" [{c['dialogs']} dialogs]"
    if c.get("commander"):
        tail += f" [{c['commander']}]"
    return f"{c['agent']}{tail} {c['benchmark']} {c['split']}"


def report(folders: list[str]) -> str:
    """Markdown comparing several evaluation summaries."""
    runs = [_load_summary(f) for f in folders]
    pct = evaluate._pct
    out = ["| run | n | crashed | SR [TLW] | GC [TLW] |", "|---|---:|---:|---|---|"]
    for s in runs:
        o = s["overall"]
        out.append(
            f"| {_label(s)} | {o['n']} | {s.get('crashed', 0)} "
            f"| {pct(o['sr'])} [{pct(o['tlw_sr'])}] | {pct(o['gc'])} [{pct(o['tlw_gc'])}] |"
        )
    families = sorted({f for s in runs for f in s["by_family"]})
    out += ["", "SR per task family", ""]
    out.append("| family | " + " | ".join(_label(s) for s in runs) + " |")
    out.append("|---|" + "---:|" * len(runs))
    for fam in families:
        cells = [pct(s["by_family"][fam]["sr"]) if fam in s["by_family"] else "-" for s in runs]
        out.append(f"| {fam} | " + " | ".join(cells) + " |")
    reasons = sorted({r for s in runs for r in s["failure_reasons"]})
    out += ["", "Failure reasons (share of failed actions, %)", ""]
    out.append("| reason | " + " | ".join(_label(s) for s in runs) + " |")
    out.append("|---|" + "---:|" * len(runs))
    for r in reasons:
        cells = [
            pct(s["failure_reasons"][r]["share"]) if r in s["failure_reasons"] else "-"
            for s in runs
        ]
        out.append(f"| {r} | " + " | ".join(cells) + " |")
    return "\n".join(out)


def plots(folders: list[str], out: Path) -> list[Path]:
    """Bar charts (SR per family, failure reasons) as PNGs; needs matplotlib."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise DatasetError("--plots needs matplotlib: pip install matplotlib") from None
    runs = [_load_summary(f) for f in folders]
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for key, title, name in (
        ("by_family", "Success rate per task family (%)", "sr_per_family.png"),
        ("failure_reasons", "Failure reasons (% of failed actions)", "failure_reasons.png"),
    ):
        cats = sorted({c for s in runs for c in s[key]})
        fig, ax = plt.subplots(figsize=(min(16, max(6, 0.25 * len(cats) * len(runs))), 5))
        width = 0.8 / max(len(runs), 1)
        for i, s in enumerate(runs):
            field = "sr" if key == "by_family" else "share"
            ys = [100 * s[key][c][field] if c in s[key] else 0 for c in cats]
            ax.bar([j + i * width for j in range(len(cats))], ys, width, label=_label(s))
        ax.set_xticks([j + 0.4 - width / 2 for j in range(len(cats))])
        ax.set_xticklabels(cats, rotation=45, ha="right", fontsize=8)
        ax.set_title(title)
        ax.legend(fontsize=7)
        fig.tight_layout()
        path = out / name
        fig.savefig(path, dpi=100)
        plt.close(fig)
        written.append(path)
    return written


def cmd_planner(args: argparse.Namespace) -> int:
    """Runs ``hearth planner``."""
    names = ["lexicon"] if args.planner == "lexicon" else ["lexicon", args.planner]
    for name in names:
        print(f"### planner: {name} ({args.split}; human = the hand-written TfD dialogs)")
        print()
        q = evaluate.planner_quality(args.split, args.data, name)
        print(evaluate.render_planner_quality(q))
        print()
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    """Runs ``hearth report``."""
    text = report(args.folders)
    print(text)
    if args.out:
        Path(args.out).mkdir(parents=True, exist_ok=True)
        evaluate._atomic_write(Path(args.out) / "report.md", text + "\n")
    if args.plots:
        for p in plots(args.folders, Path(args.out or ".")):
            print(f"wrote {p}")
    return 0


def add_parsers(sub: Any) -> None:
    """Adds ``eval`` and ``report`` to the subcommands."""
    e = sub.add_parser("eval", help="evaluate an agent on EDH, TfD or TATC")
    e.add_argument(
        "--agent",
        metavar="AGENT",
        help=f"the agent: {evaluate.AGENT_FORMS}",
    )
    e.add_argument(
        "--follower",
        metavar="AGENT",
        help="TATC: the follower (the same forms as --agent, which it stands for)",
    )
    e.add_argument(
        "--commander",
        default="oracle",
        metavar="COMMANDER",
        help="TATC: the commander: oracle (default: the built-in commander at "
        "--commander-info) or module:factory (a callable taking the TATC env and "
        "returning a commander policy, see hearth.tatc.OracleCommander)",
    )
    e.add_argument("--benchmark", required=True, choices=list(evaluate.BENCHMARKS))
    e.add_argument("--split", required=True, choices=list(data.SPLITS))
    e.add_argument("--out", required=True, help="results folder (resumed if it exists)")
    e.add_argument("--limit", type=int, help="only the first N instances")
    e.add_argument(
        "--workers",
        type=int,
        default=0,
        help="threads (Rust agents) or processes (Python policies); default: one per core",
    )
    e.add_argument("--ablation", choices=list(evaluate.ABLATIONS), help="a JARVIS ablation")
    e.add_argument(
        "--dialogs",
        choices=list(evaluate.DIALOGS),
        default="generated",
        help="TfD: the dataset's dialogs (default), the hand-written human-style ones "
        "(human, or only the held-out ones: human-heldout), or the same instances with the "
        "generator's dialogs (human-generated, human-heldout-generated)",
    )
    e.add_argument(
        "--planner",
        default="lexicon",
        metavar="PLANNER",
        help="JARVIS's language planner: lexicon (default), learned (the shipped one) or "
        "learned:DIR",
    )
    e.add_argument(
        "--perception",
        default="oracle",
        metavar="PERCEPTION",
        help="JARVIS's perception: oracle (default: true depth and segmentation), learned "
        "(the shipped network), learned:DIR, gt_depth (learned segmentation, true depth) "
        "or gt_seg (true segmentation, learned depth); gt_depth:DIR and gt_seg:DIR too",
    )
    e.add_argument(
        "--explorer",
        default="frontier",
        metavar="EXPLORER",
        help="JARVIS's explorer: frontier (default), random (= --ablation no_exploration), "
        "goal_transformer (the shipped Goal Transformer) or goal_transformer:DIR",
    )
    e.add_argument("--seed", type=int, default=0, help="seed of stochastic agents")
    e.add_argument(
        "--commander-info",
        choices=list(evaluate.COMMANDER_LEVELS),
        default="full",
        help="TATC commander information level (default: full)",
    )
    e.add_argument("--data", help="dataset folder (default: the cache; generated if missing)")
    e.add_argument("--quiet", action="store_true", help="no progress bar")
    ray_backend.add_arguments(e)
    e.set_defaults(func=cmd_eval)

    q = sub.add_parser("planner", help="language-planner accuracy (exact / edit distance)")
    q.add_argument("--split", default="valid_unseen", choices=list(data.SPLITS))
    q.add_argument("--data", help="dataset folder (default: the cache; generated if missing)")
    q.add_argument(
        "--planner",
        default="lexicon",
        metavar="PLANNER",
        help="lexicon (default), learned or learned:DIR; a learned planner's table is "
        "printed after the lexicon's",
    )
    q.set_defaults(func=cmd_planner)

    r = sub.add_parser("report", help="compare evaluation folders side by side")
    r.add_argument("folders", nargs="+", help="`hearth eval --out` folders")
    r.add_argument("--out", help="also write report.md (and plots) here")
    r.add_argument("--plots", action="store_true", help="bar charts (needs matplotlib)")
    r.set_defaults(func=cmd_report)
