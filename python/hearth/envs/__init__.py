"""Gymnasium environments of hearth, registered on ``import hearth``.

* ``hearth/Household-v0``: a TEACh task in a generated home (:class:`HouseholdEnv`).
* ``hearth/Pickup-v0``: curriculum, pick up the object in front (:class:`PickupEnv`).
* ``hearth/EDH-v0``: finish a segment of a recorded game from its history (:class:`EDHEnv`).
* ``hearth/TfD-v0``: do a whole task from its dialog (:class:`TfDEnv`).

Household and Pickup have a native vector env (``gymnasium.make_vec(id, num_envs=N)``, see
:mod:`hearth.envs.vector`); the benchmark envs read their instances from
:func:`hearth.data.load` (kwargs ``split`` and ``data_path``). TATC is a PettingZoo env:
:mod:`hearth.tatc`.
"""

from __future__ import annotations

import gymnasium as gym

from hearth.envs.base import HearthEnv
from hearth.envs.benchmark import EDHEnv, TfDEnv
from hearth.envs.household import HouseholdEnv, PickupEnv

__all__ = ["EDHEnv", "HearthEnv", "HouseholdEnv", "PickupEnv", "TfDEnv", "register_envs"]

#: (id, env entry point, vector entry point)
ENVS = (
    (
        "hearth/Household-v0",
        "hearth.envs.household:HouseholdEnv",
        "hearth.envs.vector:HouseholdVectorEnv",
    ),
    ("hearth/Pickup-v0", "hearth.envs.household:PickupEnv", "hearth.envs.vector:PickupVectorEnv"),
    ("hearth/EDH-v0", "hearth.envs.benchmark:EDHEnv", None),
    ("hearth/TfD-v0", "hearth.envs.benchmark:TfDEnv", None),
)


def register_envs() -> None:
    """Registers the hearth envs with Gymnasium (idempotent)."""
    for env_id, entry, vector_entry in ENVS:
        if env_id not in gym.registry:
            if vector_entry is None:
                gym.register(env_id, entry_point=entry)
            else:
                gym.register(env_id, entry_point=entry, vector_entry_point=vector_entry)


register_envs()
