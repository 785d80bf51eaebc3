"""The native vector envs: N hearth worlds stepped in Rust across threads with the
GIL released (``gymnasium.make_vec("hearth/Household-v0", num_envs=N)``).

Invariants: env ``i`` seeded with ``s`` gives exactly what a single env seeded
with ``s`` gives for the same actions (each env keeps its own NumPy generator and
draws episode seeds from it the way ``HearthEnv.reset`` does); autoreset follows
``metadata["autoreset_mode"]`` (``NEXT_STEP`` by default, ``SAME_STEP`` and
``DISABLED`` on request), on the stepping threads inside the step (a
``family``-restricted env chooses its starts in Python, one env at a time); batched
arrays are fresh each call. After every call the env names each env's next
episode seed (peeked from its generator, consumed as before), so idle worker
threads build those starts while the caller is away; a reset then takes the
built start, which is the start it would have made.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, ClassVar

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from hearth._core import InvalidActionError, InvalidOptionError, InvalidPointError, VecCore
from hearth.envs import _common, _family

#: Keys of the numeric info arrays.
INFO_KEYS = (
    "floorplan",
    "seed",
    "steps",
    "failures",
    "goal_satisfied",
    "goal_total",
    "progress",
    "success",
    "action",
    "action_success",
)


_INT64, _FLOAT32 = np.dtype(np.int64), np.dtype(np.float32)
#: Episode seeds drawn from an env's generator at a time.
_SEED_BLOCK = 16


class HearthVectorEnv(VectorEnv):
    """N hearth envs of one kind, stepped together in Rust.

    Arguments are those of the single env (``width``, ``height``, ``observations``,
    ``max_steps``, ``floorplans``, ``generate_dialog``, ``target_slots``,
    ``solvable_only``) plus ``threads`` (threads stepping the envs, the caller's
    included; 0 = one per core; they take envs off one queue per step, build each env's
    next start between steps, and spin about half a millisecond before they park) and
    ``autoreset_mode``. Autoresets (``NEXT_STEP`` and
    ``SAME_STEP``) run on those threads inside the step call. With
    ``target_slots > 0`` the action space is the flat ``Discrete`` view (``FlatActions``) and
    :meth:`action_masks` gives the masks. ``info`` holds numeric arrays (each with its
    ``_key`` mask); :meth:`env_info` gives one env's full info (task, dialog, ...).
    """

    metadata: ClassVar[dict[str, Any]] = {
        "autoreset_mode": AutoresetMode.NEXT_STEP,
        "render_modes": [],
        "render_fps": 4,
    }
    _kind: ClassVar[str] = "household"
    #: Whether a reset's task may omit ``params`` (the env then draws them).
    _draws_params: ClassVar[bool] = False

    def __init__(
        self,
        num_envs: int = 1,
        *,
        width: int | None = None,
        height: int | None = None,
        observations: Sequence[str] | None = None,
        max_steps: int | None = None,
        floorplans: Sequence[int] | None = None,
        generate_dialog: bool | None = None,
        target_slots: int = 0,
        threads: int = 0,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        render_mode: str | None = None,
        max_episode_steps: int | None = None,
        solvable_only: bool | None = None,
    ) -> None:
        if render_mode is not None:
            raise InvalidOptionError("the hearth vector envs do not render; use render_mode=None")
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)):
            raise InvalidOptionError(f"num_envs must be an int >= 1, got {num_envs!r}")
        try:
            self._autoreset = AutoresetMode(autoreset_mode)
        except ValueError:
            raise InvalidOptionError(
                f"unknown autoreset_mode {autoreset_mode!r}: allowed are "
                f"{[m.value for m in AutoresetMode]}"
            ) from None
        self.metadata = {**self.metadata, "autoreset_mode": self._autoreset}
        self.config = _common.env_config(
            self._kind,
            width=width,
            height=height,
            observations=observations,
            max_steps=max_episode_steps if max_steps is None else max_steps,
            floorplans=floorplans,
            target_slots=target_slots,
            generate_dialog=generate_dialog,
            solvable_only=solvable_only,
        )
        self.num_envs = int(num_envs)
        self._core = VecCore(self.num_envs, self.config, threads)
        self._threads = int(self._core.threads)
        self.render_mode = None
        self.single_observation_space = _common.observation_space(self.config.layout())
        if self.target_slots > 0:
            self.single_action_space: spaces.Space = spaces.Discrete(self.config.flat_n)
        else:
            self.single_action_space = _common.action_space()
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._rngs: list[np.random.Generator | None] = [None] * self.num_envs
        #: Seeds drawn ahead for same-step autoresets (still to be used).
        self._next_seeds: list[int | None] = [None] * self.num_envs
        #: Seeds drawn from each env's generator and not yet handed out, in order.
        self._drawn: list[list[int]] = [[] for _ in range(self.num_envs)]
        self._needs_reset = np.zeros(self.num_envs, dtype=bool)
        self._started = False

    @property
    def target_slots(self) -> int:
        """Visible-object slots of the flat action view (0 = Dict actions)."""
        return self.config.target_slots

    @property
    def threads(self) -> int:
        """Worker threads stepping the envs."""
        return int(self._core.threads)

    def _episode_seed(self, i: int) -> int:
        """The next episode seed of env ``i`` (consumed)."""
        seed = self._next_seeds[i]
        if seed is not None:
            self._next_seeds[i] = None
            return seed
        drawn = self._drawn[i]
        if not drawn:
            rng = self._rngs[i]
            if rng is None:
                rng, _ = seeding.np_random(None)
                self._rngs[i] = rng
            # A block of draws is the same sequence as as many single draws.
            drawn.extend(rng.integers(0, 2**63, size=_SEED_BLOCK).tolist())
            drawn.reverse()
        return drawn.pop()

    def _peek_seed(self, i: int) -> int:
        """The next episode seed of env ``i``, left for :meth:`_episode_seed` (each env
        draws the same sequence whether or not a step looked ahead)."""
        seed = self._next_seeds[i]
        if seed is None:
            seed = self._next_seeds[i] = self._episode_seed(i)
        return seed

    def _seed_list(self, seed: int | Sequence[int | None] | None) -> list[int | None]:
        if seed is None:
            return [None] * self.num_envs
        if isinstance(seed, (int, np.integer)) and not isinstance(seed, bool):
            return [int(seed) + i for i in range(self.num_envs)]
        seeds = list(seed)
        if len(seeds) != self.num_envs:
            raise InvalidOptionError(
                f"seed has {len(seeds)} entries; this vector env has {self.num_envs} envs"
            )
        return seeds

    def reset(
        self,
        *,
        seed: int | Sequence[int | None] | None = None,
        options: dict[str, Any] | None = None,
    ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """Resets every env (or those of ``options["reset_mask"]``); seeds ``seed + i``."""
        options = dict(options or {})
        mask = options.pop("reset_mask", None)
        mask = np.ones(self.num_envs, bool) if mask is None else np.asarray(mask, dtype=bool)
        if mask.shape != (self.num_envs,):
            raise InvalidOptionError(f"reset_mask must have shape ({self.num_envs},)")
        opts = _common.parse_options(options, draw_params=self._draws_params)
        for i, s in enumerate(self._seed_list(seed)):
            if mask[i] and (s is not None or self._rngs[i] is None):
                self._rngs[i], _ = seeding.np_random(s)
                self._next_seeds[i] = None
                self._drawn[i] = []
        seeds = [self._episode_seed(i) if mask[i] else 0 for i in range(self.num_envs)]
        out = self._reset_envs(seeds, mask, opts)
        self._needs_reset[mask] = False
        self._started = True
        self._prepare()
        return out["obs"], out["info"]

    def _prepare(self) -> None:
        """Names each env's next episode seed to the core, whose idle workers then
        build those starts ahead (a plain reset with that seed takes the built start,
        the same episode; with one thread nothing is built)."""
        if self._threads > 1 and not self._custom_autoreset():
            nxt = self._next_seeds
            if None in nxt:
                for i in [i for i, seed in enumerate(nxt) if seed is None]:
                    self._peek_seed(i)
            self._core.prepare(list(nxt))

    def _reset_envs(
        self, seeds: list[int], mask: np.ndarray, opts: dict[str, Any]
    ) -> dict[str, Any]:
        """Resets the envs of ``mask`` (the core's output for all envs); a subclass may
        choose the starts differently (e.g. restricted to a task family)."""
        return self._core.reset(seeds, mask.tolist(), **opts)

    def _custom_autoreset(self) -> bool:
        """Whether autoresets must go through :meth:`_reset_envs` (the core's own reset
        inside a step always makes a plain start)."""
        return False

    def _actions(self, actions: Any) -> tuple[np.ndarray, np.ndarray | None]:
        n = self.num_envs
        if self.target_slots > 0:
            a = np.asarray(actions)
            if a.shape != (n,) or not np.issubdtype(a.dtype, np.integer):
                raise InvalidActionError(
                    f"flat actions must be an int array of shape ({n},), got "
                    f"{getattr(a, 'dtype', type(actions))} {a.shape}"
                )
            return a.astype(np.int64), None
        if not (
            isinstance(actions, dict)
            and len(actions) == 2
            and "action" in actions
            and "point" in actions
        ):
            raise InvalidActionError(
                f"actions must be a dict {{'action': ({n},) ints, 'point': ({n}, 2) floats}}"
            )
        a, p = actions["action"], actions["point"]
        # Fast path: what the action space samples (int64 actions, float32 points).
        if (
            type(a) is np.ndarray
            and type(p) is np.ndarray
            and a.dtype is _INT64
            and p.dtype is _FLOAT32
            and a.shape == (n,)
            and p.shape == (n, 2)
            and p.flags.c_contiguous
        ):
            return a, p
        a = np.asarray(a)
        if a.shape != (n,) or not np.issubdtype(a.dtype, np.integer):
            raise InvalidActionError(f"actions['action'] must be an int array of shape ({n},)")
        try:
            p = np.asarray(p, dtype=np.float32)
        except (TypeError, ValueError):
            raise InvalidPointError(f"actions['point'] must be floats of shape ({n}, 2)") from None
        if p.shape != (n, 2):
            raise InvalidPointError(f"actions['point'] must have shape ({n}, 2), got {p.shape}")
        return a.astype(np.int64), np.ascontiguousarray(p)

    def step(
        self, actions: Any
    ) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """Steps every env (autoresetting as ``metadata["autoreset_mode"]`` says)."""
        if not self._started:
            raise InvalidOptionError("call reset() before step()")
        acts, pts = self._actions(actions)
        mask = self._needs_reset.copy()
        ended = mask.tolist()
        any_ended = True in ended
        if self._autoreset is AutoresetMode.DISABLED and any_ended:
            from hearth._core import EpisodeFinishedError

            raise EpisodeFinishedError(
                f"envs {np.flatnonzero(mask).tolist()} have ended; reset them with "
                "reset(options={'reset_mask': ...}) (autoreset_mode DISABLED)"
            )
        if any_ended:
            seeds = [self._episode_seed(i) if e else 0 for i, e in enumerate(ended)]
        else:
            seeds = [0] * self.num_envs
        # Same-step autoresets run on the workers in the same call, each with the seed
        # its env would draw next (consumed only where the episode ended).
        same = self._autoreset is AutoresetMode.SAME_STEP and not self._custom_autoreset()
        ahead = [self._peek_seed(i) for i in range(self.num_envs)] if same else None
        if pts is None:
            out = self._core.step_flat(acts, seeds, ended, ahead)
        else:
            out = self._core.step(acts, pts, seeds, ended, ahead)
        if any_ended and self._custom_autoreset():
            # The core restarted these envs with a plain start: start them again the
            # way this env chooses its starts and take their rows from that output.
            again = self._reset_envs(seeds, mask, {})
            for k, v in again["obs"].items():
                out["obs"][k][mask] = v[mask]
            for k, v in again["info"].items():
                out["info"][k][mask] = v[mask]
        obs, reward = out["obs"], out["reward"]
        terminated, truncated = out["terminated"], out["truncated"]
        info = out["info"]
        done = terminated | truncated
        if same:
            if "final" in out:
                final_obs = np.empty(self.num_envs, dtype=object)
                final_info = np.empty(self.num_envs, dtype=object)
                fobs, finfo = out["final_obs"], out["final_info"]
                for i in np.flatnonzero(done):
                    self._episode_seed(i)  # the seed its autoreset used
                    final_obs[i] = {k: v[i].copy() for k, v in fobs.items()}
                    final_info[i] = {k: finfo[k][i] for k in INFO_KEYS}
                info["final_obs"], info["_final_obs"] = final_obs, done.copy()
                info["final_info"], info["_final_info"] = final_info, done.copy()
            self._needs_reset[:] = False
        elif self._autoreset is AutoresetMode.SAME_STEP and done.any():
            final_obs = np.empty(self.num_envs, dtype=object)
            final_info = np.empty(self.num_envs, dtype=object)
            for i in np.flatnonzero(done):
                final_obs[i] = {k: v[i].copy() for k, v in obs.items()}
                final_info[i] = {k: info[k][i] for k in INFO_KEYS}
            seeds = [self._episode_seed(i) if done[i] else 0 for i in range(self.num_envs)]
            again = self._reset_envs(seeds, done, {})
            obs = again["obs"]
            info = again["info"]
            info["final_obs"], info["_final_obs"] = final_obs, done.copy()
            info["final_info"], info["_final_info"] = final_info, done.copy()
            self._needs_reset[:] = False
        else:
            self._needs_reset = done  # a fresh array of this step
        self._prepare()
        return obs, reward, terminated, truncated, info

    def action_masks(self) -> np.ndarray:
        """Flat action masks, (num_envs, 17 + 8 * target_slots) bool."""
        if self.target_slots == 0:
            raise InvalidOptionError("action masks need target_slots > 0 (the flat action view)")
        return self._core.action_masks()

    def env_info(self, i: int) -> dict[str, Any]:
        """The full info dict of env ``i`` (task, dialog, last action, ...)."""
        return self._core.env_info(int(i))

    def close_extras(self, **kwargs: Any) -> None:
        """Nothing to release."""


class HouseholdVectorEnv(HearthVectorEnv):
    """Vector form of ``hearth/Household-v0``.

    Args:
        num_envs: number of envs.
        family: restricts every reset (and autoreset) to one of ``hearth.task_families()``,
            as ``HouseholdEnv(family=...)`` does; env ``i`` seeded with ``s`` starts what a
            single restricted env seeded with ``s`` starts.
        **kwargs: the arguments of :class:`HearthVectorEnv`.
    """

    _kind: ClassVar[str] = "household"
    _draws_params: ClassVar[bool] = True

    def __init__(self, num_envs: int = 1, *, family: str | None = None, **kwargs: Any) -> None:
        self.family = None if family is None else _family.check_family(family)
        super().__init__(num_envs, **kwargs)
        self._sampler: _family.FamilySampler | None = None

    def _custom_autoreset(self) -> bool:
        return self.family is not None

    def _reset_envs(
        self, seeds: list[int], mask: np.ndarray, opts: dict[str, Any]
    ) -> dict[str, Any]:
        draw, opts = _family.family_request(opts, self.family)
        if draw is None:
            return self._core.reset(seeds, mask.tolist(), **opts)
        if self._sampler is None:
            self._sampler = _family.FamilySampler(
                self.config.floorplans, solvable_only=self.config.solvable_only
            )
        which = np.flatnonzero(mask).tolist()
        if not which:
            return self._core.reset(seeds, mask.tolist())
        out: dict[str, Any] = {}
        for i in which:  # one start each: the core takes one task per call
            seed, floorplan, task = self._sampler.draw(draw, seeds[i], opts.get("floorplan"))
            one = [j == i for j in range(self.num_envs)]
            row_seeds = [seed if j == i else 0 for j in range(self.num_envs)]
            out = self._core.reset(row_seeds, one, **{**opts, "floorplan": floorplan, "task": task})
        return out  # the last output holds every env's current rows


class PickupVectorEnv(HearthVectorEnv):
    """Vector form of ``hearth/Pickup-v0``."""

    _kind: ClassVar[str] = "pickup"
