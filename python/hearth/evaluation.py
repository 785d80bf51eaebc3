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
- Records do not depend on ``workers`` (wall time aside): the Rust agents run
  on worker threads, Python policies in worker processes, and records come back
  in instance order.
- A Python policy (:class:`hearth.Policy`) plays every instance through the same
  core evaluation session as the Rust agents (:class:`hearth._core.EvalSession`:
  the same config, limits, TATC commander and judging), so its records mean what
  theirs mean. An exception in a policy becomes that instance's crashed record
  (with the traceback); the run goes on.
"""

from __future__ import annotations

import contextlib
import importlib
import inspect
import json
import multiprocessing
import os
import pickle
import sys
import tempfile
import time
import traceback
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

from hearth import _core, data
from hearth._core import DatasetError, InvalidOptionError
from hearth._progress import Progress
from hearth.policy import OBSERVATIONS, observation_size

#: The agents the evaluator runs in Rust.
AGENTS: tuple[str, ...] = tuple(_core.EVAL_AGENTS)
#: Named Python policies: name -> ``module:factory``.
NAMED_POLICIES: dict[str, str] = {"et": "hearth.learn.et:load_policy"}
#: How ``--agent`` may name an agent (for error messages).
AGENT_FORMS = (
    f"one of {', '.join((*AGENTS, *NAMED_POLICIES))}, a checkpoint file (.pt) "
    "or module:factory (an importable callable returning a hearth.Policy)"
)
#: Benchmark names and the dataset kind of their instances.
BENCHMARKS: dict[str, str] = {"edh": "edh", "tfd": "tfd", "tatc": "tatc"}
#: JARVIS's ablations (Table 4).
ABLATIONS: tuple[str, ...] = tuple(_core.JARVIS_ABLATIONS)
#: Dialog sources: the dataset's generated dialogs; the hand-written human-style ones
#: ("human"), or only their held-out part ("human-heldout"); the same instances with the
#: generator's dialogs ("human-generated", the control: same homes and tasks), or only the
#: held-out ones ("human-heldout-generated", the held-out part's control).
DIALOGS = ("generated", "human", "human-heldout", "human-generated", "human-heldout-generated")
#: The TATC commander's information levels (Table 2).
COMMANDER_LEVELS: tuple[str, ...] = tuple(_core.COMMANDER_LEVELS)
#: Failure-count buckets of Table 5.
#: The run.json keys of JARVIS's learned modules (present only when one is used).
LEARNED_MODULES = ("planner", "perception", "explorer")
OUTCOMES = ("no failures", "fewer than 30", "reached 30")


def _atomic_write(path: Path, text: str) -> None:
    data.atomic_write(path, text)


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
    return data.manifest_sha256(root)[:16]


def run(
    agent: str | Any,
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
    planner: str = "lexicon",
    perception: str = "oracle",
    explorer: str = "frontier",
    commander_policy: str = "oracle",
    backend: str = "local",
    address: str | None = None,
) -> Summary:
    """Evaluates `agent` on `benchmark` instances of `split`; returns the summary.

    TATC's commander is `commander_policy`: "oracle" (the built-in commander at
    information level `commander`) or ``module:factory``, a callable that takes the TATC
    env (:func:`hearth.tatc.env`) and returns a commander policy (``act(obs, info)`` ->
    a commander action; see :class:`hearth.tatc.OracleCommander`). With such a commander
    the episodes are played in Python with :func:`hearth.tatc.play`, one process, and
    the follower must be a Python policy ("jarvis" is :class:`hearth.agents.Jarvis`).

    JARVIS's language planner is `planner`: "lexicon" (default), "learned" (the shipped
    planner of the benchmark) or "learned:DIR" (see :func:`hearth.learn.planner.resolve`);
    it also drives the ``ideal_executor`` ablation. Its perception is `perception`:
    "oracle" (default: ground-truth depth and segmentation), "learned" (the shipped
    network for both), "learned:DIR", or the half-learned "gt_depth" (learned
    segmentation, true depth) and "gt_seg" (true segmentation, learned depth), also as
    "gt_depth:DIR" / "gt_seg:DIR" (see :func:`hearth.learn.perception.resolve`). Its
    explorer is `explorer`: "frontier" (default), "random" (the same as the
    ``no_exploration`` ablation), "goal_transformer" (the shipped Goal Transformer) or
    "goal_transformer:DIR" (see :func:`hearth.learn.goal_transformer.resolve`).

    `agent` is a Rust agent (:data:`AGENTS`), a Python policy's name, checkpoint
    file or ``module:factory`` (see :func:`policy_factory`), a policy object, or a
    callable returning one (see :func:`evaluate`).

    TATC episodes get a commander at information level `commander` (one of
    :data:`COMMANDER_LEVELS`); the other benchmarks ignore it. ``dialogs="human"``
    (TfD only) evaluates on the hand-written human-style dialogs instead of the
    split's instances (each in the first unseen home where its task is feasible);
    ``"human-heldout"`` on their held-out part; ``"human-generated"`` on the same
    instances with the generator's dialogs (the control for the dialogs' effect), and
    ``"human-heldout-generated"`` on the held-out part's instances with theirs.

    ``backend="ray"`` plays the instances in chunks on a Ray cluster (`address`; see
    :mod:`hearth.ray_backend`) and writes the same records; `workers` then caps the
    chunks in flight.
    """
    from hearth import ray_backend

    ray_backend.check_backend(backend, address)
    if commander_policy != "oracle":
        if backend != "local":
            raise InvalidOptionError("a commander policy runs on the local backend only")
        if benchmark != "tatc":
            raise InvalidOptionError("a commander policy is for the tatc benchmark")
        if not _looks_like_module(str(commander_policy)):
            raise InvalidOptionError(
                f"unknown commander {commander_policy!r}: expected 'oracle' or module:factory"
            )
        if ablation is not None or (planner, perception, explorer) != (
            "lexicon",
            "oracle",
            "frontier",
        ):
            raise InvalidOptionError(
                "with a commander policy the follower runs as a Python policy: no "
                "--ablation, --planner, --perception or --explorer"
            )
        if isinstance(agent, str) and agent in AGENTS and agent != "jarvis":
            raise InvalidOptionError(
                f"agent {agent!r} runs only with the built-in commander; with a commander "
                "policy use jarvis or a Python policy"
            )
        make_commander = _import(str(commander_policy))
    rust = isinstance(agent, str) and agent in AGENTS and commander_policy == "oracle"
    if isinstance(agent, str):
        # With a commander policy JARVIS plays as the Python follower (the same agent).
        spec = "hearth.agents:Jarvis" if agent == "jarvis" and not rust else agent
        factory: Any = None if rust else policy_factory(spec, dataset)
        label = agent
    else:  # a Policy object, or a callable that makes one
        if hasattr(agent, "act") or not callable(agent):
            check_policy(agent)
        factory = agent
        label = str(
            getattr(agent, "name", None) or getattr(agent, "__name__", None) or type(agent).__name__
        )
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
    if dialogs != "generated" and benchmark != "tfd":
        raise InvalidOptionError("the human-style dialogs are TfD instances: use benchmark='tfd'")
    if commander not in COMMANDER_LEVELS:
        raise InvalidOptionError(
            f"unknown commander level {commander!r}: expected one of {', '.join(COMMANDER_LEVELS)}"
        )
    planner_dir, seeing, exploring, ablation = learned_modules(
        agent, benchmark, ablation, planner, perception, explorer
    )
    part = data.load(split, dataset)
    if dialogs != "generated":
        raws = _core.human_tfd_instances(dialogs.endswith("-generated"))
        if dialogs in ("human-heldout", "human-heldout-generated"):
            raws = [r for r, h in zip(raws, _core.human_dialogs_heldout(), strict=True) if h]
        instances = [data.TfdInstance.from_json(r) for r in raws]
    else:
        instances = part.instances(BENCHMARKS[benchmark])
    if limit is not None:
        instances = instances[:limit]
    games = {g.id: g.raw for g in part.instances("games")} if benchmark == "edh" else None
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    config = {
        "agent": label,
        "benchmark": benchmark,
        "split": split,
        "ablation": ablation,
        "commander": commander if benchmark == "tatc" else None,
        "dialogs": dialogs,
        **({"commander_policy": commander_policy} if commander_policy != "oracle" else {}),
        "limit": limit,
        "seed": seed,
        "dataset": data.DATASET_VERSION,
        "manifest_sha256": _manifest_digest(part.root),
        "instances": len(instances),
    }
    if planner_dir is not None:
        from hearth.learn import planner as lp

        config["planner"] = planner
        config["planner_sha256"] = lp.digest(planner_dir)
    if seeing is not None:
        from hearth.learn import perception as lperc

        config["perception"] = perception
        config["perception_sha256"] = lperc.digest(seeing[0])
    if exploring is not None:
        from hearth.learn import goal_transformer as lg

        config["explorer"] = explorer
        config["explorer_sha256"] = lg.digest(exploring)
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
        Progress(f"{label} {benchmark} {split}", len(instances), "instances") if progress else None
    )
    if bar is not None:
        bar.update(len(done))
    if commander_policy != "oracle":
        assert factory is not None
        batches = _commander_batches(
            make_commander,
            str(commander_policy),
            factory,
            label,
            split,
            todo,
            dataset,
            seed,
            commander,
        )
    elif backend == "ray":
        batches = ray_backend.eval_batches(
            address=address,
            workers=workers,
            todo=todo,
            rust=rust,
            agent=agent,
            factory=factory,
            label=label,
            benchmark=benchmark,
            split=split,
            dataset=None if dataset is None else str(dataset),
            root=part.root,
            dialogs=dialogs,
            seed=seed,
            commander=commander,
            ablation=ablation,
            config=config,
            planner=config.get("planner"),
            perception=config.get("perception"),
            explorer=config.get("explorer"),
        )
    elif rust:
        batches = _rust_batches(
            agent,
            benchmark,
            todo,
            games,
            seed,
            workers,
            commander,
            ablation,
            planner_dir,
            part.root,
            seeing,
            exploring,
        )
    else:
        assert factory is not None
        jobs = [(i.raw, games[i.game] if games else None) for i in todo]
        batches = _policy_batches(factory, label, benchmark, jobs, seed, workers, commander)
    with open(results_file, "a", encoding="utf-8") as f:
        for got in batches:
            f.write("".join(r + "\n" for r in got))
            f.flush()
            os.fsync(f.fileno())
            lines.extend(got)
            if bar is not None:
                bar.update(len(lines))
    if bar is not None:
        bar.close()
    if backend == "ray":  # chunks finish in any order: the file in instance order
        lines = ray_backend.in_order(lines, instances)
        _atomic_write(results_file, "".join(line + "\n" for line in lines))
    summary = summarize(lines, config)
    _atomic_write(folder / "summary.json", json.dumps(summary, indent=1, sort_keys=True) + "\n")
    _atomic_write(folder / "summary.md", render_summary(summary) + "\n")
    return summary


def learned_modules(
    agent: Any,
    benchmark: str,
    ablation: str | None,
    planner: str = "lexicon",
    perception: str = "oracle",
    explorer: str = "frontier",
) -> tuple[Path | None, tuple[Path, str] | None, Path | None, str | None]:
    """JARVIS's learned modules as :func:`run` takes them, checked and found:
    ``(planner folder, (perception folder, mode), explorer folder, ablation)``, each
    None where the built-in one is used (``explorer="random"`` becomes the
    ``no_exploration`` ablation)."""
    planner_dir = None
    if planner != "lexicon":
        if agent != "jarvis":
            raise InvalidOptionError(
                f"agent {agent!r} has no language planner: only jarvis takes --planner"
            )
        if ablation in ("gt_subgoals", "gt_subgoals_oracle_success"):
            raise InvalidOptionError(f"the {ablation} ablation reads no planner")
        from hearth.learn import planner as lp

        planner_dir = lp.resolve(planner, benchmark)
    seeing = None
    if perception != "oracle":
        if agent != "jarvis" or ablation == "ideal_executor":
            raise InvalidOptionError(
                f"agent {agent!r}{f' ({ablation})' if ablation else ''} does not perceive: "
                "only jarvis takes --perception"
            )
        from hearth.learn import perception as lperc

        seeing = lperc.resolve(perception)
    exploring = None
    if explorer != "frontier":
        if agent != "jarvis" or ablation in ("ideal_executor", "no_exploration"):
            raise InvalidOptionError(
                f"agent {agent!r}{f' ({ablation})' if ablation else ''} has no explorer to "
                "replace: only jarvis takes --explorer"
            )
        from hearth.learn import goal_transformer as lg

        exploring = lg.resolve(explorer)
        if explorer == "random":
            if ablation is not None:
                raise InvalidOptionError(
                    f"--explorer random is the no_exploration ablation; not with {ablation}"
                )
            ablation = "no_exploration"
    return planner_dir, seeing, exploring, ablation


def _tatc_record(
    inst: Any, m: dict[str, Any], agent: str, level: str, error: str | None, wall: float
) -> str:
    """The evaluation record of a TATC episode played with :func:`hearth.tatc.play`."""
    crashed = error is not None
    rec = {
        "id": inst.id,
        "benchmark": "tatc",
        "family": inst.task.family,
        "agent": agent,
        "success": bool(m.get("success", False)) and not crashed,
        "init_sat": int(m.get("init_satisfied", 0)),
        "init_total": int(m.get("init_total", 0)),
        "final_sat": int(m.get("goal_satisfied", 0)),
        "final_total": int(m.get("goal_total", 0)),
        "gc": 0.0 if crashed else float(m.get("gc", 0.0)),
        "path_len": int(m.get("path_len", 0)),
        "ref_len": int(m.get("ref_len", inst.ref_len)),
        "weight": 0.0 if crashed else float(m.get("weight", 0.0)),
        "steps": int(m.get("steps", 0)),
        "failures": int(m.get("failures", 0)),
        "failures_by_reason": dict(m.get("failures_by_reason", {})),
        "end": "crashed" if crashed else str(m.get("end", "stop")),
        "error": error,
        "commander": level,
        "utterances": sum(1 for t in m.get("dialog", []) if t["speaker"] == "Commander"),
        "dialog": list(m.get("dialog", [])),
        "wall_ms": int(wall * 1000),
    }
    return json.dumps(rec, sort_keys=True)


def _commander_batches(
    make_commander: Callable[..., Any],
    commander_label: str,
    factory: Any,
    label: str,
    split: str,
    todo: Sequence[Any],
    dataset: str | os.PathLike[str] | None,
    seed: int,
    level: str,
) -> Iterator[list[str]]:
    """TATC with a commander policy: each instance played with :func:`hearth.tatc.play`
    (one record per batch, so an interrupted run resumes at the next instance)."""
    from hearth import tatc

    follower = factory()
    keys = check_policy(follower)
    size = observation_size(follower)
    env = tatc.env(
        split=split,
        commander_info=level,
        data_path=dataset,
        width=size,
        height=size,
        observations=list(keys),
    )
    commander = make_commander(env)
    for inst in todo:
        t0 = time.monotonic()
        try:
            m = tatc.play(env, commander, follower, inst.id, seed=seed)
            error = None
        except Exception:  # a policy's failure is this instance's crash
            m, error = {}, traceback.format_exc(limit=8)
        who = f"{level} ({commander_label})"
        yield [_tatc_record(inst, m, label, who, error, time.monotonic() - t0)]


def _rust_batches(
    agent: str,
    benchmark: str,
    todo: Sequence[Any],
    games: dict[str, str] | None,
    seed: int,
    workers: int,
    commander: str,
    ablation: str | None,
    planner_dir: Path | None = None,
    root: Path | None = None,
    perception: tuple[Path, str] | None = None,
    explorer: Path | None = None,
) -> Iterator[list[str]]:
    chunk = max(4, 4 * (workers or os.cpu_count() or 1))
    modules = module_args(planner_dir, perception, explorer, root)
    for k in range(0, len(todo), chunk):
        yield _core.evaluate(
            benchmark,
            [i.raw for i in todo[k : k + chunk]],
            agent,
            games,
            seed,
            workers,
            commander=commander,
            ablation=ablation,
            **modules,
        )


def module_args(
    planner_dir: Path | None,
    perception: tuple[Path, str] | None,
    explorer: Path | None,
    root: Path | None,
) -> dict[str, Any]:
    """The learned modules of :func:`learned_modules` as the core's evaluators take
    them (``planner``, ``perception``, ``perception_mode``, ``explorer`` and, when one
    is learned, ``dataset_sha256``: the dataset at `root` it must have been trained on)."""
    learned = planner_dir is not None or perception is not None or explorer is not None
    return {
        "planner": None if planner_dir is None else str(planner_dir),
        "dataset_sha256": data.manifest_sha256(root) if learned and root is not None else None,
        "perception": None if perception is None else str(perception[0]),
        "perception_mode": "both" if perception is None else perception[1],
        "explorer": None if explorer is None else str(explorer),
    }


# ---------------------------------------------------------------------------
# Python policies

PolicyFactory = Callable[[], Any]


def _import(spec: str) -> Any:
    module, _, attr = spec.partition(":")
    try:
        obj: Any = importlib.import_module(module)
    except ImportError as e:
        raise InvalidOptionError(f"agent {spec!r}: cannot import {module!r} ({e})") from None
    for part in attr.split("."):
        if not hasattr(obj, part):
            raise InvalidOptionError(f"agent {spec!r}: {module!r} has no attribute {attr!r}")
        obj = getattr(obj, part)
    if not callable(obj):
        raise InvalidOptionError(f"agent {spec!r}: {attr!r} is not callable")
    return obj


def policy_factory(spec: str, dataset: str | os.PathLike[str] | None = None) -> PolicyFactory:
    """A no-argument callable that makes the policy `spec` names: a name of
    :data:`NAMED_POLICIES`, a checkpoint file, or ``module:factory``. A checkpoint
    is checked against `dataset` (default: the default dataset)."""
    spec = str(spec)
    data_kw = {} if dataset is None else {"data": str(dataset)}
    if spec in NAMED_POLICIES:
        return _SpecFactory(NAMED_POLICIES[spec], **data_kw)
    if spec.endswith(".pt") or (os.path.sep in spec and not _looks_like_module(spec)):
        path = Path(spec)
        if not path.is_file():
            raise InvalidOptionError(f"agent {spec!r}: no such checkpoint file")
        return _SpecFactory("hearth.learn:load_policy", str(path.resolve()), **data_kw)
    if _looks_like_module(spec):
        _import(spec)  # fails early, in the caller's process, with a clear message
        return _SpecFactory(spec)
    raise InvalidOptionError(f"unknown agent {spec!r}: expected {AGENT_FORMS}")


def _looks_like_module(spec: str) -> bool:
    module, colon, attr = spec.partition(":")
    return bool(colon and module and attr and "/" not in module)


class _Copy:
    """Picklable factory of a pickled policy object."""

    def __init__(self, blob: bytes) -> None:
        self.blob = blob

    def __call__(self) -> Any:
        return pickle.loads(self.blob)


class _SpecFactory:
    """Picklable: worker processes rebuild the policy from the import spec."""

    def __init__(self, spec: str, *args: Any, **kwargs: Any) -> None:
        self.spec = spec
        self.args = args
        self.kwargs = kwargs

    def __call__(self) -> Any:
        return _import(self.spec)(*self.args, **self.kwargs)


def check_policy(policy: Any) -> tuple[str, ...]:
    """Its observation keys; an InvalidOptionError says what a policy lacks."""
    missing = [m for m in ("reset", "act") if not callable(getattr(policy, m, None))]
    if missing or not hasattr(policy, "required_observations"):
        raise InvalidOptionError(
            f"{type(policy).__name__} is not a hearth.Policy: it needs reset(), act(obs, info) "
            f"and required_observations (missing {missing or ['required_observations']})"
        )
    keys = tuple(str(k) for k in policy.required_observations)
    bad = [k for k in keys if k not in OBSERVATIONS]
    if bad:
        raise InvalidOptionError(
            f"{type(policy).__name__}.required_observations has unknown keys {bad}: "
            f"allowed are {list(OBSERVATIONS)}"
        )
    return keys


def _reset(policy: Any, seed: int) -> None:
    try:
        takes_seed = "seed" in inspect.signature(policy.reset).parameters
    except (TypeError, ValueError):
        takes_seed = False
    if takes_seed:
        policy.reset(seed=seed)
    else:
        policy.reset()


def _action(a: Any) -> tuple[int, float, float, str | None]:
    if isinstance(a, Mapping) and "action" in a:
        point = a.get("point")
        x, y = (0.5, 0.5) if point is None else (float(point[0]), float(point[1]))
        text = a.get("text")
        return int(a["action"]), x, y, None if text is None else str(text)
    raise InvalidOptionError(
        f"act() returned {a!r}: expected the env's action dict {{'action': id, 'point': (x, y)}} "
        "(TATC followers may say something with {'action': 17, 'text': ...})"
    )


def play(
    policy: Any,
    benchmark: str,
    record: str,
    game: str | None = None,
    *,
    seed: int = 0,
    commander: str = "full",
    name: str | None = None,
    split: str | None = None,
    watch: Callable[[Any], None] | None = None,
) -> str:
    """Plays one instance (its JSON `record`) with `policy`; returns the JSON record.

    `watch(session)`, when given, is called after the start and after every action
    with the :class:`hearth._core.EvalSession` (``session.watch()`` is what a person
    watching sees; :mod:`hearth.video` uses it)."""
    keys = check_policy(policy)
    agent = name or str(getattr(policy, "name", type(policy).__name__))
    session = _core.EvalSession(
        benchmark, record, game, agent, observation_size(policy), list(keys), commander
    )
    if not session.ok:
        return session.record()
    try:
        iid = json.loads(record)["id"]
        _reset(policy, _core.instance_seed(iid, seed))
        obs, info = session.start()
        info["split"] = split
        if watch is not None:
            watch(session)
        while not session.done:
            a, x, y, text = _action(policy.act(obs, info))
            obs, info, _ = session.step(a, x, y, text)
            info["split"] = split
            if watch is not None:
                watch(session)
    except Exception:  # any policy failure is this instance's crash
        return session.record(traceback.format_exc(limit=8))
    return session.record(plan_changes=int(getattr(policy, "plan_changes", 0) or 0))


_WORKER: dict[str, Any] = {}


@contextlib.contextmanager
def _one_torch_thread() -> Iterator[None]:
    """One torch thread while a policy plays in this process (as in the workers); the
    caller's setting comes back afterwards."""
    torch = sys.modules.get("torch")
    if torch is None:
        yield
        return
    old = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        yield
    finally:
        torch.set_num_threads(old)


