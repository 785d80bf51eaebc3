"""``hearth/EDH-v0`` and ``hearth/TfD-v0``: TEACh benchmark instances as Gymnasium envs."""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np

from hearth import data
from hearth._core import InvalidOptionError
from hearth.envs.base import HearthEnv

#: Reset options of the benchmark envs.
BENCHMARK_OPTIONS = ("instance", "dialog")


class BenchmarkEnv(HearthEnv):
    """Shared machinery of :class:`EDHEnv` and :class:`TfDEnv` (see their docstrings)."""

    _benchmark: ClassVar[str] = "tfd"

    def __init__(
        self,
        split: str = "valid_unseen",
        data_path: str | os.PathLike[str] | None = None,
        render_mode: str | None = None,
        width: int | None = None,
        height: int | None = None,
        observations: Sequence[str] | None = None,
        history_frames: bool = False,
        render_top_down: bool = False,
        target_slots: int = 0,
    ) -> None:
        super().__init__(
            render_mode=render_mode,
            width=width,
            height=height,
            observations=observations,
            generate_dialog=False,
            render_top_down=render_top_down,
            target_slots=target_slots,
        )
        self.split = split
        self.history_frames = bool(history_frames)
        self._data_path = data_path
        part = data.load(split, data_path)
        self._instances = part.instances(self._benchmark)
        if not self._instances:
            raise InvalidOptionError(f"split {split!r} has no {self._benchmark} instances")
        self._by_id = {i.id: i for i in self._instances}
        self._games = {g.id: g for g in part.instances("games")} if self._benchmark == "edh" else {}
        self._instance: Any = None

    @property
    def instance_ids(self) -> list[str]:
        """The ids of the split's instances, in order."""
        return [i.id for i in self._instances]

    def _pick(self, options: Mapping[str, Any]) -> Any:
        if options.get("instance") is not None:
            iid = options["instance"]
            if iid not in self._by_id:
                raise InvalidOptionError(
                    f"unknown instance {iid!r} in {self.split} {self._benchmark}: see "
                    f"env.unwrapped.instance_ids (e.g. {self._instances[0].id!r})"
                )
            return self._by_id[iid]
        return self._instances[int(self.np_random.integers(len(self._instances)))]

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """Starts an instance: ``options={"instance": id}`` or one drawn from the seed;
        ``options={"dialog": [[speaker, text], ...]}`` replaces its dialog."""
        gym.Env.reset(self, seed=seed)
        opts = dict(options or {})
        unknown = sorted(set(opts) - set(BENCHMARK_OPTIONS))
        if unknown:
            raise InvalidOptionError(
                f"unknown reset options {unknown}: allowed are {list(BENCHMARK_OPTIONS)}"
            )
        inst = self._pick(opts)
        self._instance = inst
        game = self._games[inst.game].raw if self._benchmark == "edh" else None
        frames = self.history_frames and self._benchmark == "edh"
        obs, info, history = self.reset_instance(
            self._benchmark, inst.raw, game, opts.get("dialog"), frames
        )
        if self._benchmark == "edh":
            history["subgoals"] = [[s.verb, s.object] for s in inst.history_subgoals]
        else:
            history = {"actions": [], "subgoals": []}
        return obs, self._extend(info, history)

    def _extend(
        self, info: dict[str, Any], history: dict[str, Any] | None = None
    ) -> dict[str, Any]:
        inst = self._instance
        info["instance"] = inst.id
        info["benchmark"] = self._benchmark
        info["split"] = self.split
        info["ref_len"] = inst.ref_len
        if history is not None:
            info["history"] = history
        return info

    def step(
        self, action: dict[str, Any]
    ) -> tuple[dict[str, np.ndarray], float, bool, bool, dict[str, Any]]:
        """As :meth:`HearthEnv.step`; the last step's ``info["metrics"]`` scores the instance."""
        obs, reward, terminated, truncated, info = super().step(action)
        info = self._extend(info)
        if terminated or truncated:
            info["metrics"] = self.metrics()
        return obs, reward, terminated, truncated, info

    def __getstate__(self) -> dict[str, Any]:
        d = super().__getstate__()
        # The split's instances are reloaded (and re-verified) on unpickling.
        for k in ("_instances", "_by_id", "_games"):
            d.pop(k, None)
        d["_instance"] = None if self._instance is None else self._instance.id
        return d

    def __setstate__(self, d: dict[str, Any]) -> None:
        iid = d.pop("_instance")
        part = data.load(d["split"], d["_data_path"])
        d["_instances"] = part.instances(self._benchmark)
        d["_by_id"] = {i.id: i for i in d["_instances"]}
        d["_games"] = {g.id: g for g in part.instances("games")} if self._benchmark == "edh" else {}
        d["_instance"] = None if iid is None else d["_by_id"][iid]
        super().__setstate__(d)

    def metrics(self) -> dict[str, Any]:
        """TEACh's per-instance metrics of the episode as it stands (from the core):
        success, initial and final goal conditions, gc, path_len (L: every action,
        Stop included), ref_len (L*) and the path-length weight L* / max(L, L*)."""
        return self._core.metrics()


