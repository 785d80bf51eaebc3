"""``hearth eval``: run an agent on a benchmark split and write TEACh's tables.

An evaluation folder holds ``run.json`` (what is being evaluated: agent,
benchmark, split, dataset version and manifest checksum, limit, ablation),
``results.jsonl`` (one record per instance: success, goal conditions, L, L*,
failures by reason, steps, how it ended, wall time) and, when done,
``summary.json`` and ``summary.md``.

Invariants:

- Results are appended a chunk at a time and flushed to disk; a run that is
  interrupted resumes where it stopped (a torn last line is dropped and its
  instance re-run). Summaries are written atomically (temporary file + rename).
- A folder never mixes runs: resuming with different settings is refused.
- Records do not depend on ``workers`` (wall time aside): instances are
  evaluated in Rust on worker threads and come back in order.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from hearth import _core, data
from hearth._core import DatasetError, InvalidOptionError
from hearth._progress import Progress

#: The agents the evaluator runs.
AGENTS: tuple[str, ...] = tuple(_core.EVAL_AGENTS)
#: Benchmark names and the dataset kind of their instances.
BENCHMARKS: dict[str, str] = {"edh": "edh", "tfd": "tfd", "tatc": "tatc"}
#: JARVIS's ablations (Table 4).
ABLATIONS: tuple[str, ...] = tuple(_core.JARVIS_ABLATIONS)
#: Dialog sources: the dataset's generated dialogs, or the hand-written human-style ones.
DIALOGS = ("generated", "human")
#: The TATC commander's information levels (Table 2).
COMMANDER_LEVELS: tuple[str, ...] = tuple(_core.COMMANDER_LEVELS)
#: Failure-count buckets of Table 5.
OUTCOMES = ("no failures", "fewer than 30", "reached 30")


def _atomic_write(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def _read_results(path: Path) -> list[str]:
    """Complete lines of `path`; a torn last line (interrupted write) is cut off."""
    if not path.exists():
        return []
    raw = path.read_bytes()
    end = raw.rfind(b"\n") + 1
    if end < len(raw):
        with open(path, "r+b") as f:
            f.truncate(end)
    return [line for line in raw[:end].decode("utf-8").splitlines() if line]


def _manifest_digest(root: Path) -> str:
    return hashlib.sha256((root / data.MANIFEST).read_bytes()).hexdigest()[:16]


def run(
    agent: str,
    benchmark: str,
    split: str,
    out: str | os.PathLike[str],
    *,
    limit: int | None = None,
    workers: int = 0,
    seed: int = 0,
    ablation: str | None = None,
    commander: str = "full",
    dialogs: str = "generated",
    dataset: str | os.PathLike[str] | None = None,
    progress: bool = True,
) -> dict[str, Any]:
    """Evaluates `agent` on `benchmark` instances of `split`; returns the summary.

    TATC episodes get a commander at information level `commander` (one of
    :data:`COMMANDER_LEVELS`); the other benchmarks ignore it. ``dialogs="human"``
    (TfD only) evaluates on the hand-written human-style dialogs instead of the
    split's instances (each in the first unseen home where its task is feasible).
    """
    if agent not in AGENTS:
        raise InvalidOptionError(f"unknown agent {agent!r}: expected one of {', '.join(AGENTS)}")
    if benchmark not in BENCHMARKS:
        raise InvalidOptionError(f"unknown benchmark {benchmark!r}: expected one of edh, tfd, tatc")
    if limit is not None and limit < 1:
        raise InvalidOptionError("limit must be a positive number of instances")
    if ablation is not None and (agent != "jarvis" or ablation not in ABLATIONS):
        raise InvalidOptionError(
            f"agent {agent!r} has no ablation {ablation!r}: jarvis has {', '.join(ABLATIONS)}"
        )
    if dialogs not in DIALOGS:
        raise InvalidOptionError(f"unknown dialogs {dialogs!r}: expected 'generated' or 'human'")
    if dialogs == "human" and benchmark != "tfd":
        raise InvalidOptionError("the human-style dialogs are TfD instances: use benchmark='tfd'")
    if commander not in COMMANDER_LEVELS:
        raise InvalidOptionError(
            f"unknown commander level {commander!r}: expected one of {', '.join(COMMANDER_LEVELS)}"
        )
    part = data.load(split, dataset)
    if dialogs == "human":
        instances = [data.TfdInstance.from_json(r) for r in _core.human_tfd_instances()]
    else:
        instances = part.instances(BENCHMARKS[benchmark])
    if limit is not None:
        instances = instances[:limit]
    games = {g.id: g.raw for g in part.instances("games")} if benchmark == "edh" else None
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    config = {
        "agent": agent,
        "benchmark": benchmark,
        "split": split,
        "ablation": ablation,
        "commander": commander if benchmark == "tatc" else None,
        "dialogs": dialogs,
        "limit": limit,
        "seed": seed,
        "dataset": data.DATASET_VERSION,
        "manifest_sha256": _manifest_digest(part.root),
        "instances": len(instances),
    }
    run_file = folder / "run.json"
    if run_file.exists():
        old = json.loads(run_file.read_text(encoding="utf-8"))
        if old != config:
            diff = sorted(k for k in config if old.get(k) != config[k])
            raise DatasetError(
                f"{folder} holds another evaluation (differs in {', '.join(diff)}); "
                f"use a new --out folder"
            )
    else:
        _atomic_write(run_file, json.dumps(config, indent=1, sort_keys=True) + "\n")
    results_file = folder / "results.jsonl"
    lines = _read_results(results_file)
    done = {json.loads(line)["id"] for line in lines}
    todo = [i for i in instances if i.id not in done]
    bar = (
        Progress(f"{agent} {benchmark} {split}", len(instances), "instances") if progress else None
    )
    if bar is not None:
        bar.update(len(done))
    chunk = max(4, 4 * (workers or os.cpu_count() or 1))
    with open(results_file, "a", encoding="utf-8") as f:
        for k in range(0, len(todo), chunk):
            batch = todo[k : k + chunk]
            got = _core.evaluate(
                benchmark,
                [i.raw for i in batch],
                agent,
                games,
                seed,
                workers,
                commander=commander,
                ablation=ablation,
            )
            f.write("".join(r + "\n" for r in got))
            f.flush()
            os.fsync(f.fileno())
            lines.extend(got)
            if bar is not None:
                bar.update(len(lines))
    if bar is not None:
        bar.close()
    summary = summarize(lines, config)
    _atomic_write(folder / "summary.json", json.dumps(summary, indent=1, sort_keys=True) + "\n")
    _atomic_write(folder / "summary.md", render_summary(summary) + "\n")
    return summary


def summarize(lines: Sequence[str], config: dict[str, Any]) -> dict[str, Any]:
    """TEACh's tables from result records (JSON lines)."""
    records = [json.loads(line) for line in lines]
    overall = _core.split_metrics(list(lines))
    by_family: dict[str, Any] = {}
    for fam in sorted({r["family"] for r in records}):
        mine = [line for line, r in zip(lines, records, strict=True) if r["family"] == fam]
        by_family[fam] = _core.split_metrics(mine)
    outcomes = {o: {"episodes": 0, "successes": 0} for o in OUTCOMES}
    reasons: dict[str, int] = {}
    for r in records:
        n = r["failures"]
        o = OUTCOMES[0] if n == 0 else OUTCOMES[2] if n >= _core.MAX_FAILURES else OUTCOMES[1]
        outcomes[o]["episodes"] += 1
        outcomes[o]["successes"] += int(r["success"])
        for code, k in r["failures_by_reason"].items():
            reasons[code] = reasons.get(code, 0) + k
    total_failed = sum(reasons.values())
    failure_reasons = {
        code: {
            "count": k,
            "share": k / total_failed,
            "category": _core.failure_info(code)[1],
        }
        for code, k in sorted(reasons.items(), key=lambda kv: (-kv[1], kv[0]))
    }
    ends: dict[str, int] = {}
    for r in records:
        ends[r["end"]] = ends.get(r["end"], 0) + 1
    return {
        "config": config,
        "complete": len(records) == config["instances"],
        "overall": overall,
        "by_family": by_family,
        "outcomes": outcomes,
        "failure_reasons": failure_reasons,
        "failed_actions": total_failed,
        "ends": dict(sorted(ends.items())),
        "crashed": sum(1 for r in records if r["end"] == "crashed"),
        "mean_steps": sum(r["steps"] for r in records) / len(records) if records else 0.0,
        "wall_s": sum(r["wall_ms"] for r in records) / 1000.0,
    }


