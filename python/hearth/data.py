"""TEACh-style datasets: generation to a cache directory, verified loading.

A dataset is a directory with ``manifest.json`` and, per split, four JSON Lines
files: ``games.jsonl`` (whole game records), ``edh.jsonl``, ``tfd.jsonl`` and
``tatc.jsonl`` (benchmark instances). Frames are never stored: every game replays
deterministically from its floorplan, seed and actions.

Invariants:

- The manifest names the format, game-record and generator versions, the seed,
  the expert mode, per-split counts and statistics, and the size and sha256 of
  every file. Nothing else on disk is trusted: a file is verified against the
  manifest every time it is opened, so a missing, truncated or edited file, or a
  dataset written by another version, raises :class:`hearth.DatasetError` naming
  the file and the problem.
- Generation writes into a private staging directory next to the target and
  renames it into place only when every file and the manifest are complete, so
  an interrupted run never leaves a dataset that loads.
- Same arguments, same bytes: the output depends only on the seed, the sizes,
  the families and the expert mode (never on ``workers`` or on timing).

Example:
    >>> import hearth.data
    >>> valid = hearth.data.load("valid_seen")  # generates the default set on first use
    >>> game = next(valid.games())
    >>> game.task.family, len(game.dialog)
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import sys
from collections.abc import Callable, Generator, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hearth import _core
from hearth._core import DatasetError, InvalidOptionError, UnknownSplitError
from hearth._progress import Progress

#: Layout version of the dataset directory (manifest keys, file names).
DATASET_FORMAT = 1
#: The cache subdirectory of this build's datasets.
DATASET_VERSION = f"v{DATASET_FORMAT}.{_core.GAME_FORMAT_VERSION}.{_core.GENERATOR_VERSION}"
#: Every split name.
SPLITS: tuple[str, ...] = tuple(_core.SPLITS)
#: Default games per split, following TEACh (about 1,482 / 181 / 612).
#: The generator's dialog styles (:func:`generate`'s ``dialogs``).
DIALOG_STYLES: tuple[str, ...] = ("standard", "varied")
DEFAULT_SIZES: dict[str, int] = {"train": 1500, "valid_seen": 180, "valid_unseen": 600}
#: Sizes of the optional test splits (``hearth generate --test``).
TEST_SIZES: dict[str, int] = {"test_seen": 180, "test_unseen": 600}
#: The files of a split, by kind.
KINDS: dict[str, str] = {
    "games": "games.jsonl",
    "edh": "edh.jsonl",
    "tfd": "tfd.jsonl",
    "tatc": "tatc.jsonl",
}
MANIFEST = "manifest.json"
#: Slots generated per call into the core (progress is reported between calls).
_CHUNK = 16


def data_dir() -> Path:
    """Where datasets live: ``$HEARTH_DATA``, else ``~/.cache/hearth/<version>``."""
    env = os.environ.get("HEARTH_DATA")
    if env:
        return Path(env).expanduser()
    cache = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(cache) / "hearth" / DATASET_VERSION


def _check_split(name: str) -> str:
    if name not in SPLITS:
        raise UnknownSplitError(f"unknown split {name!r}: expected one of {', '.join(SPLITS)}")
    return name


# ---------------------------------------------------------------------------
# Records


@dataclass(frozen=True)
class Task:
    """A TEACh task: its family name and parameters, as TEACh writes them."""

    family: str
    params: tuple[str, ...]

    @property
    def description(self) -> str:
        """The task in words (what the commander is told)."""
        return _core.task_description(self.family, list(self.params))

    def to_dict(self) -> dict[str, Any]:
        """The ``{"family", "params"}`` form the environments' options take."""
        return {"family": self.family, "params": list(self.params)}


@dataclass(frozen=True)
class Utterance:
    """One dialog turn: speaker ("Commander"/"Follower"), text, and the index of
    the first follower action after it."""

    speaker: str
    text: str
    at: int


@dataclass(frozen=True)
class Action:
    """One recorded follower action and its outcome."""

    action: int
    x: float
    y: float
    success: bool
    failure: str | None
    target: int | None

    @property
    def name(self) -> str:
        """The action's name (e.g. "Pickup")."""
        return _core.action_names()[self.action]


@dataclass(frozen=True)
class Subgoal:
    """A (verb, object class) subgoal, e.g. ("Pickup", "Mug")."""

    verb: str
    object: str


def _task(d: Mapping[str, Any]) -> Task:
    return Task(d["family"], tuple(d["params"]))


