"""TATC (Two-Agent Task Completion) as PettingZoo environments.

``hearth.tatc.parallel_env(split=..., commander_info=...)`` is a ``ParallelEnv`` with the
agents ``"commander"`` and ``"follower"``; ``hearth.tatc.env(...)`` is its AEC form
(commander first, then follower, every cycle).

Each reset starts a TATC instance of a generated split (``options={"instance": id}`` or
one drawn from the seed): the recorded game's home and task, no dialog. The commander
knows the task (``info["commander"]["task_description"]``) and acts through the three
oracle calls; the follower acts in the home and knows only what it is told.

Actions:

- commander: ``Dict({"kind": Discrete(5), "object_id": Discrete(1024), "text": Text(200)})``
  with kind 0 = nothing, 1 = say ``text``, 2 = ProgressCheck, 3 = SelectOid(``object_id``),
  4 = SearchObject(``text``). A call that fails (unknown object, no match) counts as a
  commander failure.
- follower: ``Dict({"action": Discrete(18), "point": Box(0, 1, (2,)), "text": Text(200)})``:
  the 17 actions of ``hearth/Household-v0`` at ``point``, or 17 = say ``text``.

Observations: both agents see the follower's egocentric view (the ``observations`` kwarg:
rgb, depth, instance, semantic, pose), as the TEACh commander does. Text travels in
``info``: ``info[agent]["heard"]`` holds what the other agent said since its last turn,
``info[agent]["dialog"]`` the whole dialog; the commander's ``info["commander"]["oracle"]``
holds the result of its last call, stripped to its information level:

- ``"full"``: ProgressCheck, and SelectOid/SearchObject with poses, map positions and the
  object's pixels in the follower's view (segmentation);
- ``"no_segmentation"``: as full, without the pixels;
- ``"no_location"``: ProgressCheck only (SelectOid/SearchObject return just the type).

Rewards: both agents receive the increase of the task's goal-condition progress.
The episode ends (both agents terminated) on success, the follower's Stop, or 30 failures
of either agent; it is truncated after ``max_cycles`` cycles (default 1000) or the
follower's 1000 actions. The last infos carry ``metrics``: the core's TEACh metrics of the
follower's episode (success, goal conditions, gc = 1 - (F_tot - F_sat) / (I_tot - I_sat),
path length L = the follower's actions, Stop included and utterances not, the recorded
game's length L* and the weight L* / max(L, L*)), the commander's failures and the
number of utterances.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Mapping, Sequence
from typing import Any, ClassVar

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv
from pettingzoo.utils.conversions import parallel_to_aec

from hearth import _core, data
from hearth._core import InvalidOptionError, OracleError
from hearth.envs.household import HouseholdEnv

#: The agents.
AGENTS = ("commander", "follower")
#: The commander's information levels, most information first.
COMMANDER_INFO = ("full", "no_segmentation", "no_location")
#: Commander action kinds.
COMMANDER_KINDS = ("nothing", "say", "progress_check", "select_oid", "search_object")
#: The follower's "say" action id (TEACh's Text action).
SAY = 17
#: Object ids the commander's SelectOid can name.
MAX_OBJECT_ID = 1024
#: Longest utterance or search name.
MAX_TEXT = 200
_CHARSET = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789 .,;:!?'-()/")


def _strip(result: dict[str, Any], level: str) -> dict[str, Any]:
    if level == "full":
        return result
    if level == "no_segmentation":
        return {**result, "hotspots": []}
    return {"object_type": result["object_type"]}


class TatcParallelEnv(ParallelEnv):
    """The TATC ParallelEnv (see the module docstring)."""

    metadata: ClassVar[dict[str, Any]] = {
        "render_modes": ["rgb_array", "ansi"],
        "name": "hearth_tatc_v0",
        "is_parallelizable": True,
        "render_fps": 4,
    }

    def __init__(
        self,
        split: str = "valid_unseen",
        commander_info: str = "full",
        data_path: str | os.PathLike[str] | None = None,
        render_mode: str | None = None,
        width: int | None = None,
        height: int | None = None,
        observations: Sequence[str] | None = None,
        max_cycles: int = 1000,
    ) -> None:
        if commander_info not in COMMANDER_INFO:
            raise InvalidOptionError(
                f"unknown commander_info {commander_info!r}: allowed are {list(COMMANDER_INFO)}"
            )
        if not isinstance(max_cycles, int) or max_cycles < 1:
            raise InvalidOptionError(f"max_cycles must be a positive integer, got {max_cycles!r}")
        self.split = split
        self.commander_info = commander_info
        self.render_mode = render_mode
        self.max_cycles = max_cycles
        self._data_path = data_path
        self._env = HouseholdEnv(
            render_mode=render_mode,
            width=width,
            height=height,
            observations=observations,
            generate_dialog=False,
        )
        self._instances = data.load(split, data_path).instances("tatc")
        self._by_id = {i.id: i for i in self._instances}
        self.possible_agents = list(AGENTS)
        self.agents: list[str] = []
        self._obs_space = self._env.observation_space
        self._spaces = {
            "commander": spaces.Dict(
                {
                    "kind": spaces.Discrete(len(COMMANDER_KINDS)),
                    "object_id": spaces.Discrete(MAX_OBJECT_ID),
                    "text": spaces.Text(MAX_TEXT, min_length=0, charset=_CHARSET),
                }
            ),
            "follower": spaces.Dict(
                {
                    "action": spaces.Discrete(SAY + 1),
                    "point": spaces.Box(0.0, 1.0, shape=(2,), dtype=np.float32),
                    "text": spaces.Text(MAX_TEXT, min_length=0, charset=_CHARSET),
                }
            ),
        }
        self._rng = np.random.default_rng()
        self._instance: Any = None

    def observation_space(self, agent: str) -> spaces.Space:
        """Both agents see the follower's view (one cached space object)."""
        return self._obs_space

    def action_space(self, agent: str) -> spaces.Space:
        """The agent's action space (a cached object; see the module docstring)."""
        return self._spaces[agent]

    @property
    def instance_ids(self) -> list[str]:
        """The split's TATC instance ids, in order."""
        return [i.id for i in self._instances]

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, Any], dict[str, Any]]:
        """Starts an instance (``options={"instance": id}`` or drawn from the seed)."""
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        opts = dict(options or {})
        unknown = sorted(set(opts) - {"instance"})
        if unknown:
            # PettingZoo's API tests pass arbitrary options: warn, do not fail.
            warnings.warn(
                f"ignoring unknown reset options {unknown}: allowed is 'instance'", stacklevel=2
            )
        if opts.get("instance") is not None:
            if opts["instance"] not in self._by_id:
                raise InvalidOptionError(
                    f"unknown TATC instance {opts['instance']!r} in {self.split}: see "
                    f"instance_ids (e.g. {self._instances[0].id!r})"
                )
            inst = self._by_id[opts["instance"]]
        else:
            inst = self._instances[int(self._rng.integers(len(self._instances)))]
        self._instance = inst
        obs, info, _ = self._env.reset_instance("tatc", inst.raw)
        self.agents = list(AGENTS)
        self._cycles = 0
        self._commander_failures = 0
        self._dialog: list[tuple[str, str]] = []
        self._heard = {"commander": [], "follower": []}
        self._oracle: dict[str, Any] | None = None
        self._follower_info = info
        observations = {a: obs for a in self.agents}
        return observations, self._infos()

    def _infos(self) -> dict[str, dict[str, Any]]:
        f = self._follower_info
        dialog = [list(u) for u in self._dialog]
        inst = self._instance
        follower = {
            "heard": list(self._heard["follower"]),
            "dialog": dialog,
            "steps": f["steps"],
            "failures": f["failures"],
            "action_success": f["action_success"],
            "failure": f["failure"],
            "failure_message": f["failure_message"],
        }
        commander = {
            "heard": list(self._heard["commander"]),
            "dialog": dialog,
            "task_family": inst.task.family,
            "task_params": list(inst.task.params),
            "task_description": inst.task.description,
            "oracle": self._oracle,
            "failures": self._commander_failures,
            "goal_satisfied": f["goal_satisfied"],
            "goal_total": f["goal_total"],
            "instance": inst.id,
        }
        return {"commander": commander, "follower": follower}

    def _say(self, speaker: str, text: Any) -> None:
        if not isinstance(text, str):
            raise InvalidOptionError(
                f"{speaker}'s text must be a string, got {type(text).__name__}"
            )
        text = text.strip()
        if not text:
            return
        self._dialog.append((speaker.capitalize(), text[:MAX_TEXT]))
        other = "follower" if speaker == "commander" else "commander"
        self._heard[other].append(text[:MAX_TEXT])

    def _commander(self, action: Mapping[str, Any]) -> None:
        if not isinstance(action, Mapping) or "kind" not in action:
            raise InvalidOptionError(
                "the commander's action must be a dict with 'kind' (0..=4), 'object_id', 'text'"
            )
        kind = int(action["kind"])
        if not 0 <= kind < len(COMMANDER_KINDS):
            raise InvalidOptionError(
                f"commander kind {kind} is not in 0..={len(COMMANDER_KINDS) - 1}"
            )
        name = COMMANDER_KINDS[kind]
        core = self._env.core
        inst = self._instance
        try:
            if name == "say":
                self._say("commander", action.get("text", ""))
            elif name == "progress_check":
                self._oracle = {
                    "call": name,
                    "result": _core.progress_check(core, inst.task.family, list(inst.task.params)),
                }
            elif name == "select_oid":
                r = _core.select_oid(core, int(action.get("object_id", 0)))
                self._oracle = {"call": name, "result": _strip(r, self.commander_info)}
            elif name == "search_object":
                r = _core.search_object(core, str(action.get("text", "")))
                self._oracle = {"call": name, "result": _strip(r, self.commander_info)}
        except OracleError as e:
            self._commander_failures += 1
            self._oracle = {"call": name, "error": str(e)}

    def step(
        self, actions: dict[str, Any]
    ) -> tuple[dict[str, Any], dict[str, float], dict[str, bool], dict[str, bool], dict[str, Any]]:
        """One cycle: the commander acts, then the follower."""
        if not self.agents:
            raise _core.EpisodeFinishedError("the TATC episode is over; call reset()")
        self._heard = {"commander": [], "follower": []}
        self._commander(actions.get("commander", {"kind": 0}))
        fa = actions.get("follower", {"action": SAY, "point": [0.5, 0.5], "text": ""})
        if not isinstance(fa, Mapping) or "action" not in fa:
            raise InvalidOptionError(
                "the follower's action must be a dict with 'action' (0..=17), 'point', 'text'"
            )
        reward, f_term, f_trunc = 0.0, False, False
        if int(fa["action"]) == SAY:
            self._say("follower", fa.get("text", ""))
            obs = self._env.core.observe()
        else:
            obs, reward, f_term, f_trunc, info = self._env.step(
                {"action": fa["action"], "point": fa.get("point", (0.5, 0.5))}
            )
            self._follower_info = info
        self._cycles += 1
        term = f_term or self._commander_failures >= _core.MAX_FAILURES
        trunc = not term and (f_trunc or self._cycles >= self.max_cycles)
        infos = self._infos()
        if term or trunc:
            metrics = self.metrics()
            for a in self.agents:
                infos[a]["metrics"] = metrics
        agents = list(self.agents)
        if term or trunc:
            self.agents = []
        return (
            {a: obs for a in agents},
            {a: float(reward) for a in agents},
            {a: bool(term) for a in agents},
            {a: bool(trunc) for a in agents},
            infos,
        )

    def metrics(self) -> dict[str, Any]:
        """TATC metrics of the episode as it stands (see the module docstring)."""
        m = self._env.core.metrics()
        m["commander_failures"] = self._commander_failures
        m["utterances"] = len(self._dialog)
        return m

    def render(self) -> np.ndarray | str | None:
        """The follower's view (or a text description, with the dialog)."""
        if self.render_mode is None:
            return None
        out = self._env.render()
        if self.render_mode == "ansi":
            lines = [f"{s}: {t}" for s, t in self._dialog[-5:]]
            return str(out) + ("\n" + "\n".join(lines) if lines else "")
        return out

    def close(self) -> None:
        """Releases the follower's env."""
        self._env.close()


def parallel_env(**kwargs: Any) -> TatcParallelEnv:
    """The TATC ParallelEnv (keyword arguments of :class:`TatcParallelEnv`)."""
    return TatcParallelEnv(**kwargs)


def env(**kwargs: Any) -> Any:
    """The TATC AEC env: each cycle the commander acts, then the follower."""
    return parallel_to_aec(parallel_env(**kwargs))


__all__ = [
    "AGENTS",
    "COMMANDER_INFO",
    "COMMANDER_KINDS",
    "SAY",
    "TatcParallelEnv",
    "env",
    "parallel_env",
]