def _worker_init(factory: PolicyFactory, agent: str) -> None:
    try:
        import torch

        torch.set_num_threads(1)
    except ImportError:
        pass
    _WORKER["policy"] = factory()
    _WORKER["agent"] = agent


def _worker_play(job: tuple[str, str, str | None, int, str]) -> str:
    benchmark, record, game, seed, commander = job
    p = _WORKER["policy"]
    name = getattr(p, "name", None) or _WORKER["agent"]
    return play(p, benchmark, record, game, seed=seed, commander=commander, name=name)


def _policy_batches(
    factory: PolicyFactory | Any,
    agent: str,
    benchmark: str,
    jobs: Sequence[tuple[str, str | None]],
    seed: int,
    workers: int,
    commander: str,
) -> Iterator[list[str]]:
    workers = workers or os.cpu_count() or 1
    is_object = hasattr(factory, "act")
    if workers <= 1 or len(jobs) <= 1:
        policy = factory if is_object else factory()
        check_policy(policy)
        name = getattr(policy, "name", None) or agent
        with _one_torch_thread():
            for record, game in jobs:
                yield [
                    play(policy, benchmark, record, game, seed=seed, commander=commander, name=name)
                ]
        return
    # Worker processes, one torch thread each; results in instance order.
    if is_object:
        try:
            factory = _Copy(pickle.dumps(factory))
        except Exception as e:  # any pickling failure
            raise InvalidOptionError(
                f"{agent}: a policy object must pickle to run with workers > 1 ({e}); "
                "pass 'module:factory' or a factory function instead"
            ) from None
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    ctx = multiprocessing.get_context("spawn")
    work = [(benchmark, r, g, seed, commander) for r, g in jobs]
    with ctx.Pool(workers, initializer=_worker_init, initargs=(factory, agent)) as pool:
        for line in pool.imap(_worker_play, work, chunksize=1):
            yield [line]