def _pct(x: float) -> str:
    return f"{100 * x:.1f}"


def render_summary(s: dict[str, Any]) -> str:
    """The Markdown tables of one summary (the paper's layouts)."""
    c, o = s["config"], s["overall"]
    title = f"{c['agent']}" + (f" ({c['ablation']})" if c["ablation"] else "")
    if c.get("commander"):
        title += f", commander: {c['commander']}"
    if c.get("dialogs") == "human":
        title += ", hand-written dialogs"
    out = [
        f"# {title} on {c['benchmark'].upper()} {c['split']}",
        "",
        f"{o['n']} instances{'' if s['complete'] else ' (incomplete run)'}, "
        f"{s['crashed']} crashed, mean {s['mean_steps']:.1f} actions per episode.",
        "",
        "| split | SR [TLW] | GC [TLW] |",
        "|---|---|---|",
        f"| {c['split']} | {_pct(o['sr'])} [{_pct(o['tlw_sr'])}] "
        f"| {_pct(o['gc'])} [{_pct(o['tlw_gc'])}] |",
        "",
        "Success per task family",
        "",
        "| family | n | SR [TLW] | GC [TLW] |",
        "|---|---:|---|---|",
    ]
    for fam, m in s["by_family"].items():
        out.append(
            f"| {fam} | {m['n']} | {_pct(m['sr'])} [{_pct(m['tlw_sr'])}] "
            f"| {_pct(m['gc'])} [{_pct(m['tlw_gc'])}] |"
        )
    out += ["", "Episode outcomes by failed actions", "", "| failures | episodes | SR |"]
    out.append("|---|---:|---:|")
    for name, v in s["outcomes"].items():
        sr = v["successes"] / v["episodes"] if v["episodes"] else 0.0
        out.append(f"| {name} | {v['episodes']} | {_pct(sr)} |")
    out += [
        "",
        f"Failure reasons ({s['failed_actions']} failed actions)",
        "",
        "| reason | category | share |",
        "|---|---|---:|",
    ]
    for code, v in s["failure_reasons"].items():
        out.append(f"| {code} | {v['category']} | {_pct(v['share'])} % |")
    return "\n".join(out)


