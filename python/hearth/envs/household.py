"""``hearth/Household-v0`` and the ``hearth/Pickup-v0`` curriculum env."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, ClassVar

import numpy as np

from hearth.envs import _family
from hearth.envs.base import HearthEnv


class HouseholdEnv(HearthEnv):
    """A TEACh task in a generated home, with the commander/follower dialog of an expert run.

    ## Description

    Each reset builds a home (one of 120 floorplans: 1-30 kitchens, 201-230 living rooms,
    301-330 bedrooms, 401-430 bathrooms; the seed places the small objects) and a task of
    one of TEACh's 12 families ("Water Plant", "Coffee", ..., "Breakfast"). The reset solves
    the task with the shortest-path expert (``hearth-env``'s ``plan_task``) and hands out
    only tasks it completes, and the commander/follower dialog is written from that
    solution by the generator of the datasets' games; the agent plays the follower and
    sees only its egocentric camera.

    ## Action Space

    ``Dict({"action": Discrete(17), "point": Box(0, 1, (2,), float32)})``: the action id
    (0 Stop, 1 Forward, 2 Backward, 3 Turn Left, 4 Turn Right, 5 Look Up, 6 Look Down,
    7 Pan Left, 8 Pan Right, 9 Pickup, 10 Place, 11 Open, 12 Close, 13 ToggleOn,
    14 ToggleOff, 15 Slice, 16 Pour) and an image point (x, y) = (column / width,
    row / height), used by the 8 interactions to pick their target as TEACh does.
    ``hearth.wrappers.FlatActions`` gives learners a flat ``Discrete`` view with masks.

    ## Observation Space

    A ``Dict`` of the arrays named by ``observations`` (default ``("rgb",)``):
    ``rgb`` uint8 (H, W, 3); ``depth`` float32 (H, W) metres, clamped to 20 (nothing in
    view is 20); ``instance`` int32 (H, W) object id + 1, 0 = nothing; ``semantic`` int32
    (H, W) object type id + 1 (see ``hearth.object_types()``), 0 = nothing; ``pose``
    float32 (5,) = x, z metres, heading and pitch in degrees, holding (0/1).
    Text (task, dialog) travels in ``info``; ``hearth.wrappers.DialogTokens`` puts the
    dialog into the observation as token ids.

    ## Rewards

    The increase of TEACh's goal-condition progress ``1 - (F_tot - F_sat) / (I_tot - I_sat)``
    (I at the reset, F now): the rewards of an episode sum to its GC, exactly 1 at success.
    Undoing progress gives negative reward.

    ## Starting State

    The home's start pose (camera pitched 30 degrees down, hand empty). Reset options:
    ``floorplan`` (id), ``task`` (``{"family": ..., "params": [...]}`` in TEACh's names and
    parameter order), ``dialog`` (``[[speaker, text], ...]`` with speakers "Commander" and
    "Follower", replacing the generated one). With no task, a family feasible in the scene
    is sampled from the seed; with a task but no floorplan, a floorplan where the task is
    feasible is drawn from the seed. A task with a family and no ``params`` (or an env
    made with ``family=``) gets parameters feasible in the scene, drawn from the seed
    (see ``hearth.envs._family``: the core's own default choice restricted to the
    family). A task given with its floorplan is played even when the expert cannot solve
    it; its dialog is then the task statement alone (``info["dialog_generated"]`` is
    False). Since living rooms, bedrooms and bathrooms support few families besides the
    Put All ones, about three quarters of the tasks drawn with no options are "Put All X
    On Y" or "Put All X In One Y" (752 of 1,000 seeded resets); ``family=`` or a ``task``
    option chooses the mix.

    ## Episode End

    Terminated: the task is done (every goal condition holds), the agent chose Stop, or 30
    actions failed. Truncated: ``max_steps`` steps (default 1000, TEACh's limit). Stepping
    after the end raises ``hearth.EpisodeFinishedError``.

    ## Arguments

    ``render_mode`` ("rgb_array": the egocentric view, beside the top-down map when
    ``render_top_down=True``; "ansi": a text description), ``width``/``height`` (default
    300 x 300), ``observations``, ``max_steps``, ``floorplans`` (the pool sampled when a
    reset names no floorplan; default all 120), ``generate_dialog`` (False: the task
    statement is the whole dialog; the episode is otherwise the same, and costs the
    same), ``target_slots`` (the flat action view's visible-object slots, set by
    ``FlatActions``), ``family`` (restricts every reset to one of
    ``hearth.task_families()``; a reset asking for another family raises
    ``hearth.InvalidTaskError``), ``solvable_only`` (default True; False plays the first
    task drawn whether or not the expert can solve it, about 4 % of them it cannot, and
    without the dialog a reset then skips the solver and costs about a third),
    ``build_ahead`` (default True: after a plain reset the env draws the next four episode
    seeds of its stream and a background thread builds their starts while the episode
    runs, so that the next seedless plain reset takes its start ready-made; the episodes
    are the same either way, and nothing is built while resets pass their own seeds or
    options; False keeps the env on one thread).

    ``info`` carries: floorplan, seed, task_family, task_params, task_description, dialog,
    dialog_generated, steps, failures, goal_satisfied, goal_total, progress, success,
    action (-1 after a reset), action_success, failure (a code of ``hearth.failure_codes()``
    or None), failure_message, target (the object id acted on, -1 = none) and, with target
    slots on, ``visible`` (the slots: id, type, pixels, point).

    ## Version History

    * v0: initial version. Changed in place while hearth is 0.x: a reset hands out only
      tasks the expert solves, with the dialog or without it (before,
      ``generate_dialog=False`` skipped that check, so about 4 % of its tasks could not
      be done and differed from the dialog's; ``solvable_only=False`` keeps that draw),
      and the dialog is written from the shortest-path solution rather than a second,
      human-like run: the same texts for about 98.5 % of seeds.
    """

    _kind: ClassVar[str] = "household"
    _draws_params: ClassVar[bool] = True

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
        family: str | None = None,
        solvable_only: bool | None = None,
        build_ahead: bool = True,
    ) -> None:
        self.family = None if family is None else _family.check_family(family)
        super().__init__(
            render_mode=render_mode,
            width=width,
            height=height,
            observations=observations,
            max_steps=max_steps,
            floorplans=floorplans,
            generate_dialog=generate_dialog,
            render_top_down=render_top_down,
            target_slots=target_slots,
            solvable_only=solvable_only,
            build_ahead=build_ahead,
        )
        self._sampler: _family.FamilySampler | None = None

    def _start(
        self, seed: int, opts: dict[str, Any]
    ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        draw, opts = _family.family_request(opts, self.family)
        if draw is not None:
            if self._sampler is None:
                self._sampler = _family.FamilySampler(
                    self.config.floorplans, solvable_only=self.config.solvable_only
                )
            seed, floorplan, task = self._sampler.draw(draw, seed, opts.get("floorplan"))
            opts = {**opts, "floorplan": floorplan, "task": task}
        return self._core.reset(seed, **opts)

    def _plain(self, opts: dict[str, Any]) -> bool:
        return not opts and self.family is None

    def __getstate__(self) -> dict[str, Any]:
        d = super().__getstate__()
        d["_sampler"] = None  # rebuilt on demand (it holds a core)
        return d


class PickupEnv(HearthEnv):
    """Curriculum: pick up the object in front of you.

    ## Description

    A single-subgoal curriculum task. Each reset builds a home, chooses a visible pickupable
    object from the seed and walks the agent (shortest-path expert) to a pose from which it is
    in view and within reach; then the episode starts (counters at zero). The dialog is
    the one instruction "Pick up the <Type>.".

    ## Action Space

    As ``hearth/Household-v0``: ``Dict({"action": Discrete(17), "point": Box(0, 1, (2,)})``.

    ## Observation Space

    As ``hearth/Household-v0``, at 64 x 64 by default.

    ## Rewards

    1 when the agent holds an object (any pickupable), else 0.

    ## Starting State

    Facing the chosen object. Reset options: ``floorplan``, ``dialog`` (no ``task``).

    ## Episode End

    Terminated: holding an object, Stop, or 30 failures. Truncated: ``max_steps``
    (default 20).

    ## Arguments

    As ``hearth/Household-v0`` (``generate_dialog`` has no effect).

    ## Version History

    * v0: initial version.
    """

    _kind: ClassVar[str] = "pickup"
