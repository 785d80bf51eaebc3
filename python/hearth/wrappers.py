"""Learner views of the hearth envs: flat ``Discrete`` actions with masks, the
dialog as token ids, and :func:`learner_env` that stacks both so SB3's
``MultiInputPolicy`` (and sb3-contrib's ``MaskablePPO``) train with no glue; for
symbolic learners, :class:`TaskShaping` (an optional shaping term on the progress
reward) and :class:`SlotFeatures` (the visible-object slots and the task as one
feature vector, for SB3's ``MlpPolicy``).

Flat action layout (``n = 17 + 8 * k``):

* ``0..=8``: Stop and the 8 motions (same ids as the env's actions);
* ``9..=16``: the 8 interactions (Pickup, Place, Open, Close, ToggleOn, ToggleOff,
  Slice, Pour) at the image centre;
* ``17 + 8 * s + j``: interaction ``j`` on visible-object slot ``s`` (``s < k``), at that
  object's pixel nearest its centroid. Slots are the objects in view, most pixels first.

``action_masks()`` is true for the first 17 and for a slot action when the slot is filled,
the object affords the interaction in its state and the hand allows it (Pickup: empty hand;
Place: holding; Slice: holding a knife; Pour: holding a liquid).
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from hearth._core import (
    MAX_FAILURES,
    InvalidActionError,
    InvalidOptionError,
    object_types,
    progress_check,
)
from hearth.envs.base import HearthEnv
from hearth.text import tokenize, vocabulary

#: Interactions of the flat view's slots, in slot order.
INTERACTIONS = ("Pickup", "Place", "Open", "Close", "ToggleOn", "ToggleOff", "Slice", "Pour")
_PICKUP = 9


def _hearth(env: gym.Env) -> HearthEnv:
    base = env.unwrapped
    if not isinstance(base, HearthEnv):
        raise InvalidOptionError(f"this wrapper needs a hearth env, got {type(base).__name__}")
    return base


class FlatActions(gym.Wrapper):
    """Flat ``Discrete(17 + 8 * k)`` actions over a hearth env, with ``action_masks()``."""

    def __init__(self, env: gym.Env, k: int = 8) -> None:
        super().__init__(env)
        if isinstance(k, bool) or not isinstance(k, int) or not 1 <= k <= 64:
            raise InvalidOptionError(
                f"k (visible-object slots) must be an int in 1..=64, got {k!r}"
            )
        _hearth(env).set_target_slots(k)
        self.k = k
        self.action_space = spaces.Discrete(17 + 8 * k)

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        """Decodes a flat action and steps the wrapped env with its Dict form."""
        scalar = isinstance(action, np.ndarray) and action.shape == ()
        if scalar or isinstance(action, np.integer):
            action = action.item()
        if isinstance(action, bool) or not isinstance(action, int):
            raise InvalidActionError(
                f"a flat action must be an int in 0..{self.action_space.n}, "
                f"got {type(action).__name__}"
            )
        a, x, y = _hearth(self.env).core.decode_flat(action)
        return self.env.step({"action": a, "point": np.array([x, y], dtype=np.float32)})

    def action_masks(self) -> np.ndarray:
        """Which flat actions are plausible now (bool array)."""
        return _hearth(self.env).core.action_mask()


class DialogTokens(gym.Wrapper):
    """Adds ``"dialog"``: the episode's dialog as ``length`` token ids (see :mod:`hearth.text`)."""

    def __init__(self, env: gym.Env, length: int = 64) -> None:
        super().__init__(env)
        if not isinstance(env.observation_space, spaces.Dict):
            raise InvalidOptionError("DialogTokens needs a Dict observation space")
        if isinstance(length, bool) or not isinstance(length, int) or length < 1:
            raise InvalidOptionError(f"length must be a positive int, got {length!r}")
        self.length = length
        vocab = len(vocabulary())
        self.observation_space = spaces.Dict(
            {
                **env.observation_space.spaces,
                "dialog": spaces.Box(0, vocab - 1, shape=(length,), dtype=np.int64),
            }
        )
        self._tokens = np.zeros(length, dtype=np.int64)

    def reset(self, **kwargs: Any) -> tuple[dict[str, Any], dict[str, Any]]:
        """Resets and tokenises the new dialog."""
        obs, info = self.env.reset(**kwargs)
        self._tokens = tokenize(info["dialog"], self.length)
        return {**obs, "dialog": self._tokens.copy()}, info

    def step(self, action: Any) -> tuple[dict[str, Any], float, bool, bool, dict[str, Any]]:
        """Steps; the dialog tokens are those of the reset (a fresh copy)."""
        obs, reward, terminated, truncated, info = self.env.step(action)
        return {**obs, "dialog": self._tokens.copy()}, reward, terminated, truncated, info

    def action_masks(self) -> np.ndarray:
        """The wrapped env's masks."""
        return self.env.get_wrapper_attr("action_masks")()


