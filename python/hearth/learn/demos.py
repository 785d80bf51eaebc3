"""Demonstrations: the recorded games of a split replayed in the simulator, as training data.

Each item is one benchmark instance (EDH or TfD) with its dialog, the actions before it
(EDH's history), the actions to predict (ending with Stop) and the egocentric frames
before each of them, rendered at ``size`` x ``size`` by the core exactly as the benchmark
envs render them.

Rules:

- A game is replayed with :class:`hearth.Sim` from its floorplan and seed, action by
  action. Every outcome is checked against the record (success, failure code and target
  object) and the task must be complete at the end of the game; any divergence raises
  :class:`hearth.ReplayError` naming the game and the action. The Gymnasium envs are not
  used because they end an episode at success, and about one game in six goes on a few
  actions after its task is done (turning the tap off, stepping back).
- The follower's ``Text`` action (id 17) is stepped when a record has one (a no-op in the
  simulator) but never appears in an item: the follower's words are in the dialog.
  Records of this generator contain none.
- The target of an action (its ``classes`` entry) is the object type id
  (:func:`hearth.object_types`) of the object the recorded click resolved to, or -1 when
  the action is not an interaction or hit nothing.
- An EDH item's future is the segment ``[start, end)`` of its game plus a final Stop; its
  frames are those before actions ``start .. end`` (the last is the frame Stop is decided
  on); its history is every action before ``start`` (frames only with
  ``history_frames=True``; the benchmark envs do not give them to a policy by default).
  A TfD item's future is the whole game plus Stop, with no history.
- Replay is deterministic, so items are a pure function of the dataset, the instance,
  ``size`` and ``observations``. With ``cache_dir`` they are kept on disk (one ``.npz``
  of actions plus one ``.npy`` per observation kind and instance, memory-mapped when
  read), under a key file that names the dataset's manifest sha256: a cache made from
  another dataset is refused with :class:`hearth.DatasetError`.

Example:
    >>> from hearth.learn import Demonstrations
    >>> demos = Demonstrations("train", benchmark="edh", size=64, per_family=10)
    >>> item = demos[0]
    >>> item["rgb"].shape, item["actions"][-1]  # (T, 64, 64, 3), 0 (Stop)
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import re
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from hearth import _core
from hearth import data as hdata
from hearth._core import DatasetError, InvalidOptionError, ReplayError

try:  # A torch Dataset when torch is there (hearth itself never needs torch).
    from torch.utils.data import Dataset as _Base
except ImportError:  # pragma: no cover - torch is optional
    _Base = object  # type: ignore[assignment,misc]

#: The benchmarks whose instances can be replayed.
BENCHMARKS = ("edh", "tfd")
#: Observation kinds an item can carry (the benchmark envs' names and dtypes).
FRAME_KINDS = ("rgb", "depth", "semantic", "instance")
#: Action ids.
STOP, TEXT = 0, 17
#: Interaction action ids (Pickup .. Pour): those with a target object.
INTERACTIONS = range(9, 17)
#: The class id of "no target".
NO_CLASS = -1
#: Version of the cache layout (part of the cache key).
CACHE_FORMAT = 1
_CAMEL = re.compile(r"(?<!^)(?=[A-Z])")


# ---------------------------------------------------------------------------
# The dataset


def open_split(split: str, data: Any = None) -> hdata.SplitData:
    """One split of `data`: a dataset folder, a :class:`hearth.data.Dataset`, a
    :class:`hearth.data.SplitData` (of any split of the same dataset) or ``None`` (the
    default dataset, generated on first use like the benchmark envs do)."""
    if isinstance(data, hdata.SplitData):
        return data if data.name == split else hdata.Dataset(data.root).split(split)
    if isinstance(data, hdata.Dataset):
        return data.split(split)
    if data is not None and not isinstance(data, (str, os.PathLike)):
        raise InvalidOptionError(
            f"data must be a dataset folder, a hearth.data.Dataset, a SplitData or None; "
            f"got {type(data).__name__}"
        )
    return hdata.load(split, data)


def dataset_root(data: Any = None) -> Path:
    """The folder of `data` (as :func:`open_split` takes it); ``None`` is the default."""
    if isinstance(data, (hdata.SplitData, hdata.Dataset)):
        return Path(data.root)
    return Path(data) if data is not None else hdata.data_dir()


def manifest_sha256(data: Any = None) -> str:
    """The sha256 (hex) of the dataset's ``manifest.json``: it names the dataset, since the
    manifest holds the sha256 of every file (the evaluator's ``run.json`` keeps its first 16
    digits). Raises :class:`hearth.DatasetError` when there is no valid dataset there."""
    root = dataset_root(data)
    hdata.read_manifest(root)  # a clear error for a missing or foreign dataset
    return hdata.manifest_sha256(root)


def _check_families(families: Sequence[str] | None) -> tuple[str, ...] | None:
    if families is None:
        return None
    if isinstance(families, str):
        families = [families]
    allowed = _core.task_families()
    bad = [f for f in families if f not in allowed]
    if bad or not families:
        raise InvalidOptionError(
            f"unknown task families {bad}: expected some of {', '.join(allowed)}"
        )
    return tuple(families)


def _check_positive(name: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise InvalidOptionError(f"{name} must be a positive int, got {value!r}")
    return value


def fewshot_subset(
    split: str = "train",
    per_family: int = 10,
    seed: int = 0,
    data: Any = None,
    families: Sequence[str] | None = None,
) -> list[str]:
    """A seeded draw of `per_family` games of each task family: their ids, in split order.

    The draw ranks each family's games by ``sha256(f"{seed}:{game id}")`` and keeps the
    first `per_family` (all of them when a family has fewer), so it depends on nothing but
    the seed and the game ids: not on the numpy version, nor on the order of the games.

    Args:
        split: the split to draw from.
        per_family: games per family.
        seed: the draw's seed.
        data: the dataset (see :func:`open_split`).
        families: only these families (default: every family present).
    """
    _check_positive("per_family", per_family)
    if isinstance(seed, bool) or not isinstance(seed, int):
        raise InvalidOptionError(f"seed must be an int, got {seed!r}")
    fams = _check_families(families)
    games = open_split(split, data).instances("games")
    by_family: dict[str, list[str]] = {}
    for g in games:
        if fams is None or g.task.family in fams:
            by_family.setdefault(g.task.family, []).append(g.id)

    def rank(gid: str) -> str:
        return hashlib.sha256(f"{seed}:{gid}".encode()).hexdigest()

    chosen = {gid for ids in by_family.values() for gid in sorted(ids, key=rank)[:per_family]}
    return [g.id for g in games if g.id in chosen]


# ---------------------------------------------------------------------------
# Replay


def _snake(code: str | None) -> str | None:
    return None if code is None else _CAMEL.sub("_", code).lower()


class GameReplay:
    """One game replayed: per action its outcome and target class, and the frames of the
    steps asked for. Frame ``i`` is the view before action ``i``; frame ``len(actions)`` the
    view after the last one.

    Args:
        game: the record.
        size: frame side in pixels.
        observations: frame kinds to render (see :data:`FRAME_KINDS`).
        frames: the frame indices to render (default: every one).
    """

    def __init__(
        self,
        game: hdata.Game,
        size: int,
        observations: Sequence[str] = ("rgb",),
        frames: set[int] | None = None,
    ) -> None:
        self.game = game
        n = len(game.actions)
        sim = _core.Sim(game.floorplan, game.seed)
        types = self._types(sim)
        self.classes = np.full(n, NO_CLASS, dtype=np.int64)
        self.success = np.zeros(n, dtype=bool)
        self.frames: dict[int, dict[str, np.ndarray]] = {}
        want = set(range(n + 1)) if frames is None else frames
        for i, a in enumerate(game.actions):
            if i in want:
                self.frames[i] = self._render(sim, size, observations, types)
            r = sim.step(a.action, a.x, a.y)
            failure = r["failure"]
            if r["success"] != a.success or failure != _snake(a.failure) or r["target"] != a.target:
                raise ReplayError(
                    f"game {game.id}: action {i} ({a.name} at ({a.x:.3f}, {a.y:.3f})) "
                    f"replayed as success={r['success']} failure={failure} "
                    f"target={r['target']}, the record says success={a.success} "
                    f"failure={_snake(a.failure)} target={a.target}"
                )
            self.success[i] = bool(r["success"])
            target = r["target"]
            if target is not None and a.action in INTERACTIONS:
                if target >= len(types):
                    types = self._types(sim)
                self.classes[i] = int(types[target])
            if r["success"] and a.action in INTERACTIONS:
                types = self._types(sim)  # slicing adds objects
        if n in want:
            self.frames[n] = self._render(sim, size, observations, types)
        self.task_success = bool(
            _core.progress_check(sim, game.task.family, list(game.task.params))["success"]
        )
        if not self.task_success:
            raise ReplayError(
                f"game {game.id}: after its {n} recorded actions the task "
                f"{game.task.family!r} is not complete"
            )

    @staticmethod
    def _types(sim: _core.Sim) -> np.ndarray:
        return np.array([o["type_id"] for o in sim.state()["objects"]], dtype=np.int64)

    @staticmethod
    def _render(
        sim: _core.Sim, size: int, observations: Sequence[str], types: np.ndarray
    ) -> dict[str, np.ndarray]:
        f = sim.render(size, size)
        out: dict[str, np.ndarray] = {}
        for k in observations:
            if k == "rgb":
                out[k] = f["rgb"]
            elif k == "depth":
                out[k] = f["depth"].astype(np.float32, copy=False)
            elif k == "instance":
                out[k] = f["instance"].astype(np.int32)
            else:  # semantic: object type id + 1, 0 = nothing (as the envs give it)
                inst = f["instance"].astype(np.int64)
                if inst.max(initial=0) > len(types):
                    types = GameReplay._types(sim)
                lut = np.concatenate([[0], types + 1]).astype(np.int32)
                out[k] = lut[inst]
        return out


@functools.lru_cache(maxsize=1)
def _class_ids() -> dict[str, int]:
    return {o["name"]: int(o["id"]) for o in _core.object_types()}


# ---------------------------------------------------------------------------
# The cache


class _Cache:
    """Per-instance files under ``root/<split>-<benchmark>-<size>px/``."""

    def __init__(self, root: Path, digest: str, folder: str) -> None:
        self.root = root
        root.mkdir(parents=True, exist_ok=True)
        key = {
            "cache": "hearth-demonstrations",
            "format": CACHE_FORMAT,
            "dataset_version": hdata.DATASET_VERSION,
            "manifest_sha256": digest,
        }
        key_file = root / "key.json"
        if key_file.exists():
            try:
                old = json.loads(key_file.read_text(encoding="utf-8"))
            except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
                raise DatasetError(f"{key_file}: not a demonstrations cache key ({e})") from None
            if old != key:
                theirs = old.get("manifest_sha256", "?") if isinstance(old, dict) else "?"
                raise DatasetError(
                    f"cache {root} holds replays of another dataset (manifest sha256 "
                    f"{str(theirs)[:16]}..., format {old.get('format')!r}) but this one's "
                    f"is {digest[:16]}... (format {CACHE_FORMAT}): use another cache_dir "
                    f"or delete that one"
                )
        else:
            hdata.atomic_write(key_file, json.dumps(key, indent=1, sort_keys=True) + "\n")
        self.dir = root / folder
        self.dir.mkdir(exist_ok=True)

    def _file(self, iid: str, part: str) -> Path:
        return self.dir / f"{iid}.{part}"

    def load(self, iid: str, kinds: Sequence[str]) -> dict[str, np.ndarray] | None:
        try:
            with np.load(self._file(iid, "meta.npz")) as z:
                out = {k: z[k] for k in z.files}
            for k in kinds:
                out[k] = np.load(self._file(iid, f"{k}.npy"), mmap_mode="r")
        except (OSError, ValueError, KeyError, EOFError):
            return None  # missing or damaged: replayed again and rewritten
        return out

    def save(self, iid: str, arrays: dict[str, np.ndarray], kinds: Sequence[str]) -> None:
        for k in kinds:
            arr = np.ascontiguousarray(arrays[k])
            tmp = self._file(iid, f"{k}.npy.tmp-{os.getpid()}")
            with open(tmp, "wb") as f:
                np.lib.format.write_array(f, arr, allow_pickle=False)
            os.replace(tmp, self._file(iid, f"{k}.npy"))
        meta = {k: v for k, v in arrays.items() if k not in kinds}
        tmp = self._file(iid, f"meta.npz.tmp-{os.getpid()}")
        with open(tmp, "wb") as f:
            np.savez(f, **meta)
        os.replace(tmp, self._file(iid, "meta.npz"))


# ---------------------------------------------------------------------------
# Demonstrations


class Demonstrations(_Base):  # type: ignore[misc,valid-type]
    """Benchmark instances of a split with their replayed frames (a torch ``Dataset``).

    Args:
        split: the split ("train", "valid_seen", ...).
        benchmark: "edh" or "tfd".
        size: frame side in pixels (the policy's ``observation_size``).
        per_family: keep only the instances of :func:`fewshot_subset` (this many games per
            family, drawn with `seed`).
        families: keep only these task families.
        seed: the few-shot draw's seed.
        observations: frame kinds per step, from :data:`FRAME_KINDS` (``rgb`` as input,
            the others e.g. as targets).
        data: the dataset (see :func:`open_split`).
        cache_dir: keep replays on disk here (see the module docs).
        vocabulary: the :class:`~hearth.learn.vocab.Vocabulary` of ``dialog_tokens``
            (default: built from the train split of the same dataset).
        history_frames: EDH: also the frames before the history actions
            (``history_<kind>``).
        limit: keep only the first `limit` instances (after the other filters).

    Items are dicts: ``id``, ``game``, ``benchmark``, ``family``, ``dialog``
    (``[[speaker, text], ...]``, what the env's ``info["dialog"]`` holds), ``dialog_tokens``
    (int64), ``history_actions`` / ``history_classes`` (int64 ``[H]``),
    ``history_points`` (float32 ``[H, 2]``), ``history_success`` (bool ``[H]``),
    ``actions`` / ``classes`` / ``points`` / ``success`` (the same for the ``T`` actions to
    predict, the last one Stop), one ``[T, size, size(, 3)]`` array per observation kind,
    ``history_subgoals`` / ``future_subgoals`` (lists of (verb, object)) and
    ``game_success`` (the task is complete at the end of the replayed game).
    """

    def __init__(
        self,
        split: str,
        benchmark: str = "edh",
        size: int = 128,
        per_family: int | None = None,
        families: Sequence[str] | None = None,
        seed: int = 0,
        observations: Sequence[str] = ("rgb",),
        data: Any = None,
        cache_dir: str | os.PathLike[str] | None = None,
        *,
        vocabulary: Any = None,
        history_frames: bool = False,
        limit: int | None = None,
    ) -> None:
        if benchmark not in BENCHMARKS:
            raise InvalidOptionError(
                f"unknown benchmark {benchmark!r}: demonstrations exist for {', '.join(BENCHMARKS)}"
            )
        _check_positive("size", size)
        if isinstance(observations, str):
            observations = (observations,)
        obs = tuple(observations)
        bad = [k for k in obs if k not in FRAME_KINDS]
        if bad or not obs or len(set(obs)) != len(obs):
            raise InvalidOptionError(
                f"observations must be distinct kinds from {list(FRAME_KINDS)}, got {list(obs)}"
            )
        if limit is not None:
            _check_positive("limit", limit)
        self.split = split
        self.benchmark = benchmark
        self.size = int(size)
        self.observations = obs
        self.history_frames = bool(history_frames)
        self.per_family = per_family
        self.seed = seed
        self.families = _check_families(families)
        self._data = data
        self._part = open_split(split, data)
        self.root = Path(self._part.root)
        self.manifest_sha256 = manifest_sha256(self.root)
        games = {g.id: g for g in self._part.instances("games")}
        keep: set[str] | None = None
        if per_family is not None:
            keep = set(fewshot_subset(split, per_family, seed, self._part, self.families))
        instances = []
        for inst in self._part.instances(benchmark):
            if keep is not None and inst.game not in keep:
                continue
            if self.families is not None and inst.task.family not in self.families:
                continue
            instances.append(inst)
        if limit is not None:
            instances = instances[:limit]
        self.instances: list[Any] = instances
        order = {gid: k for k, gid in enumerate(games)}
        self.game_ids: list[str] = sorted({i.game for i in instances}, key=order.__getitem__)
        self._games = {gid: games[gid] for gid in self.game_ids}
        self._by_game: dict[str, list[Any]] = {}
        for inst in instances:
            self._by_game.setdefault(inst.game, []).append(inst)
        self._vocab = vocabulary
        self._cache = None
        if cache_dir is not None:
            folder = f"{split}-{benchmark}-{self.size}px" + ("-hist" if history_frames else "")
            self._cache = _Cache(Path(cache_dir), self.manifest_sha256, folder)
        self._last: tuple[str, GameReplay] | None = None

    def __repr__(self) -> str:
        return (
            f"Demonstrations({self.split!r}, benchmark={self.benchmark!r}, size={self.size}, "
            f"instances={len(self)}, games={len(self.game_ids)})"
        )

    def __len__(self) -> int:
        return len(self.instances)

    @property
    def ids(self) -> list[str]:
        """The instance ids, in order."""
        return [i.id for i in self.instances]

    @property
    def vocabulary(self) -> Any:
        """The dialog vocabulary (built from the train split on first use)."""
        if self._vocab is None:
            from hearth.learn.vocab import Vocabulary

            self._vocab = Vocabulary.from_split("train", self._part)
        return self._vocab

    def game(self, game_id: str) -> hdata.Game:
        """The record of one of its games."""
        return self._games[game_id]

    def __getitem__(self, index: int) -> dict[str, Any]:
        if isinstance(index, bool) or not isinstance(index, (int, np.integer)):
            raise InvalidOptionError(f"an index must be an int, got {type(index).__name__}")
        n = len(self.instances)
        if not -n <= index < n:
            raise IndexError(f"index {index} out of range for {n} instances")
        inst = self.instances[int(index)]
        return self._item(inst)

    def episodes(self) -> Iterator[dict[str, Any]]:
        """Every item in order (instances of a game are neighbours, so each game is
        replayed once)."""
        for inst in self.instances:
            yield self._item(inst)

    # -- building items --------------------------------------------------------

    def _span(self, inst: Any) -> tuple[int, int]:
        if self.benchmark == "edh":
            return inst.start, inst.end
        return 0, len(self._games[inst.game].actions)

    def _replay(self, inst: Any) -> GameReplay:
        """The game of `inst` replayed, with the frames of all its instances here (the
        last replay is kept, so neighbours share it)."""
        if self._last is not None and self._last[0] == inst.game:
            return self._last[1]
        want: set[int] = set()
        for other in self._by_game[inst.game]:
            start, end = self._span(other)
            want.update(range(start, end + 1))
            if self.history_frames:
                want.update(range(start))
        replay = GameReplay(self._games[inst.game], self.size, self.observations, want)
        self._last = (inst.game, replay)
        return replay

    def _arrays(self, inst: Any, replay: GameReplay) -> dict[str, np.ndarray]:
        game = self._games[inst.game]
        start, end = self._span(inst)
        acts = game.actions

        def pack(idx: list[int], prefix: str) -> dict[str, np.ndarray]:
            return {
                f"{prefix}actions": np.array([acts[i].action for i in idx], dtype=np.int64),
                f"{prefix}classes": np.array([replay.classes[i] for i in idx], dtype=np.int64),
                f"{prefix}points": np.array(
                    [[acts[i].x, acts[i].y] for i in idx], dtype=np.float32
                ).reshape(len(idx), 2),
                f"{prefix}success": np.array([replay.success[i] for i in idx], dtype=bool),
            }

        hist = [i for i in range(start) if acts[i].action != TEXT]
        fut = [i for i in range(start, end) if acts[i].action != TEXT]
        out = pack(hist, "history_")
        f = pack(fut, "")
        # The final Stop, decided on the view after the segment's last action.
        f["actions"] = np.append(f["actions"], STOP)
        f["classes"] = np.append(f["classes"], NO_CLASS)
        f["points"] = np.concatenate([f["points"], np.full((1, 2), 0.5, np.float32)])
        f["success"] = np.append(f["success"], True)
        out.update(f)
        steps = [*fut, end]
        for k in self.observations:
            out[k] = np.stack([replay.frames[i][k] for i in steps])
            if self.history_frames:
                shape = (0, self.size, self.size, 3) if k == "rgb" else (0, self.size, self.size)
                out[f"history_{k}"] = (
                    np.stack([replay.frames[i][k] for i in hist])
                    if hist
                    else np.zeros(shape, dtype=out[k].dtype)
                )
        out["game_success"] = np.array(replay.task_success)
        return out

    def _item(self, inst: Any) -> dict[str, Any]:
        kinds = list(self.observations)
        if self.history_frames:
            kinds += [f"history_{k}" for k in self.observations]
        arrays = None
        if self._cache is not None:
            arrays = self._cache.load(inst.id, kinds)
        if arrays is None:
            arrays = self._arrays(inst, self._replay(inst))
            if self._cache is not None:
                self._cache.save(inst.id, arrays, kinds)
        dialog = [[u.speaker, u.text] for u in inst.dialog]
        item: dict[str, Any] = {
            "id": inst.id,
            "game": inst.game,
            "benchmark": self.benchmark,
            "family": inst.task.family,
            "dialog": dialog,
            "dialog_tokens": self.vocabulary.encode(dialog),
            "history_subgoals": [(s.verb, s.object) for s in getattr(inst, "history_subgoals", ())],
            "future_subgoals": [(s.verb, s.object) for s in inst.future_subgoals],
        }
        for k, v in arrays.items():
            item[k] = bool(v) if k == "game_success" else v
        return item


def class_id(name: str | None) -> int:
    """The object type id of a type name (as the envs' history gives it), -1 for None
    or an unknown name."""
    if name is None:
        return NO_CLASS
    return _class_ids().get(str(name), NO_CLASS)


__all__ = [
    "BENCHMARKS",
    "FRAME_KINDS",
    "INTERACTIONS",
    "NO_CLASS",
    "STOP",
    "TEXT",
    "Demonstrations",
    "GameReplay",
    "class_id",
    "dataset_root",
    "fewshot_subset",
    "manifest_sha256",
    "open_split",
]