def planner_quality(
    split: str, dataset: str | os.PathLike[str] | None = None
) -> dict[str, dict[str, Any]]:
    """The lexicon planner's future-subgoal accuracy on `split`'s EDH and TfD instances
    and on the hand-written dialogs: ``{"edh": {family: scores}, "tfd": ..., "human": ...}``."""
    part = data.load(split, dataset)
    return {
        "edh": _core.planner_quality("edh", [i.raw for i in part.instances("edh")]),
        "tfd": _core.planner_quality("tfd", [i.raw for i in part.instances("tfd")]),
        "human": _core.planner_quality("tfd", _core.human_tfd_instances()),
    }


def render_planner_quality(q: dict[str, dict[str, Any]]) -> str:
    """Markdown: exact-match and edit-distance accuracy per family, side by side."""
    fams = [*sorted({f for v in q.values() for f in v if f != "all"}), "all"]
    cols = list(q)
    out = [
        "| family | " + " | ".join(f"{c} exact / edit (no nav)" for c in cols) + " |",
        "|---|" + "---|" * len(cols),
    ]
    for fam in fams:
        cells = []
        for c in cols:
            v = q[c].get(fam)
            cells.append(
                "-"
                if v is None
                else f"{_pct(v['exact'])} / {_pct(v['edit'])} "
                f"({_pct(v['exact_no_nav'])} / {_pct(v['edit_no_nav'])}), n={v['n']}"
            )
        out.append(f"| {fam} | " + " | ".join(cells) + " |")
    return "\n".join(out)
