"""``hearth eval``, ``hearth video`` and ``hearth report``.

``hearth eval`` runs an agent on a benchmark split (see :mod:`hearth.evaluation`)
and prints the paper's tables (with ``--videos K``, also videos of the first K
failures and K successes); ``hearth video`` films one instance (see
:mod:`hearth.video`); ``hearth report DIR...`` puts several runs side by side
(Markdown and an ``index.html`` with the tables, the bar charts with ``--plots``
when matplotlib is installed, and the runs' videos).
"""

from __future__ import annotations

import argparse
import html
import json
import os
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
    if args.videos:
        from hearth import video

        files = video.eval_videos(
            args.out, args.videos, fmt=args.video_format, dataset=args.data, log=print
        )
        print(f"{len(files)} videos in {Path(args.out) / 'videos'}")
    print(f"results in {args.out} ({time.monotonic() - t0:.1f} s)")
    return 0


def cmd_video(args: argparse.Namespace) -> int:
    """Runs ``hearth video``."""
    from hearth import video

    rec = video.record_episode(
        args.instance,
        args.out,
        agent=args.agent,
        benchmark=args.benchmark,
        split=args.split,
        seed=args.seed,
        commander=args.commander_info,
        ablation=args.ablation,
        planner=args.planner,
        perception=args.perception,
        explorer=args.explorer,
        dataset=args.data,
        fps=args.fps,
        every=args.every,
    )
    verdict = "success" if rec["success"] else "failure"
    print(
        f"wrote {args.out}: {rec['id']} {verdict}, GC {rec['final_sat']}/{rec['final_total']}, "
        f"{rec['steps']} steps, end {rec['end']}"
    )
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


def _videos(folder: str) -> list[dict[str, Any]]:
    """The videos ``hearth eval --videos`` made in `folder` (``videos/index.json``)."""
    path = Path(folder) / "videos" / "index.json"
    if not path.is_file():
        return []
    try:
        items = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as e:
        raise DatasetError(f"{path}: not valid JSON ({e})") from None
    out = []
    for v in items:
        f = Path(folder) / "videos" / str(v["file"])
        if f.is_file():
            out.append({**v, "path": f})
    return out


def report(folders: list[str], relative_to: str | None = None) -> str:
    """Markdown comparing several evaluation summaries (with links to their videos,
    relative to `relative_to` when given)."""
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
    films = [(s, v) for s, f in zip(runs, folders, strict=True) for v in _videos(f)]
    if films:
        out += ["", "Videos", ""]
        for s, v in films:
            link = v["path"] if relative_to is None else os.path.relpath(v["path"], relative_to)
            verdict = "success" if v["success"] else "failure"
            out.append(f"- {_label(s)}: [{v['id']}]({Path(link).as_posix()}) ({verdict})")
    return "\n".join(out)


_CSS = """
body { font-family: system-ui, sans-serif; margin: 2rem auto; max-width: 1200px;
       color: #1d1d22; background: #fafaf7; }
h1 { font-size: 1.6rem; } h2 { font-size: 1.2rem; margin-top: 2rem; }
table { border-collapse: collapse; margin: 0.5rem 0 1rem; font-size: 0.9rem; }
th, td { border: 1px solid #c8c8c0; padding: 0.25rem 0.6rem; }
th { background: #ecece4; text-align: left; } td.n { text-align: right; }
figure { display: inline-block; margin: 0 1rem 1rem 0; vertical-align: top; }
figure video, figure img.video { width: 456px; border: 1px solid #888; }
figcaption { font-size: 0.85rem; }
.ok { color: #1f7a3a; font-weight: 600; } .bad { color: #b3261e; font-weight: 600; }
img.plot { max-width: 48%; border: 1px solid #ddd; background: white; margin-right: 1%; }
"""

_SCRIPT = """
for (const v of document.querySelectorAll('video')) {
  v.addEventListener('loadeddata', () => { v.dataset.loaded = 'yes'; });
  v.addEventListener('error', () => { v.dataset.loaded = 'error'; });
}
for (const i of document.querySelectorAll('img')) {
  const mark = () => { i.dataset.loaded = i.naturalWidth > 0 ? 'yes' : 'error'; };
  if (i.complete) { mark(); } else { i.addEventListener('load', mark);
    i.addEventListener('error', mark); }
}
"""