def learner_env(
    env_id: str = "hearth/Pickup-v0", k: int = 8, dialog_length: int | None = 64, **kwargs: Any
) -> gym.Env:
    """``gym.make(env_id, **kwargs)`` with :class:`FlatActions` and :class:`DialogTokens`."""
    env: gym.Env = FlatActions(gym.make(env_id, **kwargs), k=k)
    if dialog_length:
        env = DialogTokens(env, dialog_length)
    return env


def _flat_env(env: gym.Env, who: str) -> HearthEnv:
    base = _hearth(env)
    if base.target_slots == 0:
        raise InvalidOptionError(
            f"{who} needs the flat action view: wrap the env in FlatActions(env, k) first"
        )
    return base


def task_targets(env: HearthEnv, info: dict[str, Any]) -> tuple[set[int], set[str]]:
    """The task's objects now: ``(ids, types)``.

    ``ids`` are the objects named by the unmet steps of the core's progress check
    (:func:`hearth.progress_check`, the TATC commander's ProgressCheck), ``types`` their
    types plus the task parameters that are object types (X and Y of "Put All X On Y").

    Args:
        env: the hearth env (``env.unwrapped``) whose episode is checked.
        info: its latest info (``task_family``, ``task_params``).
    """
    report = progress_check(env.core, info["task_family"], list(info["task_params"]))
    ids: set[int] = set()
    types = {p for p in info["task_params"] if p in _TYPE_INDEX}
    for sub in report["subgoals"]:
        for step in sub["steps"]:
            if step["done"]:
                continue
            if step["object_id"] is not None:
                ids.add(int(step["object_id"]))
            if step["object_type"] is not None:
                types.add(step["object_type"])
    return ids, types


class TaskShaping(gym.Wrapper):
    """The goal-condition progress reward plus an optional shaping term.

    ``reward = progress increase + visible_bonus * n_seen + pickup_bonus * n_picked
    - step_penalty``, where ``n_seen`` counts the task objects that enter the flat view's
    slots for the first time in the episode (those in view at the reset count as seen)
    and ``n_picked`` those picked up for the first time. A task object is one of
    :func:`task_targets`: named by an unmet step of the progress check, or of a type the
    task names. Each object earns each bonus at most once per episode, so the shaping of
    an episode is bounded by ``(visible_bonus + pickup_bonus) * objects`` and cannot be
    farmed; with every coefficient 0 the rewards are the env's. ``info["shaping"]`` is
    the step's shaping term and ``info["env_reward"]`` the env's own reward.

    Args:
        env: a hearth env with the flat action view (:class:`FlatActions`).
        visible_bonus: bonus per task object seen for the first time.
        pickup_bonus: bonus per task object picked up for the first time.
        step_penalty: subtracted every step (0 by default: with Stop available or 30
            failures ending an episode, a penalty rewards ending episodes early).
    """

    def __init__(
        self,
        env: gym.Env,
        visible_bonus: float = 0.02,
        pickup_bonus: float = 0.05,
        step_penalty: float = 0.0,
    ) -> None:
        super().__init__(env)
        for name, v in (
            ("visible_bonus", visible_bonus),
            ("pickup_bonus", pickup_bonus),
            ("step_penalty", step_penalty),
        ):
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not v >= 0:
                raise InvalidOptionError(f"{name} must be a number >= 0, got {v!r}")
        self._base = _flat_env(env, "TaskShaping")
        self.visible_bonus = float(visible_bonus)
        self.pickup_bonus = float(pickup_bonus)
        self.step_penalty = float(step_penalty)
        self._seen: set[int] = set()
        self._picked: set[int] = set()

    def _relevant(self, info: dict[str, Any]) -> tuple[set[int], set[str]]:
        return task_targets(self._base, info)

    def reset(self, **kwargs: Any) -> tuple[Any, dict[str, Any]]:
        """Resets; the task objects in view now count as seen."""
        obs, info = self.env.reset(**kwargs)
        ids, types = self._relevant(info)
        self._seen = {v["id"] for v in info["visible"] if v["id"] in ids or v["type"] in types}
        self._picked = set()
        return obs, info

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        """Steps and adds the shaping term (see the class docstring)."""
        obs, reward, terminated, truncated, info = self.env.step(action)
        ids, types = self._relevant(info)
        bonus = -self.step_penalty
        for v in info["visible"]:
            if (v["id"] in ids or v["type"] in types) and v["id"] not in self._seen:
                self._seen.add(v["id"])
                bonus += self.visible_bonus
        if info["action"] == _PICKUP and info["action_success"]:
            state = self._base.core.state()
            held = state["agent"]["held"]
            relevant = held is not None and (held in ids or state["objects"][held]["type"] in types)
            if relevant and held not in self._picked:
                self._picked.add(held)
                bonus += self.pickup_bonus
        info = {**info, "shaping": bonus, "env_reward": reward}
        return obs, float(reward + bonus), terminated, truncated, info

    def action_masks(self) -> np.ndarray:
        """The wrapped env's masks."""
        return self.env.get_wrapper_attr("action_masks")()


