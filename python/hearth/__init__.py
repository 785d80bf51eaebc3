"""Hearth: a fast, deterministic household simulator (TEACh in Rust), used from Python.

The compiled core lives in :mod:`hearth._core`; this package re-exports it and adds
the command line (``python -m hearth``), the datasets (:mod:`hearth.data`), the
Gymnasium environments (``hearth/Household-v0``, ``hearth/Pickup-v0``, ...; registered
on import, see :mod:`hearth.envs`), learner wrappers (:mod:`hearth.wrappers`) and an
SB3 vector env (:mod:`hearth.sb3`), and the evaluator of any policy
(:func:`hearth.evaluate`, :class:`hearth.Policy`).

Example:
    >>> import hearth
    >>> sim = hearth.Sim(1, seed=0)  # floorplan 1 (a kitchen)
    >>> result = sim.step(hearth.action_names().index("Pickup"), 0.5, 0.6)
    >>> frame = sim.render(300, 300)  # dict of rgb / depth / instance arrays
    >>> path = hearth.write_png("out/view.png", frame["rgb"])  # the core's PNG encoder
"""

from hearth import data
from hearth._core import (
    GAME_FORMAT_VERSION,
    GENERATOR_VERSION,
    MAX_FAILURES,
    MAX_STEPS,
    NUM_ACTIONS,
    TARGET_RES,
    DatasetError,
    EnvConfig,
    EnvCore,
    EpisodeFinishedError,
    HearthError,
    InternalError,
    InvalidActionError,
    InvalidOptionError,
    InvalidPointError,
    InvalidResolutionError,
    InvalidSeedError,
    InvalidSnapshotError,
    InvalidTaskError,
    OracleError,
    ReplayError,
    Sim,
    Snapshot,
    UnknownFloorplanError,
    UnknownSplitError,
    VecCore,
    __version__,
    action_names,
    decode_png,
    dialog_vocabulary,
    encode_png,
    failure_codes,
    failure_info,
    floorplan_ids,
    object_types,
    progress_check,
    read_png,
    room_type,
    search_object,
    select_oid,
    split_floorplans,
    task_description,
    task_families,
    task_params,
    write_png,
)
from hearth.evaluation import Summary, evaluate
from hearth.policy import Policy

__all__ = [
    "GAME_FORMAT_VERSION",
    "GENERATOR_VERSION",
    "MAX_FAILURES",
    "MAX_STEPS",
    "NUM_ACTIONS",
    "TARGET_RES",
    "DatasetError",
    "EnvConfig",
    "EnvCore",
    "EpisodeFinishedError",
    "HearthError",
    "InternalError",
    "InvalidActionError",
    "InvalidOptionError",
    "InvalidPointError",
    "InvalidResolutionError",
    "InvalidSeedError",
    "InvalidSnapshotError",
    "InvalidTaskError",
    "OracleError",
    "Policy",
    "ReplayError",
    "Sim",
    "Snapshot",
    "Summary",
    "UnknownFloorplanError",
    "UnknownSplitError",
    "VecCore",
    "__version__",
    "action_names",
    "data",
    "decode_png",
    "dialog_vocabulary",
    "encode_png",
    "evaluate",
    "failure_codes",
    "failure_info",
    "floorplan_ids",
    "object_types",
    "progress_check",
    "read_png",
    "room_type",
    "search_object",
    "select_oid",
    "split_floorplans",
    "task_description",
    "task_families",
    "task_params",
    "write_png",
]

try:  # The environments need gymnasium (a dependency of the package; absent only in odd installs).
    import gymnasium as _gymnasium  # noqa: F401
except ImportError:  # pragma: no cover
    pass
else:
    from hearth import envs as envs  # registers the hearth/... environments