class Summary(dict):  # type: ignore[type-arg]
    """An evaluation's summary: the ``summary.json`` dict, with shortcuts.

    ``s.sr``, ``s.gc``, ``s.tlw_sr``, ``s.tlw_gc`` and ``s.n`` are the split metrics,
    ``s.records`` the per-instance records (dicts, in instance order) and
    ``s.markdown()`` the tables ``hearth eval`` prints.
    """

    records: list[dict[str, Any]]

    @property
    def sr(self) -> float:
        """Success rate."""
        return float(self["overall"]["sr"])

    @property
    def gc(self) -> float:
        """Goal-condition success."""
        return float(self["overall"]["gc"])

    @property
    def tlw_sr(self) -> float:
        """Path-length-weighted success rate."""
        return float(self["overall"]["tlw_sr"])

    @property
    def tlw_gc(self) -> float:
        """Path-length-weighted goal-condition success."""
        return float(self["overall"]["tlw_gc"])

    @property
    def n(self) -> int:
        """Instances evaluated."""
        return int(self["overall"]["n"])

    def markdown(self) -> str:
        """The paper's tables (as ``summary.md``)."""
        return render_summary(self)


def evaluate(
    policy: Any,
    benchmark: str = "edh",
    split: str = "valid_unseen",
    limit: int | None = None,
    workers: int = 1,
    out: str | os.PathLike[str] | None = None,
    *,
    seed: int = 0,
    commander: str = "full",
    dialogs: str = "generated",
    dataset: str | os.PathLike[str] | None = None,
    progress: bool = False,
    backend: str = "local",
    address: str | None = None,
) -> Summary:
    """Evaluates `policy` on a benchmark split exactly as ``hearth eval`` does.

    Args:
        policy: a :class:`hearth.Policy` object, a no-argument callable returning
            one, or a name ``hearth eval --agent`` accepts (``"jarvis"``, ``"et"``,
            a checkpoint path, ``"module:factory"``).
        benchmark: "edh", "tfd" or "tatc".
        split: the dataset split (e.g. "valid_seen", "valid_unseen").
        limit: only the first `limit` instances.
        workers: worker processes for Python policies (threads for the Rust agents);
            0 = one per core. A policy object must pickle to run with several.
        out: a results folder (``results.jsonl``, ``summary.json``, ``summary.md``;
            resumed if it exists); ``None`` keeps nothing on disk.
        seed: seed of stochastic policies (each instance's ``reset(seed=...)`` gets
            its own seed from this one and its id).
        commander: TATC commander information level.
        dialogs: "generated", or (TfD only) "human", "human-heldout", "human-generated" or
            "human-heldout-generated" (see :func:`run`).
        dataset: a dataset folder (default: the cache).
        progress: show a progress bar.
        backend: "local" (this machine) or "ray" (chunks of instances on a Ray cluster;
            the policy must pickle, and `workers` caps the chunks in flight).
        address: the Ray cluster (see :func:`hearth.ray_backend.connect`).

    Returns:
        The :class:`Summary` (SR, GC, TLW, per family, failure reasons, records).
    """
    kw: dict[str, Any] = dict(
        limit=limit,
        workers=workers,
        seed=seed,
        commander=commander,
        dialogs=dialogs,
        dataset=dataset,
        progress=progress,
        backend=backend,
        address=address,
    )
    if out is not None:
        return run(policy, benchmark, split, out, **kw)
    with tempfile.TemporaryDirectory(prefix="hearth-eval-") as tmp:
        return run(policy, benchmark, split, tmp, **kw)