_TYPES: tuple[str, ...] = tuple(t["name"] for t in object_types())
_TYPE_INDEX = {t: i for i, t in enumerate(_TYPES)}
#: Per-slot scalar features of :class:`SlotFeatures`, before the 8 mask bits and the type.
SLOT_FIELDS = (
    "filled",
    "step_object",
    "task_type",
    "pixels",
    "x",
    "y",
    "open",
    "on",
    "dirty",
    "water",
    "coffee",
    "cooked",
)
_STATE_FIELDS = ("open", "on", "dirty", "water", "coffee", "cooked")
_HEADINGS = (0, 90, 180, 270)
_PITCHES = (-30, 0, 30, 60)


def _state_flags(obj: dict[str, Any]) -> list[float]:
    liquid = obj["liquid"]
    return [
        float(obj["open"]),
        float(obj["on"]),
        float(obj["dirty"]),
        float(liquid == "Water"),
        float(liquid == "Coffee"),
        float(obj["cooked"]),
    ]


class SlotFeatures(gym.Wrapper):
    """A symbolic learner view: one float32 feature vector per step, and learner masks.

    The observation is ``Box(0, 1, (n,), float32)``, the concatenation of

    * per slot of the flat view (``k`` of them, the core's order): the fields of
      :data:`SLOT_FIELDS` (slot filled; the object is named by an unmet progress-check
      step; its type is a task type (see :func:`task_targets`); ``sqrt(pixels / 300^2)``;
      its click point x, y; its state: open, on, dirty, holds water, holds coffee,
      cooked), the 8 mask bits of its interactions and a one-hot of its type
      (``hearth.object_types()``);
    * the agent: one-hots of heading (0/90/180/270) and pitch (-30/0/30/60), holding,
      the held object's step-object and task-type flags, its state flags (as above) and
      a one-hot of its type;
    * the task: a multi-hot of the task types, progress, goal conditions satisfied /
      total, failures / 30, steps / max_steps, whether the last action succeeded and a
      one-hot of the last action (17 ids);
    * when the env observes ``depth``: a ``depth_grid`` x ``depth_grid`` grid of the
      nearest depth in each cell, ``min(d, 5 m) / 5`` (free space ahead, walls).

    The object types and states come from the simulator's state of the objects in
    view (oracle perception, as JARVIS's oracle segmentation); nothing outside the view
    is read except the progress check's step objects, given only as flags on objects
    in view or held.

    ``action_masks()`` is the flat view's mask with Look Up off at the top pitch and
    Look Down at the bottom one (they can only fail) and, by default, Stop off (success
    ends an episode by itself, so Stop can only end one early) and the 8 image-centre
    interactions off (the slot actions reach every object in the slots).

    Args:
        env: a hearth env with the flat action view (:class:`FlatActions`), possibly
            wrapped (e.g. in :class:`TaskShaping`).
        allow_stop: keep Stop in the mask.
        centre_actions: keep the image-centre interactions in the mask.
        depth_grid: cells per side of the depth grid (used when the env observes
            ``depth``; its width and height must be multiples of it).
    """

    def __init__(
        self,
        env: gym.Env,
        allow_stop: bool = False,
        centre_actions: bool = False,
        depth_grid: int = 8,
    ) -> None:
        super().__init__(env)
        self._base = _flat_env(env, "SlotFeatures")
        self.k = self._base.target_slots
        self.allow_stop = bool(allow_stop)
        self.centre_actions = bool(centre_actions)
        cfg = self._base.config
        self.depth_grid = 0
        if "depth" in cfg.observations:
            g = depth_grid
            if isinstance(g, bool) or not isinstance(g, int) or g < 1:
                raise InvalidOptionError(f"depth_grid must be a positive int, got {g!r}")
            if cfg.width % g or cfg.height % g:
                raise InvalidOptionError(
                    f"depth_grid {g} must divide the env's width and height "
                    f"({cfg.width} x {cfg.height})"
                )
            self.depth_grid = g
        t = len(_TYPES)
        self._slot_width = len(SLOT_FIELDS) + len(INTERACTIONS) + t
        self._agent_width = len(_HEADINGS) + len(_PITCHES) + 3 + len(_STATE_FIELDS) + t
        self._task_width = t + 5 + 17
        n = (
            self.k * self._slot_width
            + self._agent_width
            + self._task_width
            + self.depth_grid * self.depth_grid
        )
        self.observation_space = spaces.Box(0.0, 1.0, shape=(n,), dtype=np.float32)
        self._keep = np.ones(17 + 8 * self.k, dtype=bool)
        self._keep[0] = self.allow_stop
        if not self.centre_actions:
            self._keep[9:17] = False
        self._pitch = 0

    def reset(self, **kwargs: Any) -> tuple[np.ndarray, dict[str, Any]]:
        """Resets; the observation is the feature vector."""
        obs, info = self.env.reset(**kwargs)
        return self._features(obs, info), info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Steps the wrapped env with a flat action."""
        obs, reward, terminated, truncated, info = self.env.step(action)
        return self._features(obs, info), reward, terminated, truncated, info

    def action_masks(self) -> np.ndarray:
        """The flat view's mask, restricted as the class docstring says."""
        mask = self.env.get_wrapper_attr("action_masks")() & self._keep
        mask[5] &= self._pitch > _PITCHES[0]  # Look Up
        mask[6] &= self._pitch < _PITCHES[-1]  # Look Down
        return mask

    @property
    def slot_width(self) -> int:
        """Features per slot: :data:`SLOT_FIELDS`, 8 mask bits, the type one-hot."""
        return self._slot_width

    def slot_features(self, obs: np.ndarray) -> np.ndarray:
        """The slot part of an observation as a (k, slot_width) view."""
        return obs[: self.k * self._slot_width].reshape(self.k, self._slot_width)

    def _features(self, obs: dict[str, np.ndarray], info: dict[str, Any]) -> np.ndarray:
        out = np.zeros(self.observation_space.shape, dtype=np.float32)
        state = self._base.core.state()
        objects, agent = state["objects"], state["agent"]
        ids, types = task_targets(self._base, info)
        masks = self.env.get_wrapper_attr("action_masks")()
        nf, ni = len(SLOT_FIELDS), len(INTERACTIONS)
        for s, v in enumerate(info["visible"][: self.k]):
            row = out[s * self._slot_width : (s + 1) * self._slot_width]
            oid = int(v["id"])
            row[:6] = (
                1.0,
                float(oid in ids),
                float(v["type"] in types),
                min(1.0, float(np.sqrt(v["pixels"] / 90_000.0))),
                v["point"][0],
                v["point"][1],
            )
            row[6:nf] = _state_flags(objects[oid])
            row[nf : nf + ni] = masks[17 + 8 * s : 25 + 8 * s]
            row[nf + ni + _TYPE_INDEX[v["type"]]] = 1.0
        a = out[self.k * self._slot_width : self.k * self._slot_width + self._agent_width]
        heading, pitch = int(agent["heading"]) % 360, int(agent["pitch"])
        self._pitch = pitch
        if heading in _HEADINGS:
            a[_HEADINGS.index(heading)] = 1.0
        if pitch in _PITCHES:
            a[4 + _PITCHES.index(pitch)] = 1.0
        held = agent["held"]
        if held is not None:
            obj = objects[held]
            a[8:11] = (1.0, float(held in ids), float(obj["type"] in types))
            a[11:17] = _state_flags(obj)
            a[17 + _TYPE_INDEX[obj["type"]]] = 1.0
        at = self.k * self._slot_width + self._agent_width
        task = out[at : at + self._task_width]
        t = len(_TYPES)
        for name in types:
            task[_TYPE_INDEX[name]] = 1.0
        total = max(1, int(info["goal_total"]))
        task[t : t + 5] = (
            min(1.0, max(0.0, float(info["progress"]))),
            float(info["goal_satisfied"]) / total,
            min(1.0, float(info["failures"]) / MAX_FAILURES),
            min(1.0, float(info["steps"]) / self._base.config.max_steps),
            float(info["action_success"]),
        )
        if 0 <= info["action"] < 17:
            task[t + 5 + info["action"]] = 1.0
        if self.depth_grid:
            g = self.depth_grid
            d = np.asarray(obs["depth"], dtype=np.float32)
            h, w = d.shape
            cells = d.reshape(g, h // g, g, w // g).min(axis=(1, 3))
            out[at + self._task_width :] = np.minimum(cells, 5.0).ravel() / 5.0
        return out
