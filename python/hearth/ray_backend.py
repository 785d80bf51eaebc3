"""``--backend ray``: evaluation and dataset generation on a Ray cluster.

``hearth eval ... --backend ray [--address ADDR]`` sends the instances to Ray workers in
chunks, one Ray task per chunk; ``hearth generate --backend ray`` does the same with the
generator's slots. What they write is what the local backend writes: the same records
(wall time aside) in the same ``results.jsonl``, the same dataset bytes and manifest.

Invariants:

- A worker checks what it is about to run against what the driver asked for before it
  runs anything: the hearth and generator versions, the sha256 of the dataset's manifest
  (it names every file's sha256) and the digest of every learned module. A worker reads
  the instances and games from its own copy of the dataset (``--data`` as given, else
  its own default folder), so a node holding another dataset fails loudly instead of
  evaluating other instances.
- A chunk whose worker dies (killed, out of memory, node lost) is run again by Ray, up to
  :data:`MAX_RETRIES` times; an error raised in a chunk (a Hearth error, a bad dataset)
  is not retried but ends the run with its message.
- Chunks finish in any order. Each finished chunk's records are appended to
  ``results.jsonl`` at once (one write, flushed to disk), so a run that is interrupted
  resumes without playing a finished chunk again; when the run is complete the file is
  rewritten in instance order, atomically.
- Generation depends only on (split, seed, slot): slots are generated in chunks on the
  workers and absorbed on the driver in slot order, stopping at the same slot as the
  local generator, so the bytes are the same.

Ray is an optional dependency (``pip install 'hearth[ray]'``); this module imports it only
when a Ray backend is used.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import socket
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

from hearth import _core, data
from hearth._core import DatasetError, HearthError, InternalError, InvalidOptionError

#: The backends of ``hearth eval`` and ``hearth generate``.
BACKENDS: tuple[str, ...] = ("local", "ray")
#: The install line of the Ray backend.
INSTALL = "pip install 'hearth[ray]' (or pip install ray)"
#: Most instances (evaluation) or slots (generation) in one Ray task.
CHUNK = 8
#: Times Ray reruns a chunk whose worker died.
MAX_RETRIES = 3
#: Seconds to wait for a cluster's address to answer before giving up.
CONNECT_TIMEOUT_S = 5.0
_ADDRESS = re.compile(
    r"^(?P<client>ray://)?(?P<host>[A-Za-z0-9_.\-]+|\[[0-9A-Fa-f:]+\]):(?P<port>\d{1,5})$"
)
_ADDRESS_FORMS = (
    "'auto' (the cluster started on this machine with `ray start --head`), HOST:PORT "
    "(a head node's address, as `ray start --head` prints it) or ray://HOST:PORT (Ray Client)"
)


def check_backend(backend: str, address: str | None) -> None:
    """Refuses an unknown backend, an address without the Ray backend, a malformed
    address, or the Ray backend without Ray installed (each error names what is
    allowed)."""
    if backend not in BACKENDS:
        raise InvalidOptionError(
            f"unknown backend {backend!r}: expected one of {', '.join(BACKENDS)}"
        )
    if backend != "ray":
        if address is not None:
            raise InvalidOptionError("--address is the Ray cluster of --backend ray")
        return
    if address is not None and address != "auto" and not _ADDRESS.match(address):
        raise InvalidOptionError(f"bad Ray address {address!r}: expected {_ADDRESS_FORMS}")
    _ray()


def _ray() -> Any:
    try:
        import ray
    except ImportError:
        raise InvalidOptionError(
            f"--backend ray needs Ray, which is not installed: {INSTALL}"
        ) from None
    if not callable(getattr(ray, "init", None)):  # e.g. a folder named ray on sys.path
        where = list(getattr(ray, "__path__", [])) or getattr(ray, "__file__", "?")
        raise InvalidOptionError(
            f"--backend ray needs Ray, but the 'ray' imported from {where} is not Ray: {INSTALL}"
        )
    return ray


def connect(address: str | None = None) -> Any:
    """The ``ray`` module, connected: an already initialised Ray is used as it is;
    otherwise `address` is joined. ``None`` follows Ray's own rule: ``$RAY_ADDRESS`` if
    set, else a cluster started on this machine with ``ray start``, else a new Ray
    instance for this process (it stops when the process ends). A HOST:PORT that does
    not answer within :data:`CONNECT_TIMEOUT_S` is refused at once (Ray itself would
    wait for minutes)."""
    ray = _ray()
    if ray.is_initialized():
        return ray
    m = _ADDRESS.match(address) if address else None
    if m is not None:
        host, port = m.group("host").strip("[]"), int(m.group("port"))
        try:
            socket.create_connection((host, port), timeout=CONNECT_TIMEOUT_S).close()
        except OSError as e:
            raise InvalidOptionError(
                f"no Ray cluster answers at {address} ({e}): start one with "
                "`ray start --head` and pass the address it prints, or leave --address "
                "out to start Ray on this machine"
            ) from None
    kwargs: dict[str, Any] = {"logging_level": "warning"}
    if address is None and not os.environ.get("RAY_ADDRESS"):
        kwargs["include_dashboard"] = False  # a new local instance: no dashboard
    try:
        ray.init(address=address, **kwargs)
    except (ConnectionError, ValueError, RuntimeError) as e:
        raise InvalidOptionError(
            f"cannot join the Ray cluster at {address or '$RAY_ADDRESS'} ({e}); "
            f"--address takes {_ADDRESS_FORMS}"
        ) from None
    return ray


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Adds ``--backend`` and ``--address`` to a subcommand's parser."""
    parser.add_argument(
        "--backend",
        choices=list(BACKENDS),
        default="local",
        help="where the work runs: local (this machine, default) or ray (a Ray cluster, "
        "one task per chunk; --workers then caps the chunks in flight; needs "
        "pip install 'hearth[ray]')",
    )
    parser.add_argument(
        "--address",
        metavar="ADDR",
        help="with --backend ray: the cluster, 'auto' or HOST:PORT of its head node "
        "(default: $RAY_ADDRESS, else the one `ray start` started here, else a new one)",
    )


