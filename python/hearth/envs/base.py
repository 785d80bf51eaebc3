"""``HearthEnv``: the Gymnasium machinery shared by every hearth environment.

A subclass sets ``_kind`` (the core's env kind, whose defaults the core knows); the
class holds one ``EnvConfig`` and a Rust ``EnvCore`` (``self._core``) that does the
work. Invariants: spaces are cached objects built from the config's layout;
observations are fresh arrays; rewards are Python floats and flags Python bools; an
env pickles mid-episode (its config by value, its core state as bytes) and the copy
continues identically.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np

from hearth._core import EnvCore, EpisodeFinishedError, InvalidOptionError
from hearth.envs import _common


class HearthEnv(gym.Env):
    """Base class of the hearth Gymnasium environments (see :class:`HouseholdEnv`).

    The constructor arguments become one :class:`hearth.EnvConfig` (``self.config``;
    ``None`` takes the kind's default), validated by the core.
    """

    metadata: ClassVar[dict[str, Any]] = {"render_modes": ["rgb_array", "ansi"], "render_fps": 4}
    _kind: ClassVar[str] = "household"
    #: Whether a reset's task may omit ``params`` (the env then draws them).
    _draws_params: ClassVar[bool] = False

    def __init__(
        self,
        render_mode: str | None = None,
        width: int | None = None,
        height: int | None = None,
        observations: Sequence[str] | None = None,
        max_steps: int | None = None,
        floorplans: Sequence[int] | None = None,
        generate_dialog: bool | None = None,
        render_top_down: bool = False,
        target_slots: int = 0,
        solvable_only: bool | None = None,
        build_ahead: bool = True,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise InvalidOptionError(
                f"unknown render_mode {render_mode!r}: allowed are "
                f"{self.metadata['render_modes']} or None"
            )
        self.render_mode = render_mode
        self.config = _common.env_config(
            self._kind,
            width=width,
            height=height,
            observations=observations,
            max_steps=max_steps,
            floorplans=floorplans,
            target_slots=target_slots,
            generate_dialog=generate_dialog,
            solvable_only=solvable_only,
        )
        self.render_top_down = bool(render_top_down)
        self._core = EnvCore(self.config)
        self.observation_space = _common.observation_space(self.config.layout())
        self.action_space = _common.action_space()
        self._started = False
        self.build_ahead = bool(build_ahead)
        # Episode seeds drawn ahead of their resets, with the generator they came from.
        self._peeked: tuple[np.random.Generator, list[int]] | None = None
        # Whether the resets so far have used what was built ahead (see _prepare).
        self._ahead_used = True

    @property
    def target_slots(self) -> int:
        """Number of visible-object slots of the flat action view (0 = off)."""
        return self.config.target_slots

    def set_target_slots(self, k: int) -> None:
        """Turns the flat action view on with ``k`` slots (call reset afterwards)."""
        if k != self.target_slots:
            self.config = self.config.replace(target_slots=int(k))
            self._core = EnvCore(self.config)
            self._started = False

    @property
    def core(self) -> EnvCore:
        """The Rust core (for wrappers and the later benchmark envs)."""
        return self._core

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """Starts an episode; see the class docstring for the options."""
        super().reset(seed=seed)
        opts = _common.parse_options(options, draw_params=self._draws_params)
        plain = self._plain(opts)
        episode_seed = self._episode_seed(plain)
        obs, info = self._start(episode_seed, opts)
        self._started = True
        if plain:
            if seed is None:
                self._ahead_used = True
            self._prepare()
        return obs, info

    #: How many next plain starts a single env has built ahead.
    AHEAD: ClassVar[int] = 4

    def _plain(self, opts: dict[str, Any]) -> bool:
        """Whether a reset with these parsed options is the core's plain start of its
        seed (the start that can be built ahead)."""
        return not opts and type(self)._start is HearthEnv._start

    def _episode_seed(self, plain: bool) -> int:
        """The next draw of the episode seed stream: a seed drawn ahead (when the
        generator is still the one it came from) or a fresh draw. A reset that does
        not use the start built for its seed (a new seed, options) stops the building
        ahead until the next seedless plain reset."""
        gen = self.np_random
        peeked = self._peeked
        if peeked is not None and peeked[0] is gen and peeked[1]:
            seed = peeked[1].pop(0)
            self._ahead_used = plain
            if not plain:  # its start, built for no options, is not this one
                self._core.prepare(peeked[1])
            return seed
        if peeked is not None and peeked[1]:
            # A new generator: the starts built for the old one's seeds are wasted.
            self._ahead_used = False
            self._core.prepare([])
        self._peeked = None
        return int(gen.integers(0, 2**63))

    def _prepare(self) -> None:
        """Draws the next episode seeds ahead and has the core build their starts on
        a background thread while this episode runs (a seedless plain reset then
        takes its built start: the same episode, sooner). Off with
        ``build_ahead=False``, and while resets pass their own seeds or options, so
        that nothing is built for nothing."""
        if not (self.build_ahead and self._ahead_used):
            return
        gen = self.np_random
        if self._peeked is None or self._peeked[0] is not gen:
            self._peeked = (gen, [])
        seeds = self._peeked[1]
        while len(seeds) < self.AHEAD:
            seeds.append(int(gen.integers(0, 2**63)))
        self._core.prepare(seeds)

    def _start(
        self, seed: int, opts: dict[str, Any]
    ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """Starts the core's episode of an episode seed and parsed options (a subclass may
        choose the start differently, e.g. restricted to a task family)."""
        return self._core.reset(seed, **opts)

    def reset_to(
        self,
        floorplan: int,
        seed: int,
        task: dict[str, Any] | None = None,
        dialog: list[list[str]] | None = None,
    ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """Starts the episode of an explicit scene seed (e.g. a recorded game's)."""
        opts = _common.parse_options({"floorplan": floorplan, "task": task, "dialog": dialog})
        obs, info = self._core.reset(int(seed), **opts)
        self._started = True
        return obs, info

    def reset_instance(
        self,
        benchmark: str,
        instance: str,
        game: str | None = None,
        dialog: list[list[str]] | None = None,
        frames: bool = False,
    ) -> tuple[dict[str, np.ndarray], dict[str, Any], dict[str, Any]]:
        """Starts the episode of a benchmark instance (its JSON record; EDH also needs its
        game's record, whose history is replayed); returns ``(obs, info, history)``."""
        opts = _common.parse_options({"dialog": dialog})
        out = self._core.reset_instance(benchmark, instance, game, opts.get("dialog"), frames)
        self._started = True
        return out

    def replay(self, actions: Sequence[tuple[int, float, float]]) -> list[dict[str, Any]]:
        """Steps recorded ``(action, x, y)`` triples without observations."""
        self._check_running()
        return self._core.replay([(int(a), float(x), float(y)) for a, x, y in actions])

    def _check_running(self) -> None:
        if not self._started:
            raise EpisodeFinishedError("call reset() before step()")
        if self._core.ended:
            raise EpisodeFinishedError(
                "the episode is over (terminated or truncated); call reset() before step()"
            )

    def step(
        self, action: dict[str, Any]
    ) -> tuple[dict[str, np.ndarray], float, bool, bool, dict[str, Any]]:
        """Takes one action ``{"action": id, "point": (x, y)}``."""
        # The core takes the plain shape the action space samples in one call (and
        # returns None for anything else, which is parsed and checked here).
        out = self._core.step_dict(action)
        if out is None:
            a, x, y = _common.parse_action(action)
            self._check_running()
            out = self._core.step(a, x, y)
        return out

    def step_flat(
        self, action: int
    ) -> tuple[dict[str, np.ndarray], float, bool, bool, dict[str, Any]]:
        """Takes one flat action (see :class:`hearth.wrappers.FlatActions`)."""
        self._check_running()
        return self._core.step_flat(action)

    def render(self) -> np.ndarray | str | None:
        """The egocentric view (optionally beside the top-down map), or a text description."""
        if self.render_mode is None or not self._started:
            return None
        if self.render_mode == "ansi":
            return self._core.describe()
        ego = self._core.render_rgb(self.config.width, self.config.height)
        if not self.render_top_down:
            return ego
        top = _common.upscale_to(self._core.top_down(40.0), ego.shape[0])
        return np.concatenate([ego, top], axis=1)

    def close(self) -> None:
        """Gives up the starts queued to be built ahead (the core and its thread are
        freed with the env)."""
        core = getattr(self, "_core", None)
        if core is not None:
            core.prepare([])

    def __getstate__(self) -> dict[str, Any]:
        d = self.__dict__.copy()
        core = d.pop("_core")
        d["_core_state"] = core.get_state() if self._started else None
        return d

    def __setstate__(self, d: dict[str, Any]) -> None:
        state = d.pop("_core_state")
        self.__dict__.update(d)
        self._core = EnvCore(self.config)
        if state is not None:
            self._core.set_state(state)