class TfDEnv(BenchmarkEnv):
    """TfD (Trajectory from Dialog): do a whole TEACh task from its dialog.

    ## Description

    Each reset starts one TfD instance of a generated split: the home at its initial
    state and the whole commander/follower dialog of the recorded game (in
    ``info["dialog"]``); no past actions. ``options={"instance": id}`` picks an instance,
    otherwise the seed draws one; ``options={"dialog": [[speaker, text], ...]}`` replaces
    the dialog (e.g. with one you wrote).

    ## Rewards

    The increase of the task's goal-condition progress (sums to GC; 1 at success).

    ## Starting State

    The recorded game's initial state.

    ## Episode End

    Terminated: the task is done, Stop, or 30 failed actions; truncated: 1000 actions.
    The last ``info["metrics"]`` holds success, goal conditions, gc, path_len (L), ref_len
    (L*, the recorded game's length) and the path-length weight L* / max(L, L*).

    ## Action Space

    As ``hearth/Household-v0``: ``Dict({"action": Discrete(17), "point": Box(0, 1, (2,))})``.

    ## Observation Space

    As ``hearth/Household-v0`` (the ``observations`` kwarg picks rgb, depth, instance,
    semantic, pose).

    ## Arguments

    ``split`` (default "valid_unseen"; the dataset of :func:`hearth.data.load`, generated on
    first use), ``data_path`` (a dataset folder), ``history_frames`` (EDH: also return the
    frames seen before each history action in ``info["history"]["frames"]``), and the
    rendering arguments of ``hearth/Household-v0``.

    ## Version History

    * v0: initial version.
    """

    _benchmark: ClassVar[str] = "tfd"


class EDHEnv(BenchmarkEnv):
    """EDH (Execution from Dialog History): finish a segment of a recorded game.

    ## Description

    Each reset starts one EDH instance: the recorded game is replayed up to the start of
    the segment (so the first observation is what the agent sees when prediction starts),
    and the dialog so far is in ``info["dialog"]``. ``info["history"]`` holds the history
    actions (``[action, x, y, success, failure, target type]``), their subgoals and, with
    ``history_frames=True``, the frame before each history action. Options as TfD-v0.

    ## Rewards

    The increase of the fraction of the segment's expected state changes achieved (sums to
    1 at success). Success is TEACh's EDH rule: every state change of the reference segment
    reproduced, counted by object type (any objects of the right type).

    ## Starting State

    The recorded game's state at the start of the segment; step and failure counters at 0.

    ## Episode End

    Terminated: every expected state change holds, Stop, or 30 failed actions; truncated:
    1000 actions. The last ``info["metrics"]`` scores the instance as TfD-v0 does, with L*
    the reference segment's length.

    ## Action Space

    As ``hearth/Household-v0``: ``Dict({"action": Discrete(17), "point": Box(0, 1, (2,))})``.

    ## Observation Space

    As ``hearth/Household-v0`` (the ``observations`` kwarg picks rgb, depth, instance,
    semantic, pose).

    ## Arguments

    ``split`` (default "valid_unseen"; the dataset of :func:`hearth.data.load`, generated on
    first use), ``data_path`` (a dataset folder), ``history_frames`` (EDH: also return the
    frames seen before each history action in ``info["history"]["frames"]``), and the
    rendering arguments of ``hearth/Household-v0``.

    ## Version History

    * v0: initial version.
    """

    _benchmark: ClassVar[str] = "edh"