# ---------------------------------------------------------------------------
# Worker side


def _versions() -> dict[str, Any]:
    return {"hearth": _core.__version__, "generator": _core.GENERATOR_VERSION}


def _where() -> str:
    try:
        import ray

        return f"Ray node {ray.util.get_node_ip_address()}"
    except Exception:  # only for the message
        return "a Ray worker"


def _check_versions(expected: dict[str, Any]) -> None:
    mine = _versions()
    if mine != expected:
        raise DatasetError(
            f"{_where()} runs hearth {mine['hearth']} (generator {mine['generator']}), the "
            f"driver {expected['hearth']} (generator {expected['generator']}): install the "
            "same hearth on every node"
        )


#: Verified dataset splits of this worker process, by (folder, split, manifest sha256).
_SPLITS: dict[tuple[str, str, str], data.SplitData] = {}


def _split(dataset: str | None, split: str, sha: str) -> data.SplitData:
    """The worker's copy of the driver's split, checked against the driver's manifest
    (every chunk; the split's files are verified when first read in this process)."""
    root = Path(dataset) if dataset is not None else data.data_dir()
    try:
        data.read_manifest(root)
        mine = data.manifest_sha256(root)
    except (DatasetError, OSError) as e:
        raise DatasetError(f"on {_where()}: {e}") from None
    if mine != sha:
        raise DatasetError(
            f"on {_where()}: the dataset at {root} is not the driver's (manifest sha256 "
            f"{mine[:16]}..., the driver's {sha[:16]}...): copy the driver's dataset there "
            "or pass --data"
        )
    key = (str(root), split, sha)
    if key not in _SPLITS:
        _SPLITS.clear()
        _SPLITS[key] = data.load(split, root, generate_missing=False)
    return _SPLITS[key]


def _module(kind: str, spelling: str | None, benchmark: str, digest: str | None) -> Any:
    """A learned module resolved on the worker, its digest checked against the run's."""
    if spelling is None:
        return None
    if kind == "planner":
        from hearth.learn import planner as lp

        folder = lp.resolve(spelling, benchmark)
        found, got = folder, None if folder is None else lp.digest(folder)
    elif kind == "perception":
        from hearth.learn import perception as lperc

        found = lperc.resolve(spelling)
        got = None if found is None else lperc.digest(found[0])
    else:
        from hearth.learn import goal_transformer as lg

        found = lg.resolve(spelling)
        got = None if found is None else lg.digest(found)
    if got != digest:
        raise DatasetError(
            f"on {_where()}: the {kind} {spelling!r} is not the driver's (digest "
            f"{(got or 'none')[:16]}..., the run's {(digest or 'none')[:16]}...)"
        )
    return found