def _dialog(items: Sequence[Mapping[str, Any]]) -> tuple[Utterance, ...]:
    return tuple(Utterance(u["speaker"], u["text"], u["at"]) for u in items)


def _subgoals(items: Sequence[Mapping[str, Any]]) -> tuple[Subgoal, ...]:
    return tuple(Subgoal(s["verb"], s["class"]) for s in items)


def _failure(f: Any) -> str | None:
    if f is None:
        return None
    return f if isinstance(f, str) else next(iter(f))


@dataclass(frozen=True)
class Game:
    """A whole recorded game: home, task, dialog, actions, commander calls."""

    id: str
    floorplan: int
    seed: int
    task: Task
    dialog: tuple[Utterance, ...]
    actions: tuple[Action, ...]
    commander: tuple[tuple[str, str | None, int], ...]
    final_state: str
    raw: str = field(repr=False, compare=False)

    @classmethod
    def from_json(cls, line: str) -> Game:
        """Parses one ``games.jsonl`` line."""
        d = json.loads(line)
        actions = tuple(
            Action(a["action"], a["x"], a["y"], a["success"], _failure(a["failure"]), a["target"])
            for a in d["actions"]
        )
        calls = tuple((c["call"], c["arg"], c["at"]) for c in d["commander"])
        return cls(
            d["id"],
            d["floorplan"],
            d["seed"],
            _task(d["task"]),
            _dialog(d["dialog"]),
            actions,
            calls,
            d["final_state"],
            line,
        )

    @property
    def room(self) -> str:
        """The room type of its floorplan."""
        return _core.room_type(self.floorplan)

    def replay(self) -> int:
        """Replays the game from its initial state; returns the number of actions.

        Raises :class:`hearth.ReplayError` naming the first action whose outcome
        differs, or if the final state is not the recorded one.
        """
        n, _ = _core.replay_game(self.raw)
        return n


@dataclass(frozen=True)
class EdhInstance:
    """An EDH instance: finish the segment ``[start, end)`` of a game, given the
    dialog and actions before ``start``."""

    id: str
    game: str
    floorplan: int
    seed: int
    task: Task
    start: int
    end: int
    dialog: tuple[Utterance, ...]
    history_subgoals: tuple[Subgoal, ...]
    future_subgoals: tuple[Subgoal, ...]
    expected: tuple[dict[str, Any], ...]
    expected_init: tuple[int, int]
    init_gc: tuple[int, int]
    final_gc: tuple[int, int]
    raw: str = field(repr=False, compare=False)

    @property
    def ref_len(self) -> int:
        """The reference length L* (actions in the segment)."""
        return self.end - self.start

    @classmethod
    def from_json(cls, line: str) -> EdhInstance:
        """Parses one ``edh.jsonl`` line."""
        d = json.loads(line)
        return cls(
            d["id"],
            d["game"],
            d["floorplan"],
            d["seed"],
            _task(d["task"]),
            d["start"],
            d["end"],
            _dialog(d["dialog_history"]),
            _subgoals(d["history_subgoals"]),
            _subgoals(d["future_subgoals"]),
            tuple(d["expected"]),
            tuple(d["expected_init"]),
            tuple(d["init_gc"]),
            tuple(d["final_gc"]),
            line,
        )


@dataclass(frozen=True)
class TfdInstance:
    """A TfD instance: the whole dialog and the initial state; do the whole task."""

    id: str
    game: str
    floorplan: int
    seed: int
    task: Task
    dialog: tuple[Utterance, ...]
    future_subgoals: tuple[Subgoal, ...]
    ref_len: int
    init_gc: tuple[int, int]
    final_gc: tuple[int, int]
    raw: str = field(repr=False, compare=False)

    @classmethod
    def from_json(cls, line: str) -> TfdInstance:
        """Parses one ``tfd.jsonl`` line."""
        d = json.loads(line)
        return cls(
            d["id"],
            d["game"],
            d["floorplan"],
            d["seed"],
            _task(d["task"]),
            _dialog(d["dialog"]),
            _subgoals(d["future_subgoals"]),
            d["ref_len"],
            tuple(d["init_gc"]),
            tuple(d["final_gc"]),
            line,
        )


