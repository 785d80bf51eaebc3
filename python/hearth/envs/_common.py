"""Shared pieces of the hearth environments: spaces from the core's layout, and
validation of actions and reset options (raising the ``hearth.HearthError`` tree).

Invariant: spaces are built once per env from ``core.layout()``, so Rust and
Python never disagree about shapes, dtypes or bounds.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from gymnasium import spaces

from hearth._core import (
    EnvConfig,
    InvalidActionError,
    InvalidOptionError,
    InvalidPointError,
    InvalidTaskError,
    UnknownFloorplanError,
)

#: Number of follower actions (ids 0..=16; the Text action 17 is not part of these envs).
NUM_ENV_ACTIONS = 17
#: Reset options every hearth env accepts.
RESET_OPTIONS = ("floorplan", "task", "dialog")
#: Speakers of a dialog.
SPEAKERS = ("Commander", "Follower")


def observation_space(layout: Mapping[str, tuple]) -> spaces.Dict:
    """The Dict observation space of a core layout ``{key: (shape, dtype, low, high)}``."""
    parts: dict[str, spaces.Space] = {}
    for key, (shape, dtype, low, high) in layout.items():
        dt = np.dtype(dtype)
        lo = np.asarray(low, dtype=dt) if isinstance(low, list) else low
        hi = np.asarray(high, dtype=dt) if isinstance(high, list) else high
        parts[key] = spaces.Box(low=lo, high=hi, shape=tuple(shape), dtype=dt)
    return spaces.Dict(parts)


def action_space() -> spaces.Dict:
    """``Dict({"action": Discrete(17), "point": Box(0, 1, (2,), float32)})``."""
    return spaces.Dict(
        {
            "action": spaces.Discrete(NUM_ENV_ACTIONS),
            "point": spaces.Box(0.0, 1.0, shape=(2,), dtype=np.float32),
        }
    )


def _is_int(v: Any) -> bool:
    return isinstance(v, (int, np.integer)) and not isinstance(v, (bool, np.bool_))


#: Point dtypes the fast path of :func:`parse_action` takes as they are.
_POINT_DTYPES = (np.dtype(np.float32), np.dtype(np.float64))


def parse_action(action: Any) -> tuple[Any, float, float]:
    """``(action id, x, y)`` of a Dict action; raises InvalidActionError/InvalidPointError."""
    # Fast path: what the action space samples and what policies usually pass (a
    # plain dict of an int or int64 and a float array of shape (2,)); anything else takes the
    # checks below, which give the same result for these.
    if type(action) is dict and len(action) == 2:
        a, p = action.get("action"), action.get("point")
        if (
            (type(a) is int or type(a) is np.int64)
            and type(p) is np.ndarray
            and p.shape == (2,)
            and p.dtype in _POINT_DTYPES
        ):
            x, y = p.tolist()
            return int(a), x, y
    if not isinstance(action, Mapping):
        raise InvalidActionError(
            f"an action must be a dict {{'action': int in 0..=16, 'point': (x, y) in [0, 1]}}, "
            f"got {type(action).__name__}"
        )
    missing = [k for k in ("action", "point") if k not in action]
    if missing:
        raise InvalidActionError(
            f"the action dict lacks {missing}: it needs 'action' (0..=16) and 'point' ((x, y))"
        )
    extra = sorted(set(action) - {"action", "point"})
    if extra:
        raise InvalidActionError(f"unknown action keys {extra}: allowed are 'action', 'point'")
    a = action["action"]
    if isinstance(a, np.ndarray) and a.shape == () and np.issubdtype(a.dtype, np.integer):
        a = a.item()
    if not _is_int(a):
        raise InvalidActionError(
            f"action['action'] must be an integer in 0..=16, got {type(a).__name__}"
        )
    try:
        p = np.asarray(action["point"], dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise InvalidPointError(
            f"action['point'] must be two numbers (x, y) in [0, 1]: {e}"
        ) from None
    if p.shape != (2,):
        raise InvalidPointError(
            f"action['point'] must have shape (2,) (x, y in [0, 1]), got shape {p.shape}"
        )
    return a, float(p[0]), float(p[1])


def _floorplan(v: Any) -> int:
    if not _is_int(v):
        raise UnknownFloorplanError(
            f"option 'floorplan' must be an integer id (1-30, 201-230, 301-330, 401-430), "
            f"got {type(v).__name__}"
        )
    return int(v)


def _task(v: Any, draw_params: bool = False) -> tuple[str, list[str] | None]:
    if not isinstance(v, Mapping) or "family" not in v:
        raise InvalidTaskError(
            f'option \'task\' must be a dict {{"family": str, "params": [str, ...]}}, got {v!r:.80}'
        )
    unknown = sorted(set(v) - {"family", "params"})
    if unknown:
        raise InvalidTaskError(f"unknown task keys {unknown}: allowed are 'family', 'params'")
    family, params = v["family"], v.get("params", [])
    if not isinstance(family, str):
        raise InvalidTaskError(f"task 'family' must be a string, got {type(family).__name__}")
    if draw_params and "params" not in v:
        return family, None
    if isinstance(params, str) or not isinstance(params, Sequence):
        raise InvalidTaskError(
            f"task 'params' must be a list of strings, got {type(params).__name__}"
        )
    out = []
    for i, p in enumerate(params):
        if isinstance(p, bool) or not isinstance(p, (str, int)):
            raise InvalidTaskError(f"task params[{i}] must be a string, got {type(p).__name__}")
        out.append(str(p))
    return family, out


def _dialog(v: Any) -> list[tuple[str, str]]:
    if isinstance(v, (str, bytes)) or not isinstance(v, Sequence):
        raise InvalidOptionError(
            "option 'dialog' must be a list of [speaker, text] pairs, speakers "
            f"'Commander'/'Follower'; got {type(v).__name__}"
        )
    out = []
    for i, u in enumerate(v):
        if isinstance(u, (str, bytes)) or not isinstance(u, Sequence) or len(u) != 2:
            raise InvalidOptionError(f"dialog[{i}] must be a [speaker, text] pair, got {u!r:.80}")
        speaker, text = u
        if speaker not in SPEAKERS:
            raise InvalidOptionError(
                f"dialog[{i}]: unknown speaker {speaker!r}; speakers are 'Commander' and 'Follower'"
            )
        if not isinstance(text, str):
            raise InvalidOptionError(
                f"dialog[{i}]: the text must be a string, got {type(text).__name__}"
            )
        out.append((speaker, text))
    return out


def parse_options(
    options: Mapping[str, Any] | None, extra: Sequence[str] = (), draw_params: bool = False
) -> dict[str, Any]:
    """Validated reset options as keyword arguments of ``EnvCore.reset``.

    Args:
        options: the reset options.
        extra: further option names the caller handles.
        draw_params: a task without ``params`` comes back as ``(family, None)`` (the env
            draws them) instead of ``(family, [])``.
    """
    if options is None:
        return {}
    if not isinstance(options, Mapping):
        raise InvalidOptionError(
            f"options must be a dict with keys {list(RESET_OPTIONS)}, got {type(options).__name__}"
        )
    unknown = sorted(set(options) - set(RESET_OPTIONS) - set(extra))
    if unknown:
        raise InvalidOptionError(
            f"unknown reset options {unknown}: allowed are {list(RESET_OPTIONS) + list(extra)}"
        )
    out: dict[str, Any] = {}
    if options.get("floorplan") is not None:
        out["floorplan"] = _floorplan(options["floorplan"])
    if options.get("task") is not None:
        out["task"] = _task(options["task"], draw_params)
    if options.get("dialog") is not None:
        out["dialog"] = _dialog(options["dialog"])
    return out


def env_config(
    kind: str,
    *,
    width: int | None = None,
    height: int | None = None,
    observations: Sequence[str] | None = None,
    max_steps: int | None = None,
    floorplans: Sequence[int] | None = None,
    target_slots: int = 0,
    generate_dialog: bool | None = None,
    solvable_only: bool | None = None,
) -> EnvConfig:
    """The one :class:`hearth.EnvConfig` of an env's constructor arguments (``None``:
    the kind's default; the core validates every value)."""
    return EnvConfig(
        kind,
        width=width,
        height=height,
        observations=None if observations is None else check_observations(observations),
        max_steps=max_steps,
        floorplans=None if floorplans is None else [int(f) for f in floorplans],
        target_slots=int(target_slots),
        generate_dialog=None if generate_dialog is None else bool(generate_dialog),
        solvable_only=None if solvable_only is None else bool(solvable_only),
    )


def check_observations(observations: Any) -> list[str]:
    """The ``observations`` kwarg as a list of names (a single name is allowed)."""
    if isinstance(observations, str):
        return [observations]
    if not isinstance(observations, Sequence) or not all(isinstance(o, str) for o in observations):
        raise InvalidOptionError(
            "observations must be a list of names from 'rgb', 'depth', 'instance', 'semantic', "
            f"'pose'; got {observations!r:.80}"
        )
    return list(observations)


def upscale_to(img: np.ndarray, height: int) -> np.ndarray:
    """Nearest-neighbour resize of an HxWx3 image to ``height`` rows (aspect kept)."""
    h, w = img.shape[:2]
    width = max(1, math.floor(w * height / h + 0.5))
    rows = np.minimum((np.arange(height) * h) // height, h - 1)
    cols = np.minimum((np.arange(width) * w) // width, w - 1)
    return img[rows][:, cols]