def report_html(folders: list[str], out: Path, plot_files: list[Path]) -> str:
    """The report as one HTML page (tables, plots and videos; links relative to `out`)."""
    runs = [_load_summary(f) for f in folders]
    pct = evaluate._pct
    e = html.escape

    def table(head: list[str], rows: list[list[str]], numeric_from: int = 1) -> str:
        h = "".join(f"<th>{e(c)}</th>" for c in head)
        body = "".join(
            "<tr>"
            + "".join(
                f'<td class="n">{e(c)}</td>' if j >= numeric_from else f"<td>{e(c)}</td>"
                for j, c in enumerate(r)
            )
            + "</tr>"
            for r in rows
        )
        return f"<table><thead><tr>{h}</tr></thead><tbody>{body}</tbody></table>"

    parts = ["<h2>Runs</h2>"]
    rows = []
    for s in runs:
        o = s["overall"]
        rows.append(
            [
                _label(s),
                str(o["n"]),
                str(s.get("crashed", 0)),
                f"{pct(o['sr'])} [{pct(o['tlw_sr'])}]",
                f"{pct(o['gc'])} [{pct(o['tlw_gc'])}]",
            ]
        )
    parts.append(table(["run", "n", "crashed", "SR [TLW]", "GC [TLW]"], rows))
    films = [(s, v) for s, f in zip(runs, folders, strict=True) for v in _videos(f)]
    if films:
        parts.append("<h2>Videos</h2>")
        for s, v in films:
            src = e(Path(os.path.relpath(v["path"], out)).as_posix())
            verdict = (
                '<span class="ok">success</span>'
                if v["success"]
                else ('<span class="bad">failure</span>')
            )
            if str(v["file"]).endswith(".gif"):
                media = f'<img class="video" src="{src}" alt="{e(v["id"])}">'
            else:
                still = ""
                if v.get("poster") and (v["path"].parent / str(v["poster"])).is_file():
                    rel = os.path.relpath(v["path"].parent / str(v["poster"]), out)
                    still = f' poster="{e(Path(rel).as_posix())}"'
                media = f'<video src="{src}"{still} controls muted preload="auto"></video>'
            parts.append(
                f"<figure>{media}<figcaption>{e(_label(s))}: {e(v['id'])} {verdict}"
                "</figcaption></figure>"
            )
    labels = [_label(s) for s in runs]
    families = sorted({f for s in runs for f in s["by_family"]})
    parts.append("<h2>Success rate per task family (%)</h2>")
    parts.append(
        table(
            ["family", *labels],
            [
                [fam]
                + [pct(s["by_family"][fam]["sr"]) if fam in s["by_family"] else "-" for s in runs]
                for fam in families
            ],
        )
    )
    reasons = sorted({r for s in runs for r in s["failure_reasons"]})
    parts.append("<h2>Failure reasons (share of failed actions, %)</h2>")
    parts.append(
        table(
            ["reason", *labels],
            [
                [r]
                + [
                    pct(s["failure_reasons"][r]["share"]) if r in s["failure_reasons"] else "-"
                    for s in runs
                ]
                for r in reasons
            ],
        )
    )
    if plot_files:
        parts.append("<h2>Plots</h2>")
        for p in plot_files:
            src = e(Path(os.path.relpath(p, out)).as_posix())
            parts.append(f'<img class="plot" src="{src}" alt="{e(p.stem)}">')
    body = "\n".join(parts)
    return (
        '<!doctype html>\n<html lang="en"><head><meta charset="utf-8">'
        f"<title>hearth report</title><style>{_CSS}</style></head><body>"
        f"<h1>hearth report</h1>\n{body}\n<script>{_SCRIPT}</script></body></html>\n"
    )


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
    print(report(args.folders))
    written = plots(args.folders, Path(args.out or ".")) if args.plots else []
    for p in written:
        print(f"wrote {p}")
    if args.out:
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        evaluate._atomic_write(out / "report.md", report(args.folders, str(out)) + "\n")
        evaluate._atomic_write(out / "index.html", report_html(args.folders, out, written))
        print(f"wrote {out / 'report.md'} and {out / 'index.html'}")
    return 0


def add_parsers(sub: Any) -> None:
    """Adds ``eval``, ``video``, ``planner`` and ``report`` to the subcommands."""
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
    e.add_argument(
        "--videos",
        type=int,
        default=0,
        metavar="K",
        help="also film the first K failures and K successes into OUT/videos/ "
        "(needs pip install hearth[video])",
    )
    e.add_argument("--video-format", choices=["mp4", "gif"], default="mp4")
    ray_backend.add_arguments(e)
    e.set_defaults(func=cmd_eval)

    v = sub.add_parser("video", help="film one episode (MP4 or GIF)")
    v.add_argument(
        "--instance", required=True, help="the instance id (e.g. valid_unseen-00003.tatc)"
    )
    v.add_argument("--out", required=True, help="the file: .mp4 or .gif")
    v.add_argument(
        "--agent", default="jarvis", metavar="AGENT", help=f"the agent: {evaluate.AGENT_FORMS}"
    )
    v.add_argument("--benchmark", choices=list(evaluate.BENCHMARKS), help="narrows the search")
    v.add_argument("--split", choices=list(data.SPLITS), help="narrows the search")
    v.add_argument("--ablation", choices=list(evaluate.ABLATIONS), help="a JARVIS ablation")
    v.add_argument("--planner", default="lexicon", help="as for hearth eval")
    v.add_argument("--perception", default="oracle", help="as for hearth eval")
    v.add_argument("--explorer", default="frontier", help="as for hearth eval")
    v.add_argument(
        "--commander-info",
        choices=list(evaluate.COMMANDER_LEVELS),
        default="full",
        help="TATC commander information level (default: full)",
    )
    v.add_argument("--seed", type=int, default=0, help="seed of stochastic agents")
    v.add_argument("--fps", type=float, default=8.0, help="frames per second (default 8)")
    v.add_argument("--every", type=int, help="keep every N-th step (default: 1 for MP4, 2 for GIF)")
    v.add_argument("--data", help="dataset folder (default: the cache; generated if missing)")
    v.set_defaults(func=cmd_video)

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
    r.add_argument("--out", help="also write report.md and index.html (tables, plots, videos) here")
    r.add_argument("--plots", action="store_true", help="bar charts (needs matplotlib)")
    r.set_defaults(func=cmd_report)