def _instances(spec: dict[str, Any], part: data.SplitData) -> dict[str, Any]:
    if spec["dialogs"] != "generated":
        raws = _core.human_tfd_instances(spec["dialogs"] == "human-generated")
        return {i.id: i for i in (data.TfdInstance.from_json(r) for r in raws)}
    return {i.id: i for i in part.instances(spec["benchmark"])}


def _eval_chunk(spec: dict[str, Any], ids: Sequence[str]) -> list[str]:
    """One Ray task: the records of the instances `ids` (in that order)."""
    from hearth import evaluation

    _check_versions(spec["versions"])
    part = _split(spec["dataset"], spec["split"], spec["manifest_sha256"])
    by_id = _instances(spec, part)
    missing = [i for i in ids if i not in by_id]
    if missing:
        raise DatasetError(f"on {_where()}: no instances {missing[:3]} in {part.root}")
    todo = [by_id[i] for i in ids]
    games = None
    if spec["benchmark"] == "edh":
        every = {g.id: g.raw for g in part.instances("games")}
        games = {i.game: every[i.game] for i in todo}
    lines: list[str] = []
    if spec["rust"]:
        bench = spec["benchmark"]
        batches = evaluation._rust_batches(
            spec["agent"],
            bench,
            todo,
            games,
            spec["seed"],
            1,
            spec["commander"],
            spec["ablation"],
            _module("planner", spec["planner"], bench, spec["planner_sha256"]),
            part.root,
            _module("perception", spec["perception"], bench, spec["perception_sha256"]),
            _module("explorer", spec["explorer"], bench, spec["explorer_sha256"]),
        )
    else:
        jobs = [(i.raw, games[i.game] if games else None) for i in todo]
        batches = evaluation._policy_batches(
            spec["factory"], spec["label"], spec["benchmark"], jobs, spec["seed"], 1,
            spec["commander"],
        )  # fmt: skip
    for got in batches:
        lines.extend(got)
    return lines


def _slots_chunk(versions: dict[str, Any], args: tuple[Any, ...]) -> list[dict[str, Any]]:
    """One Ray task: generator slots ``start .. start + count`` of a split."""
    _check_versions(versions)
    name, seed, start, count, families, expert, dialogs = args
    return list(_core.generate_slots(name, seed, start, count, families, expert, 1, dialogs))


# ---------------------------------------------------------------------------
# Driver side


def _absolute(spelling: str | None) -> str | None:
    """A module spelling with its folder (``name:DIR``) made absolute: workers resolve
    it from another working directory."""
    if spelling is None or ":" not in spelling:
        return spelling
    name, _, folder = spelling.partition(":")
    return f"{name}:{Path(folder).expanduser().resolve()}"


def _in_flight(ray: Any, workers: int) -> int:
    if workers > 0:
        return workers
    cpus = int(ray.cluster_resources().get("CPU", 1))
    return max(2, 2 * cpus)


def _run_ordered(
    ray: Any, task: Any, fixed: Any, args: Sequence[Any], window: int, what: str
) -> Iterator[tuple[int, Any]]:
    """``(index, result)`` of ``task.remote(fixed, args[i])`` for every i, as they finish,
    at most `window` in flight; what is still pending is cancelled if the caller stops."""
    pending: dict[Any, int] = {}
    nxt = 0
    try:
        while nxt < len(args) or pending:
            while nxt < len(args) and len(pending) < window:
                pending[task.remote(fixed, args[nxt])] = nxt
                nxt += 1
            ready, _ = ray.wait(list(pending), num_returns=1)
            for ref in ready:
                k = pending.pop(ref)
                yield k, _get(ray, ref, what)
    finally:
        for ref in pending:
            ray.cancel(ref)


def _get(ray: Any, ref: Any, what: str) -> Any:
    try:
        return ray.get(ref)
    except ray.exceptions.RayTaskError as e:
        cause = getattr(e, "cause", None)
        if isinstance(cause, HearthError):
            raise cause from None
        raise InternalError(f"{what} failed on a Ray worker: {e}") from None
    except ray.exceptions.RayError as e:  # the worker died more than MAX_RETRIES times
        raise InternalError(
            f"{what} was lost after {MAX_RETRIES} retries: {type(e).__name__}: {e}"
        ) from None


