"""Agents that act on hearth environments from Python.

:class:`Jarvis` is the JARVIS neuro-symbolic baseline (language planner, task-level
common sense, semantic map, Fast Marching navigation, action-level common sense,
frontier exploration), implemented in Rust (``hearth-agents``). It sees only what a
TEACh follower sees: the egocentric frames (with oracle depth and segmentation, i.e.
the env's ``depth``, ``semantic`` and ``instance`` observations), the dialog and, in EDH, its own
past actions, all from ``obs`` and ``info``. Its pose comes from integrating its own
actions.

Example:
    >>> import gymnasium as gym, hearth
    >>> from hearth.agents import Jarvis
    >>> env = gym.make("hearth/TfD-v0", observations=Jarvis.required_observations)
    >>> agent = Jarvis()
    >>> obs, info = env.reset(seed=0)
    >>> done = False
    >>> while not done:
    ...     obs, reward, terminated, truncated, info = env.step(agent.act(obs, info))
    ...     done = terminated or truncated
    >>> agent.reset()

For whole benchmark splits, ``hearth eval --agent jarvis`` runs the same agent
entirely in Rust on worker threads.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np

from hearth._core import GoalTransformerCore, InvalidOptionError, JarvisCore, PerceptionCore


class Jarvis:
    """JARVIS as a policy for any hearth env: ``act(obs, info) -> action``.

    Args:
        explorer: "frontier" (default), "random" (the "no exploration policy" ablation),
            "goal_transformer" (the shipped Goal Transformer) or "goal_transformer:DIR" (a
            folder written by ``python -m hearth.train.goal_transformer``; needs
            ``onnxruntime``).
        commonsense: task-level common sense on the plan (Algorithm 2).
        success: "pixel" (success from pixel change, as TEACh agents must) or
            "sim_flag" (the env's ``info["action_success"]``, an oracle ablation).
        seed: seed of its random choices.
        planner: "lexicon" (default), "learned" (the shipped sequence-to-sequence
            planners: the EDH one for episodes with a history, the TfD one otherwise,
            as ``hearth eval`` picks them by benchmark) or "learned:DIR" (a folder written
            by ``python -m hearth.train.planner``, or one holding ``planner_edh`` and
            ``planner_tfd``). Learned planners need ``onnxruntime``.
        perception: "oracle" (default: the env's true depth and segmentation),
            "learned" (the shipped network for both), "learned:DIR" (a folder written by
            ``python -m hearth.train.perception``), "gt_depth" (learned segmentation with
            true depth) or "gt_seg" (true segmentation with learned depth), the last two
            also as "gt_depth:DIR" / "gt_seg:DIR". Learned perception reads only the
            RGB image (and the true image the mode keeps); it needs ``onnxruntime``.
        data: the dataset learned modules must have been trained on (default: the
            default dataset).
    """

    #: The observation keys it needs (pass them as the env's ``observations`` kwarg).
    required_observations: ClassVar[tuple[str, ...]] = ("rgb", "depth", "semantic", "instance")

    def __init__(
        self,
        explorer: str = "frontier",
        commonsense: bool = True,
        success: str = "pixel",
        seed: int = 0,
        planner: str = "lexicon",
        perception: str = "oracle",
        data: Any = None,
    ) -> None:
        from hearth.learn.demos import manifest_sha256

        self._explorer = explorer
        self._goal: GoalTransformerCore | None = None
        if explorer not in ("frontier", "random"):
            from hearth.learn import goal_transformer as lg

            goal = lg.resolve(explorer)  # raises on a bad spelling
            self._goal = GoalTransformerCore(str(goal), manifest_sha256(data))
            explorer = "frontier"  # the learned one replaces it at each start
        self._core = JarvisCore(explorer, commonsense, success, seed)
        self._planner = planner
        self._perception = perception
        self._seeing: tuple[PerceptionCore, str] | None = None
        if perception != "oracle":
            from hearth.learn import perception as lperc

            folder, mode = lperc.resolve(perception) or (None, "both")
            self._seeing = (PerceptionCore(str(folder), manifest_sha256(data)), mode)
        self._data = data
        self._planners: dict[str, Any] = {}
        if planner != "lexicon":
            from hearth.learn import planner as lp

            for bench in ("edh", "tfd"):  # fail now, not at the first episode
                self._planners[bench] = lp.load(planner, bench, data)

    def __repr__(self) -> str:
        c = self._core.config()
        return (
            f"Jarvis(explorer={c['explorer']!r}, commonsense={c['commonsense']}, "
            f"success={c['success']!r}, planner={self._planner!r}, "
            f"perception={self._perception!r}, explorer={self._explorer!r})"
        )

    #: Its name in evaluation records.
    name: ClassVar[str] = "jarvis"

    def reset(self, seed: int | None = None) -> None:
        """Forgets the episode; call between episodes. ``seed`` reseeds its random choices
        (``hearth.evaluate`` gives each instance its own, as ``hearth eval`` does)."""
        self._core.reset(seed)

    def inspect(self) -> dict[str, Any]:
        """What it shows a person watching: ``{"subgoal": "Pickup Mug" or None, "map":
        its semantic map as an HxWx3 uint8 picture or None}`` (:mod:`hearth.video`)."""
        subgoal, picture = self._core.inspect()
        return {"subgoal": subgoal, "map": picture}

    @property
    def plan(self) -> list[tuple[str, str]]:
        """The current plan of (verb, object class) subgoals."""
        return list(self._core.plan())

    def _start(self, info: Mapping[str, Any]) -> None:
        if "dialog" not in info:
            raise InvalidOptionError(
                f"Jarvis needs info['dialog'] (the hearth envs provide it); got keys {sorted(info)}"
            )
        # TATC: it hears every message as it arrives, the task statement too, so it
        # starts from no dialog.
        listen = info.get("benchmark") == "tatc"
        dialog = [] if listen else [(str(s), str(t)) for s, t in info["dialog"]]
        history = [
            (int(a[0]), bool(a[3]), a[5] if len(a) > 5 else None)
            for a in info.get("history", {}).get("actions", [])
        ]
        planner = self._planners.get("edh" if history else "tfd")
        seeing = self._seeing or (None, "both")
        self._core.start(dialog, history, planner, *seeing, self._goal, listen)

    def act(self, obs: Mapping[str, np.ndarray], info: Mapping[str, Any]) -> dict[str, Any]:
        """The next action ``{"action": id, "point": float32 (x, y)}`` for the env."""
        missing = [k for k in self.required_observations if k not in obs]
        if missing:
            raise InvalidOptionError(
                f"Jarvis needs the observations {list(self.required_observations)}; missing "
                f"{missing}: make the env with observations={list(self.required_observations)}"
            )
        if not self._core.started:
            self._start(info)
        # TATC: what the commander said since the last action (with its location hint).
        hints = info.get("heard_hints") or []
        for k, text in enumerate(info.get("heard") or []):
            h = hints[k] if k < len(hints) else None
            hint = None if h is None else (h["requested"], h["object_type"], h["ahead"], h["left"])
            spots = None if h is None else [(float(p[0]), float(p[1])) for p in h["hotspots"]]
            self._core.hear(str(text), hint, spots)
        # Whether the previous action went through: TEACh followers learn it (JARVIS
        # records it); only the "sim_flag" ablation uses it to judge success.
        last = bool(info["action_success"]) if info.get("action", -1) != -1 else None
        a, x, y = self._core.act(
            np.ascontiguousarray(obs["rgb"], dtype=np.uint8),
            np.ascontiguousarray(obs["depth"], dtype=np.float32),
            np.ascontiguousarray(obs["semantic"], dtype=np.int32),
            np.ascontiguousarray(obs["instance"], dtype=np.int32),
            last,
        )
        out: dict[str, Any] = {"action": int(a), "point": np.array([x, y], dtype=np.float32)}
        if a == TEXT:
            # TATC: a question for the commander ("what should I do next?").
            out["text"] = self._core.utterance() or ""
        return out

    @property
    def plan_changes(self) -> int:
        """TATC: how often a commander message changed its plan this episode."""
        return int(self._core.plan_changes)


#: The Text action id (a TATC follower's utterance).
TEXT = 17

__all__ = ["TEXT", "Jarvis"]
