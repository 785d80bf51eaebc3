"""Hearth: a fast, deterministic household simulator (TEACh in Rust), used from Python.

The compiled core lives in :mod:`hearth._core`; this package re-exports it and adds
the command line (``python -m hearth``) and, later, the Gymnasium environments.

Example:
    >>> import hearth
    >>> sim = hearth.Sim(1, seed=0)  # floorplan 1 (a kitchen)
    >>> result = sim.step(hearth.action_names().index("Pickup"), 0.5, 0.6)
    >>> frame = sim.render(300, 300)  # dict of rgb / depth / instance arrays
"""

from hearth._core import (
    MAX_FAILURES,
    MAX_STEPS,
    NUM_ACTIONS,
    TARGET_RES,
    EpisodeFinishedError,
    HearthError,
    InternalError,
    InvalidActionError,
    InvalidPointError,
    InvalidResolutionError,
    InvalidSeedError,
    InvalidSnapshotError,
    Sim,
    Snapshot,
    UnknownFloorplanError,
    __version__,
    action_names,
    failure_codes,
    failure_info,
    floorplan_ids,
    object_types,
    room_type,
)

__all__ = [
    "MAX_FAILURES",
    "MAX_STEPS",
    "NUM_ACTIONS",
    "TARGET_RES",
    "EpisodeFinishedError",
    "HearthError",
    "InternalError",
    "InvalidActionError",
    "InvalidPointError",
    "InvalidResolutionError",
    "InvalidSeedError",
    "InvalidSnapshotError",
    "Sim",
    "Snapshot",
    "UnknownFloorplanError",
    "__version__",
    "action_names",
    "failure_codes",
    "failure_info",
    "floorplan_ids",
    "object_types",
    "room_type",
]