@dataclass(frozen=True)
class TatcInstance:
    """A TATC instance: a home and a task for a commander/follower pair."""

    id: str
    game: str
    floorplan: int
    seed: int
    task: Task
    ref_len: int
    init_gc: tuple[int, int]
    raw: str = field(repr=False, compare=False)

    @property
    def dialog(self) -> tuple[Utterance, ...]:
        """TATC starts with no dialog: the agents make their own."""
        return ()

    @classmethod
    def from_json(cls, line: str) -> TatcInstance:
        """Parses one ``tatc.jsonl`` line."""
        d = json.loads(line)
        return cls(
            d["id"],
            d["game"],
            d["floorplan"],
            d["seed"],
            _task(d["task"]),
            d["ref_len"],
            tuple(d["init_gc"]),
            line,
        )


_PARSERS = {"games": Game, "edh": EdhInstance, "tfd": TfdInstance, "tatc": TatcInstance}


# ---------------------------------------------------------------------------
# Loading


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def read_manifest(path: Path) -> dict[str, Any]:
    """Reads and checks a dataset's manifest (versions and shape)."""
    file = path / MANIFEST
    if not file.is_file():
        raise DatasetError(f"no dataset at {path}: {MANIFEST} is missing (run `hearth generate`)")
    try:
        m = json.loads(file.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise DatasetError(f"{file}: not a valid manifest ({e})") from None
    if not isinstance(m, dict) or m.get("dataset") != "hearth-teach":
        raise DatasetError(f"{file}: not a hearth dataset manifest")
    want = {
        "format_version": DATASET_FORMAT,
        "game_format_version": _core.GAME_FORMAT_VERSION,
        "generator_version": _core.GENERATOR_VERSION,
    }
    for key, expected in want.items():
        if m.get(key) != expected:
            raise DatasetError(
                f"{file}: {key} is {m.get(key)!r} but this hearth {_core.__version__} reads "
                f"{expected}; regenerate it with `hearth generate --force --out {path}`"
            )
    for key in ("splits", "files"):
        if not isinstance(m.get(key), dict):
            raise DatasetError(f"{file}: the manifest has no {key!r} table")
    return m


class SplitData:
    """One split of a loaded dataset.

    The iterators verify the file's size and sha256 against the manifest each
    time they open it, then parse it line by line. ``instances(kind)`` keeps a
    verified list in memory for repeated random access (the environments use it).
    """

    def __init__(self, root: Path, name: str, manifest: dict[str, Any]) -> None:
        self.root = root
        self.name = name
        self._manifest = manifest
        self._cache: dict[str, list[Any]] = {}

    def __repr__(self) -> str:
        c = self.stats["counts"]
        return (
            f"SplitData({self.name!r}, games={c['games']}, edh={c['edh']}, "
            f"tfd={c['tfd']}, root={str(self.root)!r})"
        )

    def __len__(self) -> int:
        return int(self.stats["counts"]["games"])

    @property
    def stats(self) -> dict[str, Any]:
        """Counts and statistics of this split from the manifest."""
        return self._manifest["splits"][self.name]

    def _lines(self, kind: str) -> list[str]:
        rel = f"{self.name}/{KINDS[kind]}"
        entry = self._manifest["files"].get(rel)
        file = self.root / rel
        if entry is None:
            raise DatasetError(f"{self.root / MANIFEST}: no entry for {rel}")
        try:
            data = file.read_bytes()
        except FileNotFoundError:
            raise DatasetError(f"{file}: missing (the manifest lists it)") from None
        except OSError as e:
            raise DatasetError(f"{file}: cannot be read ({e})") from None
        if len(data) != entry["bytes"]:
            what = "truncated" if len(data) < entry["bytes"] else "longer than recorded"
            raise DatasetError(
                f"{file}: {what}: {len(data)} bytes, the manifest says {entry['bytes']}"
            )
        digest = _sha256(data)
        if digest != entry["sha256"]:
            raise DatasetError(
                f"{file}: edited after generation: sha256 {digest[:16]}..., "
                f"the manifest says {entry['sha256'][:16]}..."
            )
        lines = data.decode("utf-8").splitlines()
        if len(lines) != entry["records"]:
            raise DatasetError(
                f"{file}: {len(lines)} records, the manifest says {entry['records']}"
            )
        return lines

    def _iter(self, kind: str) -> Iterator[Any]:
        parse = _PARSERS[kind].from_json
        file = self.root / self.name / KINDS[kind]
        for i, line in enumerate(self._lines(kind)):
            try:
                yield parse(line)
            except (KeyError, TypeError, ValueError) as e:
                raise DatasetError(f"{file}: record {i + 1} is malformed ({e!r})") from None

    def games(self) -> Iterator[Game]:
        """The game records, in order."""
        return self._iter("games")

    def edh_instances(self) -> Iterator[EdhInstance]:
        """The EDH instances, in order."""
        return self._iter("edh")

    def tfd_instances(self) -> Iterator[TfdInstance]:
        """The TfD instances (one per game), in order."""
        return self._iter("tfd")

    def tatc_instances(self) -> Iterator[TatcInstance]:
        """The TATC instances (one per game), in order."""
        return self._iter("tatc")

    def instances(self, kind: str) -> list[Any]:
        """All records of `kind` ("games", "edh", "tfd", "tatc") as a cached list."""
        if kind not in KINDS:
            raise InvalidOptionError(f"unknown kind {kind!r}: expected one of {', '.join(KINDS)}")
        if kind not in self._cache:
            self._cache[kind] = list(self._iter(kind))
        return self._cache[kind]


class Dataset:
    """A verified dataset directory (see the module docs)."""

    def __init__(self, path: str | os.PathLike[str] | None = None) -> None:
        self.root = Path(path) if path is not None else data_dir()
        self.manifest = read_manifest(self.root)

    @property
    def splits(self) -> list[str]:
        """The splits it holds."""
        return list(self.manifest["splits"])

    def split(self, name: str) -> SplitData:
        """One split; :class:`hearth.UnknownSplitError` for a bad name,
        :class:`hearth.DatasetError` if this dataset was generated without it."""
        _check_split(name)
        if name not in self.manifest["splits"]:
            raise DatasetError(
                f"{self.root}: no {name!r} split here (it has {', '.join(self.splits)}); "
                f"generate it with `hearth generate --out {self.root} --size {name}=N --force`"
            )
        return SplitData(self.root, name, self.manifest)


def load(
    split: str,
    path: str | os.PathLike[str] | None = None,
    *,
    generate_missing: bool = True,
) -> SplitData:
    """Opens one split of the dataset at `path` (default :func:`data_dir`).

    When there is no dataset there at all and `generate_missing` is true, the
    default dataset is generated first (about two minutes on two cores). A
    dataset that is there but damaged or of another version is never silently
    replaced: :class:`hearth.DatasetError` says what to do.
    """
    _check_split(split)
    root = Path(path) if path is not None else data_dir()
    if generate_missing and not (root / MANIFEST).exists():
        sizes = dict(DEFAULT_SIZES)
        if split in TEST_SIZES:
            sizes.update(TEST_SIZES)
        print(f"hearth: no dataset at {root}; generating the default one", file=sys.stderr)
        generate(root, sizes=sizes)
    return Dataset(root).split(split)


# ---------------------------------------------------------------------------
# Generation


def _new_split_stats(requested: int) -> dict[str, Any]:
    return {
        "requested": requested,
        "slots": 0,
        "counts": {"games": 0, "edh": 0, "tfd": 0, "tatc": 0},
        "by_family": {},
        "by_room": {},
        "floorplans": [],
    }


def _absorb(stats: dict[str, Any], slot: dict[str, Any], out: dict[str, list[str]]) -> None:
    stats["slots"] += 1
    fam = stats["by_family"].setdefault(
        slot["family"],
        {"games": 0, "edh": 0, "ref_len_sum": 0, "attempts": 0, "rejected": {}, "skipped": 0},
    )
    for _, _, outcome in slot["attempts"]:
        if outcome in ("infeasible", "scene"):
            fam["skipped"] += 1
            continue
        fam["attempts"] += 1
        if outcome != "ok":
            fam["rejected"][outcome] = fam["rejected"].get(outcome, 0) + 1
    if slot["game"] is None:
        return
    out["games"].append(slot["game"])
    out["edh"].extend(slot["edh"])
    out["tfd"].append(slot["tfd"])
    out["tatc"].append(slot["tatc"])
    n_edh = len(slot["edh"])
    for key, n in (("games", 1), ("edh", n_edh), ("tfd", 1), ("tatc", 1)):
        stats["counts"][key] += n
    fam["games"] += 1
    fam["edh"] += n_edh
    fam["ref_len_sum"] += slot["ref_len"]
    room = stats["by_room"].setdefault(slot["room"], {"games": 0, "edh": 0})
    room["games"] += 1
    room["edh"] += n_edh
    fp = json.loads(slot["tatc"])["floorplan"]
    if fp not in stats["floorplans"]:
        stats["floorplans"].append(fp)


def _finish_stats(stats: dict[str, Any]) -> None:
    stats["floorplans"].sort()
    for fam in stats["by_family"].values():
        games = fam["games"]
        fam["mean_ref_len"] = round(fam.pop("ref_len_sum") / games, 2) if games else None
        rejected = sum(fam["rejected"].values())
        fam["rejection_rate"] = round(rejected / fam["attempts"], 4) if fam["attempts"] else None
    stats["by_family"] = dict(sorted(stats["by_family"].items()))
    stats["by_room"] = dict(sorted(stats["by_room"].items()))


def _generate_split(
    name: str,
    n: int,
    seed: int,
    families: list[str] | None,
    expert: str,
    workers: int,
    progress: Progress | None,
    source: Callable[..., Generator[dict[str, Any], None, None]] | None = None,
    dialogs: str = "standard",
) -> tuple[dict[str, Any], dict[str, list[str]]]:
    stats = _new_split_stats(n)
    out: dict[str, list[str]] = {k: [] for k in KINDS}
    start, limit = 0, 4 * n
    if source is not None:  # another backend's slots (ray_backend.slots), in slot order
        slots = source(name, seed, families, expert, limit, n, dialogs)
        try:
            for slot in slots:
                if stats["counts"]["games"] >= n:
                    break
                _absorb(stats, slot, out)
                if progress is not None:
                    progress.update(stats["counts"]["games"])
        finally:
            slots.close()
        _finish_stats(stats)
        return stats, out
    while stats["counts"]["games"] < n and start < limit:
        # Never much more than the games still needed (small splits stay cheap).
        count = min(_CHUNK, limit - start, max(2 * (n - stats["counts"]["games"]), 2))
        chunk = _core.generate_slots(name, seed, start, count, families, expert, workers, dialogs)
        for slot in chunk:
            if stats["counts"]["games"] >= n:
                break
            _absorb(stats, slot, out)
        if progress is not None:
            progress.update(stats["counts"]["games"])
        start += count
    _finish_stats(stats)
    return stats, out


def _write(path: Path, data: bytes) -> None:
    with open(path, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())


def atomic_write(path: str | os.PathLike[str], payload: str | bytes) -> Path:
    """Writes `payload` (text as UTF-8) to `path` all at once: a temporary file next to
    it, flushed to disk, then renamed over it, so a crash never leaves half a file."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = target.with_name(f".{target.name}.tmp-{os.getpid()}")
    try:
        _write(tmp, payload.encode("utf-8") if isinstance(payload, str) else payload)
        os.replace(tmp, target)
    finally:
        if tmp.exists():
            tmp.unlink()
    return target


def manifest_sha256(root: str | os.PathLike[str]) -> str:
    """The sha256 (hex) of the manifest of the dataset at `root`: it names the dataset,
    since the manifest holds the sha256 of every file."""
    return hashlib.sha256((Path(root) / MANIFEST).read_bytes()).hexdigest()


def _encode(lines: list[str]) -> bytes:
    return "".join(line + "\n" for line in lines).encode("utf-8")


def _remove_stale_partials(target: Path) -> None:
    for p in target.parent.glob(f".{target.name}.partial-*"):
        try:
            pid = int(p.name.rsplit("-", 1)[1])
            os.kill(pid, 0)  # still running: leave it alone
        except ProcessLookupError:
            shutil.rmtree(p, ignore_errors=True)
        except (ValueError, PermissionError, OSError):
            continue


def generate(
    path: str | os.PathLike[str] | None = None,
    *,
    sizes: Mapping[str, int] | None = None,
    seed: int = 0,
    families: Sequence[str] | None = None,
    expert: str = "human",
    dialogs: str = "standard",
    workers: int = 0,
    force: bool = False,
    progress: bool = True,
    backend: str = "local",
    address: str | None = None,
) -> dict[str, Any]:
    """Generates a dataset into `path` (default :func:`data_dir`); returns its manifest.

    Args:
        path: the dataset directory (created; its parent must be writable).
        sizes: games per split (default :data:`DEFAULT_SIZES`).
        seed: the base seed; every split and slot derives its own from it.
        families: only these TEACh families (default all 12), cycled in order.
        expert: "human" (human-like demonstrations, the default) or "shortest".
        dialogs: "standard" (the default) or "varied": the same homes, tasks and
            actions with dialogs worded more as people word them (indirect
            and two-part task statements, several steps in one message, the
            commander's slips, TEACh players' object names, unsure hints, late
            answers). Recorded in the manifest's request when not "standard".
        workers: generator threads (0: one per core); never changes the output.
        force: replace an existing dataset (otherwise an identical one is kept
            and a different one is an error).
        progress: draw a progress bar on stderr.
        backend: "local" (this machine's threads) or "ray" (chunks of slots on a Ray
            cluster, the same bytes; `workers` then caps the chunks in flight).
        address: the Ray cluster (see :func:`hearth.ray_backend.connect`).
    """
    from hearth import ray_backend

    ray_backend.check_backend(backend, address)
    target = Path(path) if path is not None else data_dir()
    sizes = dict(DEFAULT_SIZES if sizes is None else sizes)
    for name, n in sizes.items():
        _check_split(name)
        if not isinstance(n, int) or n < 1:
            raise InvalidOptionError(
                f"split {name!r}: the number of games must be a positive integer"
            )
    if expert not in ("human", "shortest"):
        raise InvalidOptionError(f"unknown expert mode {expert!r}: expected 'human' or 'shortest'")
    fams = None if families is None else list(families)
    if fams is not None:
        allowed = _core.task_families()
        bad = [f for f in fams if f not in allowed]
        if bad or not fams:
            raise _core.InvalidTaskError(
                f"unknown task families {bad}: expected some of {', '.join(allowed)}"
            )
    if dialogs not in DIALOG_STYLES:
        raise InvalidOptionError(
            f"unknown dialog style {dialogs!r}: expected one of {', '.join(DIALOG_STYLES)}"
        )
    request: dict[str, Any] = {"seed": seed, "expert": expert, "families": fams, "sizes": sizes}
    if dialogs != "standard":  # a standard dataset's manifest is as it always was
        request["dialogs"] = dialogs
    if (target / MANIFEST).exists() and not force:
        try:
            old = read_manifest(target)
        except DatasetError:
            old = None
        if old is not None and old.get("request") == request:
            return old
        raise DatasetError(
            f"{target}: a different or damaged dataset is already there; "
            f"pass force=True (--force) to replace it"
        )
    target.parent.mkdir(parents=True, exist_ok=True)
    _remove_stale_partials(target)
    staging = target.parent / f".{target.name}.partial-{os.getpid()}"
    shutil.rmtree(staging, ignore_errors=True)
    staging.mkdir()
    try:
        manifest: dict[str, Any] = {
            "dataset": "hearth-teach",
            "format_version": DATASET_FORMAT,
            "game_format_version": _core.GAME_FORMAT_VERSION,
            "generator_version": _core.GENERATOR_VERSION,
            "hearth_version": _core.__version__,
            "request": request,
            "splits": {},
            "files": {},
        }
        source = ray_backend.slots(address, workers) if backend == "ray" else None
        for name in [s for s in SPLITS if s in sizes]:
            bar = Progress(f"{name:<12}", sizes[name], unit="games") if progress else None
            stats, out = _generate_split(
                name, sizes[name], seed, fams, expert, workers, bar, source, dialogs
            )
            if bar is not None:
                bar.close()
            if stats["counts"]["games"] < sizes[name]:
                raise DatasetError(
                    f"split {name!r}: only {stats['counts']['games']} of {sizes[name]} games "
                    f"could be generated in {stats['slots']} slots (families {fams})"
                )
            (staging / name).mkdir()
            for kind, file in KINDS.items():
                data = _encode(out[kind])
                _write(staging / name / file, data)
                manifest["files"][f"{name}/{file}"] = {
                    "bytes": len(data),
                    "records": len(out[kind]),
                    "sha256": _sha256(data),
                }
            manifest["splits"][name] = stats
        text = json.dumps(manifest, indent=1, sort_keys=True) + "\n"
        _write(staging / MANIFEST, text.encode("utf-8"))
        _swap_into_place(staging, target)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return manifest


def _swap_into_place(staging: Path, target: Path) -> None:
    """Renames the complete staging directory to `target` (replacing an old one)."""
    old = None
    if target.exists():
        old = target.parent / f".{target.name}.old-{os.getpid()}"
        shutil.rmtree(old, ignore_errors=True)
        target.rename(old)
    staging.rename(target)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


__all__ = [
    "DATASET_VERSION",
    "DEFAULT_SIZES",
    "KINDS",
    "SPLITS",
    "TEST_SIZES",
    "Action",
    "Dataset",
    "EdhInstance",
    "Game",
    "SplitData",
    "Subgoal",
    "Task",
    "TatcInstance",
    "TfdInstance",
    "Utterance",
    "data_dir",
    "generate",
    "load",
    "read_manifest",
]
