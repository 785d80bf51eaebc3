"""TATC (Two-Agent Task Completion) as PettingZoo environments.

``hearth.tatc.parallel_env(split=..., commander_info=...)`` is a ``ParallelEnv`` with the
agents ``"commander"`` and ``"follower"``; ``hearth.tatc.env(...)`` is its AEC form
(commander first, then follower, every cycle; each acts on the latest state, so the
follower hears what the commander said this cycle before it acts, as in ``hearth eval``).

``hearth.tatc.OracleCommander(env)`` is the built-in commander of ``hearth eval --benchmark
tatc`` as a PettingZoo policy, and ``hearth.agents.Jarvis`` is a follower that listens;
``hearth.tatc.play(env, commander, follower)`` plays one episode with any two policies.

Each reset starts a TATC instance of a generated split (``options={"instance": id}`` or
one drawn from the seed): the recorded game's home and task, no dialog. The commander
knows the task (``info["commander"]["task_description"]``) and acts through the three
oracle calls; the follower acts in the home and knows only what it is told.

Actions:

- commander: ``Dict({"kind": Discrete(5), "object_id": Discrete(1024), "text": Text(500)})``
  with kind 0 = nothing, 1 = say ``text``, 2 = ProgressCheck, 3 = SelectOid(``object_id``),
  4 = SearchObject(``text``). A call that fails (unknown object, no match) counts as a
  commander failure.
- follower: ``Dict({"action": Discrete(18), "point": Box(0, 1, (2,)), "text": Text(500)})``:
  the 17 actions of ``hearth/Household-v0`` at ``point``, or 17 = say ``text`` (TEACh's
  Text action: it counts towards the follower's 1000 steps, not its path length).

A commander's say action may carry a ``"hint"`` (what a commander with segmentation can
point at: ``{"requested", "object_type", "ahead", "left", "hotspots"}``); the follower gets it
in ``info["heard_hints"]``, aligned with ``info["heard"]``.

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
game's length L* and the weight L* / max(L, L*)), the commander's failures, the
number of utterances and ``dialog``: every utterance as ``{"step", "speaker", "text"}``.
"""

from __future__ import annotations

import inspect
import os
import warnings
from collections.abc import Mapping, Sequence
from typing import Any, ClassVar