def eval_batches(
    *,
    address: str | None,
    workers: int,
    todo: Sequence[Any],
    rust: bool,
    agent: Any,
    factory: Any,
    label: str,
    benchmark: str,
    split: str,
    dataset: str | None,
    root: Path,
    dialogs: str,
    seed: int,
    commander: str,
    ablation: str | None,
    config: dict[str, Any],
    planner: str | None,
    perception: str | None,
    explorer: str | None,
) -> Iterator[list[str]]:
    """The records of `todo` (instances), one chunk's at a time as chunks finish on the
    Ray workers (not in instance order: see :func:`in_order`). `workers` caps the chunks
    in flight (0: twice the cluster's CPUs). The module spellings are ``None`` when the
    run uses none (the lexicon, the oracle, frontier exploration)."""
    if not todo:
        return
    ray = connect(address)
    spec = {
        "versions": _versions(),
        "dataset": None if dataset is None else str(Path(dataset).expanduser().resolve()),
        "split": split,
        "manifest_sha256": data.manifest_sha256(root),
        "benchmark": benchmark,
        "dialogs": dialogs,
        "rust": rust,
        "agent": agent if rust else None,
        "factory": None if rust else factory,
        "label": label,
        "seed": seed,
        "commander": commander,
        "ablation": ablation,
        "planner": _absolute(planner),
        "planner_sha256": config.get("planner_sha256"),
        "perception": _absolute(perception),
        "perception_sha256": config.get("perception_sha256"),
        "explorer": _absolute(explorer),
        "explorer_sha256": config.get("explorer_sha256"),
    }
    try:
        fixed = ray.put(spec)
    except Exception as e:  # any pickling failure of a policy object
        raise InvalidOptionError(
            f"{label}: the policy must pickle to run on Ray ({e}); pass 'module:factory' "
            "or a factory function instead"
        ) from None
    window = _in_flight(ray, workers)
    size = max(1, min(CHUNK, math.ceil(len(todo) / window)))
    ids = [i.id for i in todo]
    chunks = [ids[k : k + size] for k in range(0, len(ids), size)]
    task = ray.remote(num_cpus=1, max_retries=MAX_RETRIES)(_eval_chunk)
    finished = _run_ordered(ray, task, fixed, chunks, window, f"{label} {benchmark}")
    try:
        for _, lines in finished:
            yield lines
    finally:
        finished.close()  # cancels the chunks still running


def in_order(lines: Sequence[str], instances: Sequence[Any]) -> list[str]:
    """Result lines sorted into the order of `instances` (by the records' ids)."""
    rank = {i.id: k for k, i in enumerate(instances)}
    return sorted(lines, key=lambda line: rank[json.loads(line)["id"]])


def slots(address: str | None, workers: int = 0) -> Any:
    """A slot source for :func:`hearth.data.generate`: ``source(name, seed, families,
    expert, limit, wanted, dialogs)`` yields the generator's slots of a split in slot order,
    generated in chunks on the Ray workers (`workers` caps the chunks in flight; 0: twice
    the cluster's CPUs)."""
    ray = connect(address)
    window = _in_flight(ray, workers)
    task = ray.remote(num_cpus=1, max_retries=MAX_RETRIES)(_slots_chunk)

    def source(
        name: str,
        seed: int,
        families: list[str] | None,
        expert: str,
        limit: int,
        wanted: int,
        dialogs: str = "standard",
    ) -> Iterator[dict[str, Any]]:
        size = max(1, min(CHUNK, math.ceil(wanted / window)))
        args = [
            (name, seed, s, min(size, limit - s), families, expert, dialogs)
            for s in range(0, limit, size)
        ]
        done: dict[int, list[dict[str, Any]]] = {}
        nxt = 0
        finished = _run_ordered(ray, task, _versions(), args, window, f"generating {name}")
        try:
            for k, got in finished:
                done[k] = got
                while nxt in done:
                    yield from done.pop(nxt)
                    nxt += 1
        finally:
            finished.close()  # cancels the chunks still running

    return source


__all__ = [
    "BACKENDS",
    "CHUNK",
    "INSTALL",
    "MAX_RETRIES",
    "add_arguments",
    "check_backend",
    "connect",
    "eval_batches",
    "in_order",
    "slots",
]