def summarize(lines: Sequence[str], config: dict[str, Any]) -> Summary:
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
    summary = Summary(
        {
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
    )
    summary.records = records
    return summary


def _pct(x: float) -> str:
    return f"{100 * x:.1f}"


def render_summary(s: dict[str, Any]) -> str:
    """The Markdown tables of one summary (the paper's layouts)."""
    c, o = s["config"], s["overall"]
    title = f"{c['agent']}" + (f" ({c['ablation']})" if c["ablation"] else "")
    for k in LEARNED_MODULES:
        if c.get(k):
            title += f", {k}: {c[k]}"
    if c.get("commander"):
        title += f", commander: {c['commander']}"
    if c.get("dialogs", "generated") != "generated":
        title += {
            "human": ", hand-written dialogs",
            "human-heldout": ", held-out hand-written dialogs",
            "human-generated": ", generated dialogs of the hand-written dialogs' instances",
            "human-heldout-generated": ", generated dialogs of the held-out dialogs' instances",
        }.get(c["dialogs"], f", {c['dialogs']} dialogs")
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
    split: str, dataset: str | os.PathLike[str] | None = None, planner: str = "lexicon"
) -> dict[str, dict[str, Any]]:
    """A planner's future-subgoal accuracy on `split`'s EDH and TfD instances and on the
    hand-written dialogs (all of them, and the held-out ones):
    ``{"edh": {family: scores}, "tfd": ..., "human": ..., "human_heldout": ...}``.
    `planner` is "lexicon" or a learned planner's spelling (see :func:`run`); the TfD
    planner reads the hand-written dialogs."""
    part = data.load(split, dataset)
    folders: dict[str, Any] = {"edh": None, "tfd": None}
    sha = None
    if planner != "lexicon":
        from hearth.learn import planner as lp

        folders = {b: str(lp.resolve(planner, b)) for b in folders}
        sha = data.manifest_sha256(part.root)
    human = _core.human_tfd_instances()
    held = _core.human_dialogs_heldout()

    def q(bench: str, raws: list[str]) -> dict[str, Any]:
        return _core.planner_quality(bench, raws, folders[bench], sha)

    return {
        "edh": q("edh", [i.raw for i in part.instances("edh")]),
        "tfd": q("tfd", [i.raw for i in part.instances("tfd")]),
        "human": q("tfd", human),
        "human_heldout": q("tfd", [h for h, x in zip(human, held, strict=True) if x]),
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