import numpy as np
from gymnasium import spaces
from pettingzoo import AECEnv, ParallelEnv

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
#: The follower's Stop action id.
STOP = 0
#: Object ids the commander's SelectOid can name.
MAX_OBJECT_ID = 1024
#: Longest utterance or search name.
MAX_TEXT = 500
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
    def instance(self) -> str | None:
        """The running instance's id (None before the first reset)."""
        return None if self._instance is None else str(self._instance.id)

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
        self._turns: list[dict[str, Any]] = []
        self._by_reason: dict[str, int] = {}
        self._stopped = False
        self._heard = {"commander": [], "follower": []}
        self._hints: list[Any] = []
        self._oracle: dict[str, Any] | None = None
        self._follower_info = info
        observations = {a: obs for a in self.agents}
        return observations, self._infos()

    def _infos(self) -> dict[str, dict[str, Any]]:
        f = self._follower_info
        dialog = [list(u) for u in self._dialog]
        inst = self._instance
        follower = {
            "benchmark": "tatc",
            "heard": list(self._heard["follower"]),
            "heard_hints": list(self._hints),
            "dialog": dialog,
            "action": f.get("action", -1),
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

    def _say(self, speaker: str, text: Any, hint: Any = None) -> None:
        if not isinstance(text, str):
            raise InvalidOptionError(
                f"{speaker}'s text must be a string, got {type(text).__name__}"
            )
        text = text.strip()
        if not text:
            return
        self._dialog.append((speaker.capitalize(), text[:MAX_TEXT]))
        step = int(self._env.core.info()["steps"])
        self._turns.append({"step": step, "speaker": speaker.capitalize(), "text": text[:MAX_TEXT]})
        other = "follower" if speaker == "commander" else "commander"
        self._heard[other].append(text[:MAX_TEXT])
        if other == "follower":
            self._hints.append(hint if isinstance(hint, Mapping) else None)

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
                self._say("commander", action.get("text", ""), action.get("hint"))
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
        self._hints = []
        self._commander(actions.get("commander", {"kind": 0}))
        obs, reward, f_term, f_trunc = self._follower(actions.get("follower"))
        return self._end_cycle(obs, reward, f_term, f_trunc)

    def _follower(self, fa: Any) -> tuple[Any, float, bool, bool]:
        """The follower's action: (obs, reward, terminated, truncated) of its episode."""
        if fa is None:
            fa = {"action": SAY, "point": [0.5, 0.5], "text": ""}
        if not isinstance(fa, Mapping) or "action" not in fa:
            raise InvalidOptionError(
                "the follower's action must be a dict with 'action' (0..=17), 'point', 'text'"
            )
        if int(fa["action"]) == SAY:
            text = fa.get("text", "")
            if isinstance(text, str) and text.strip():
                # TEACh's Text action: a step of the follower's episode.
                obs, reward, f_term, f_trunc, info = self._env.core.say()
                self._follower_info = info
                self._say("follower", text)
                return obs, float(reward), bool(f_term), bool(f_trunc)
            self._say("follower", text)
            return self._env.core.observe(), 0.0, False, False
        obs, reward, f_term, f_trunc, info = self._env.step(
            {"action": fa["action"], "point": fa.get("point", (0.5, 0.5))}
        )
        self._follower_info = info
        if info.get("failure"):
            code = str(info["failure"])
            self._by_reason[code] = self._by_reason.get(code, 0) + 1
        self._stopped |= int(fa["action"]) == STOP
        return obs, float(reward), bool(f_term), bool(f_trunc)

    def _end_cycle(
        self, obs: Any, reward: float, f_term: bool, f_trunc: bool
    ) -> tuple[dict[str, Any], dict[str, float], dict[str, bool], dict[str, bool], dict[str, Any]]:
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
        m["dialog"] = [dict(t) for t in self._turns]
        f = self._follower_info
        m["steps"] = int(f["steps"])
        m["failures"] = int(f["failures"])
        m["failures_by_reason"] = dict(self._by_reason)
        # How it ended, as evaluation records say it (the env also ends at success,
        # which counts as the follower's stop).
        if self._stopped or m["success"]:
            m["end"] = "stop"
        elif int(f["failures"]) >= _core.MAX_FAILURES:
            m["end"] = "max_failures"
        else:
            m["end"] = "max_steps"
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


class TatcAECEnv(AECEnv):
    """The TATC AEC env: each cycle the commander acts, then the follower, each on the
    latest state (the follower hears this cycle's message before it acts). Same keyword
    arguments, spaces, observations, rewards and ends as :class:`TatcParallelEnv`."""

    metadata: ClassVar[dict[str, Any]] = {**TatcParallelEnv.metadata, "is_parallelizable": False}

    def __init__(self, **kwargs: Any) -> None:
        super().__init__()
        self._par = TatcParallelEnv(**kwargs)
        self.possible_agents = list(AGENTS)
        self.agents = []
        self.render_mode = self._par.render_mode

    @property
    def parallel(self) -> TatcParallelEnv:
        """The parallel env underneath (its episode, dialog and metrics)."""
        return self._par

    def observation_space(self, agent: str) -> spaces.Space:
        """Both agents see the follower's view."""
        return self._par.observation_space(agent)

    def action_space(self, agent: str) -> spaces.Space:
        """The agent's action space (see the module docstring)."""
        return self._par.action_space(agent)

    def reset(self, seed: int | None = None, options: dict[str, Any] | None = None) -> None:
        """Starts an instance (``options={"instance": id}`` or drawn from the seed)."""
        obs, infos = self._par.reset(seed=seed, options=options)
        self.agents = list(AGENTS)
        self._obs = obs["follower"]
        self.infos = infos
        self.rewards = {a: 0.0 for a in self.agents}
        self._cumulative_rewards = {a: 0.0 for a in self.agents}
        self.terminations = {a: False for a in self.agents}
        self.truncations = {a: False for a in self.agents}
        self.agent_selection = "commander"

    def observe(self, agent: str) -> Any:
        """The follower's view (both agents see it)."""
        return self._obs

    def step(self, action: Any) -> None:
        """The selected agent's action, applied at once."""
        agent = self.agent_selection
        if self.terminations.get(agent) or self.truncations.get(agent):
            self._was_dead_step(action)
            return
        par = self._par
        self._cumulative_rewards[agent] = 0.0
        self.rewards = {a: 0.0 for a in self.agents}
        if agent == "commander":
            par._hints = []
            par._heard["follower"] = []
            par._commander(action if action is not None else {"kind": 0})
            par._heard["commander"] = []
            self.infos = par._infos()
            self.agent_selection = "follower"
            return
        par._heard["commander"] = []
        obs, reward, f_term, f_trunc = par._follower(action)
        par._heard["follower"] = []
        par._hints = []
        self._obs = obs
        _, rewards, terms, truncs, infos = par._end_cycle(obs, reward, f_term, f_trunc)
        self.rewards = {a: rewards[a] for a in self.agents}
        self.terminations = {a: terms[a] for a in self.agents}
        self.truncations = {a: truncs[a] for a in self.agents}
        self.infos = infos
        self._accumulate_rewards()
        self.agent_selection = "commander"

    def render(self) -> np.ndarray | str | None:
        """The follower's view (or a text description, with the dialog)."""
        return self._par.render()

    def close(self) -> None:
        """Releases the follower's env."""
        self._par.close()


class OracleCommander:
    """The built-in commander of ``hearth eval --benchmark tatc`` as a policy for the TATC
    envs: ``act(obs, info) -> commander action``. It states the task, answers "what
    next?" and "where is the X?", tells the next step when the follower makes no
    progress, corrects a wrong pickup, and says when the task is done, with locations as
    the env's ``commander_info`` allows (see ``docs/benchmark.md``).

    It is privileged like the expert: it reads the running episode of ``env`` (through
    the same oracle calls the commander's actions make), so give it the env it plays in.
    """

    #: Its name in records.
    name: ClassVar[str] = "oracle"

    def __init__(self, env: TatcParallelEnv | TatcAECEnv, level: str | None = None) -> None:
        par = env.parallel if isinstance(env, TatcAECEnv) else env
        if not isinstance(par, TatcParallelEnv):
            raise InvalidOptionError(
                f"OracleCommander needs a hearth TATC env, got {type(env).__name__}"
            )
        self._par = par
        self.level = level or par.commander_info
        if self.level not in COMMANDER_INFO:
            raise InvalidOptionError(
                f"unknown commander level {self.level!r}: allowed are {list(COMMANDER_INFO)}"
            )
        self._core: Any = None
        self._instance: str | None = None

    def reset(self) -> None:
        """Forgets the episode (the next ``act`` starts a new one)."""
        self._core = None
        self._instance = None

    def act(self, obs: Any, info: Mapping[str, Any]) -> dict[str, Any]:
        """The commander's action for this cycle (say something, or nothing)."""
        if self._core is None or info.get("instance") != self._instance:
            self._core = _core.CommanderCore(
                str(info["task_family"]), [str(p) for p in info["task_params"]], self.level
            )
            self._instance = info.get("instance")
        for text in info.get("heard") or []:
            self._core.hear(str(text))
        m = self._core.act(self._par._env.core)
        if m is None:
            return {"kind": 0, "object_id": 0, "text": ""}
        return {"kind": 1, "object_id": 0, "text": m["text"], "hint": m["hint"]}


def play(
    env: TatcAECEnv,
    commander: Any,
    follower: Any,
    instance: str | None = None,
    seed: int = 0,
) -> dict[str, Any]:
    """Plays one TATC episode in the AEC ``env`` with two policies (``act(obs, info)``
    each, and ``reset()`` if they have one); returns the env's final ``metrics`` (with
    the dialog). ``instance`` picks the instance (default: drawn from the env's seed);
    policies whose ``reset`` takes a seed get the one ``hearth eval --seed seed`` gives
    that instance."""
    if not isinstance(env, TatcAECEnv):
        raise InvalidOptionError(f"play needs hearth.tatc.env(...), got {type(env).__name__}")
    env.reset(options={"instance": instance} if instance else None)
    iid = env.parallel.instance
    for p in (commander, follower):
        if hasattr(p, "reset"):
            try:
                takes_seed = "seed" in inspect.signature(p.reset).parameters
            except (TypeError, ValueError):
                takes_seed = False
            if takes_seed:
                p.reset(seed=_core.instance_seed(iid, seed))
            else:
                p.reset()
    policies = {"commander": commander, "follower": follower}
    for agent in env.agent_iter():
        obs, _, term, trunc, info = env.last()
        env.step(None if term or trunc else policies[agent].act(obs, info))
    return env.parallel.metrics()


def parallel_env(**kwargs: Any) -> TatcParallelEnv:
    """The TATC ParallelEnv (keyword arguments of :class:`TatcParallelEnv`)."""
    return TatcParallelEnv(**kwargs)


def env(**kwargs: Any) -> TatcAECEnv:
    """The TATC AEC env: each cycle the commander acts, then the follower, each on the
    latest state (keyword arguments of :class:`TatcParallelEnv`)."""
    return TatcAECEnv(**kwargs)


__all__ = [
    "AGENTS",
    "COMMANDER_INFO",
    "COMMANDER_KINDS",
    "SAY",
    "OracleCommander",
    "TatcAECEnv",
    "TatcParallelEnv",
    "env",
    "parallel_env",
    "play",
]
