"""Gymnasium environments of hearth, registered on ``import hearth``.

* ``hearth/Household-v0``: a TEACh task in a generated home (:class:`HouseholdEnv`).
* ``hearth/Pickup-v0``: curriculum, pick up the object in front (:class:`PickupEnv`).

Both have a native vector env (``gymnasium.make_vec(id, num_envs=N)``, see
:mod:`hearth.envs.vector`). Later benchmark envs (EDH, TfD) subclass
:class:`~hearth.envs.base.HearthEnv` and register here.
"""

from __future__ import annotations

import gymnasium as gym

from hearth.envs.base import HearthEnv
from hearth.envs.household import HouseholdEnv, PickupEnv

__all__ = ["HearthEnv", "HouseholdEnv", "PickupEnv", "register_envs"]

#: (id, env entry point, vector entry point)
ENVS = (
    (
        "hearth/Household-v0",
        "hearth.envs.household:HouseholdEnv",
        "hearth.envs.vector:HouseholdVectorEnv",
    ),
    ("hearth/Pickup-v0", "hearth.envs.household:PickupEnv", "hearth.envs.vector:PickupVectorEnv"),
)


def register_envs() -> None:
    """Registers the hearth envs with Gymnasium (idempotent)."""
    for env_id, entry, vector_entry in ENVS:
        if env_id not in gym.registry:
            gym.register(env_id, entry_point=entry, vector_entry_point=vector_entry)


register_envs()
