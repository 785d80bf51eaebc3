"""Learner views of the hearth envs: flat ``Discrete`` actions with masks, the
dialog as token ids, and :func:`learner_env` that stacks both so SB3's
``MultiInputPolicy`` (and sb3-contrib's ``MaskablePPO``) train with no glue.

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

from hearth._core import InvalidActionError, InvalidOptionError
from hearth.envs.base import HearthEnv
from hearth.text import tokenize, vocabulary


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
