"""``hearth.Policy``: what any agent must provide to be evaluated like JARVIS.

A policy is an object with

- ``required_observations``: the observation keys it reads (a subset of ``rgb``,
  ``depth``, ``instance``, ``semantic``, ``pose``);
- optionally ``observation_size``: the side in pixels of the square frames it wants
  (default :data:`FRAME_SIZE`, TEACh's 300 x 300; smaller frames render faster);
- ``reset()``: forget the episode (called before each one);
- ``act(obs, info) -> {"action": int, "point": (x, y)}``: the next action, in the
  action Dict of the hearth envs (17 follower actions; ``point`` in [0, 1]^2 is where
  an interaction clicks).

``obs`` and ``info`` are what the benchmark envs return: ``info["dialog"]`` is the
dialog so far (``[[speaker, text], ...]``), ``info["benchmark"]`` is ``"edh"``,
``"tfd"`` or ``"tatc"``, an EDH episode's ``info["history"]`` holds the actions
before the segment (``[[id, x, y, success, failure, target type], ...]``) and their
subgoals, and in TATC ``info["heard"]`` holds what the commander said since the
follower's previous action. After the first step ``info["action"]`` and
``info["action_success"]`` describe the previous action.

:func:`hearth.evaluate` and ``hearth eval --agent module:factory`` run any such
object on a benchmark split with the same instances, limits and judging as the
Rust agents.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Protocol, runtime_checkable

import numpy as np

#: Default frame side (TEACh's egocentric 300 x 300 frames).
FRAME_SIZE = 300
#: The observation keys a policy may ask for.
OBSERVATIONS = ("rgb", "depth", "instance", "semantic", "pose")


@runtime_checkable
class Policy(Protocol):
    """The protocol (structural: no base class needed)."""

    required_observations: tuple[str, ...]

    def reset(self) -> None:
        """Forgets the episode."""

    def act(self, obs: Mapping[str, np.ndarray], info: Mapping[str, Any]) -> Mapping[str, Any]:
        """The next action ``{"action": id, "point": (x, y)}``."""
        ...


def observation_size(policy: Any) -> int:
    """The frame side `policy` wants (its ``observation_size``, default 300)."""
    return int(getattr(policy, "observation_size", None) or FRAME_SIZE)


__all__ = ["FRAME_SIZE", "OBSERVATIONS", "Policy", "observation_size"]
