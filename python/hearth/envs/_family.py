"""Restricting ``hearth/Household-v0`` to one task family.

A reset that names only a family (``options={"task": {"family": F}}``, or an env made
with ``family=F``) gets a task of that family whose parameters are feasible in the
scene, drawn from the episode seed:

* a family without parameters ("Water Plant", "Coffee", "Plate Of Toast") goes to the
  core as it is: the core draws a floorplan where the family is feasible from the seed;
* a family with parameters ("Put All X On Y", ...) is drawn by the core's own default
  choice (the one a reset with no task makes: a floorplan from the seed, then a family
  feasible there, then parameters with the core's feasibility-aware sampler), restricted
  to the family by rejection: the seeds ``seed, mix(seed, 1), mix(seed, 2), ...`` are
  tried on a dialog-free probe core until the first task its default choice draws is
  of that family and (unless the env has ``solvable_only=False``) the expert solves
  it. The episode is then started with that seed, floorplan and task.

Invariant: the drawn start depends only on (family, seed, floorplan pool, floorplan
option); the observations, resolution and dialog settings do not change it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from hearth._core import EnvConfig, EnvCore, InvalidTaskError, task_families, task_params

#: Seeds tried per draw before giving up (the rarest family in the default pool is drawn
#: by the default choice in about 1 scene of 130).
MAX_DRAWS = 4000

_MASK63 = (1 << 63) - 1


def check_family(family: Any) -> str:
    """``family`` if it is one of :func:`hearth.task_families`, else InvalidTaskError.

    Args:
        family: a TEACh family name, e.g. "Water Plant".

    Returns:
        The family name.
    """
    allowed = task_families()
    if not isinstance(family, str) or family not in allowed:
        names = ", ".join(f'"{f}"' for f in allowed)
        raise InvalidTaskError(f"unknown task family {family!r}: allowed are {names}")
    return family


def takes_params(family: str) -> bool:
    """Whether ``family`` has parameters (``hearth.task_params(family)`` is not empty)."""
    return bool(task_params(family))


def mix_seed(seed: int, k: int) -> int:
    """The ``k``-th candidate seed of a draw (``k = 0``: ``seed`` itself); splitmix64."""
    if k == 0:
        return seed
    z = (seed + 0x9E3779B97F4A7C15 * k) & 0xFFFFFFFFFFFFFFFF
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & 0xFFFFFFFFFFFFFFFF
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & 0xFFFFFFFFFFFFFFFF
    return (z ^ (z >> 31)) & _MASK63


class FamilySampler:
    """Draws starts of one family with the core's default choice (see the module docstring).

    Args:
        floorplans: the env's floorplan pool (``EnvConfig.floorplans``).
        max_draws: seeds tried before a draw fails.
        solvable_only: keep only draws the expert solves (``EnvConfig.solvable_only``).
    """

    def __init__(
        self, floorplans: Sequence[int], max_draws: int = MAX_DRAWS, solvable_only: bool = True
    ) -> None:
        self.floorplans = [int(f) for f in floorplans]
        self.max_draws = int(max_draws)
        config = EnvConfig(
            "household",
            width=16,
            height=16,
            observations=["pose"],
            floorplans=self.floorplans,
            generate_dialog=False,
            solvable_only=False,
        )
        self._probe = EnvCore(config)
        # Writing a dialog needs a solution: dialog_generated says whether one exists.
        self._solver = EnvCore(config.replace(generate_dialog=True)) if solvable_only else None

    def draw(
        self, family: str, seed: int, floorplan: int | None = None
    ) -> tuple[int, int, tuple[str, list[str]]]:
        """A start of ``family``: ``(episode seed, floorplan, (family, params))``.

        Args:
            family: a family with parameters (families without them need no draw).
            seed: the episode seed the reset would have used.
            floorplan: a fixed floorplan (the draw then varies only the small objects).

        Returns:
            The seed, floorplan and task to pass to ``EnvCore.reset``.
        """
        for k in range(self.max_draws):
            s = mix_seed(seed, k)
            _, info = self._probe.reset(s, floorplan=floorplan)
            if info["task_family"] != family:
                continue
            start = (s, int(info["floorplan"]), (family, list(info["task_params"])))
            if self._solver is None:
                return start
            _, solved = self._solver.reset(s, floorplan=start[1], task=start[2])
            if solved["dialog_generated"]:
                return start
        where = f"floorplan {floorplan}" if floorplan is not None else "the floorplan pool"
        raise InvalidTaskError(
            f"no task of family {family!r} was drawn in {self.max_draws} scenes of {where}: "
            "the family may be infeasible there; choose other floorplans or give the params"
        )


def family_request(
    opts: Mapping[str, Any], family: str | None
) -> tuple[str | None, dict[str, Any]]:
    """Splits parsed reset options into (family to draw, options for the core).

    Args:
        opts: options as parsed by ``_common.parse_options(..., draw_params=True)``
            (``task`` a (family, params) tuple, params None when not given).
        family: the env's ``family`` restriction, or None.

    Returns:
        ``(F, rest)`` when a task of family ``F`` with parameters must be drawn (``rest``
        then has no ``task``), else ``(None, opts)`` with the task filled in for a
        restricted env (params given explicitly, even ``[]``, go to the core as they are).
    """
    out = dict(opts)
    task = out.get("task")
    if task is not None:
        name, params = task
        if family is not None and name != family:
            raise InvalidTaskError(
                f"this env is restricted to the family {family!r} (its family argument); the "
                f"reset asked for {name!r}: ask for {family!r} or make the env without family"
            )
        if params is not None:
            return None, out
        check_family(name)
    elif family is not None:
        name = family
    else:
        return None, out
    if not takes_params(name):
        out["task"] = (name, [])
        return None, out
    out.pop("task", None)
    return name, out
