"""Every bad input raises the right HearthError subclass, with a message naming what is allowed."""

from __future__ import annotations

import math

import pytest

import hearth
from hearth import _core

from .conftest import make_sim

ERRORS = [
    "UnknownFloorplanError",
    "InvalidActionError",
    "InvalidPointError",
    "InvalidResolutionError",
    "InvalidSnapshotError",
    "InvalidSeedError",
    "InvalidOptionError",
    "InvalidTaskError",
    "EpisodeFinishedError",
    "InternalError",
]


@pytest.mark.parametrize("name", ERRORS)
def test_every_error_derives_from_hearth_error(name: str) -> None:
    cls = getattr(hearth, name)
    assert issubclass(cls, hearth.HearthError)
    assert issubclass(cls, Exception)
    assert cls.__module__ == "hearth._core"
    assert cls is getattr(_core, name)
    assert cls.__doc__


def test_value_errors_are_value_errors() -> None:
    for cls in (
        hearth.UnknownFloorplanError,
        hearth.InvalidActionError,
        hearth.InvalidPointError,
        hearth.InvalidResolutionError,
        hearth.InvalidSeedError,
    ):
        assert issubclass(cls, ValueError), cls
    assert issubclass(hearth.InvalidPointError, hearth.InvalidActionError)
    assert issubclass(hearth.EpisodeFinishedError, RuntimeError)
    assert not issubclass(hearth.HearthError, ValueError)


@pytest.mark.parametrize("floorplan", [0, 31, 200, 231, 431, 1000, -1, 2**40])
def test_unknown_floorplan_lists_the_valid_ranges(floorplan: int) -> None:
    with pytest.raises(hearth.UnknownFloorplanError) as e:
        hearth.Sim(floorplan, 0)
    msg = str(e.value)
    assert f"unknown floorplan {floorplan}" in msg
    for valid in ("1-30", "201-230", "301-330", "401-430"):
        assert valid in msg


@pytest.mark.parametrize("floorplan", ["1", 1.0, None, True])
def test_floorplan_of_wrong_type(floorplan: object) -> None:
    with pytest.raises(hearth.UnknownFloorplanError, match="floorplan must be an integer"):
        hearth.Sim(floorplan, 0)  # type: ignore[arg-type]


@pytest.mark.parametrize("seed", [-1, 2**64, "0", 0.5])
def test_bad_seed(seed: object) -> None:
    with pytest.raises(hearth.InvalidSeedError, match="non-negative"):
        hearth.Sim(1, seed)  # type: ignore[arg-type]


def test_room_type() -> None:
    assert hearth.room_type(1) == "kitchen"
    assert hearth.room_type(230) == "living_room"
    assert hearth.room_type(301) == "bedroom"
    assert hearth.room_type(430) == "bathroom"
    with pytest.raises(hearth.UnknownFloorplanError, match="401-430"):
        hearth.room_type(100)
    with pytest.raises(hearth.UnknownFloorplanError):
        hearth.room_type(-3)


@pytest.mark.parametrize("action", [-1, 18, 255, 2**70])
def test_action_id_out_of_range(action: int) -> None:
    with pytest.raises(hearth.InvalidActionError) as e:
        hearth.Sim.decode_action(action)
    assert not isinstance(e.value, hearth.InvalidPointError)
    assert "0-16" in str(e.value) or "0..=17" in str(e.value)


@pytest.mark.parametrize("action", ["Pickup", 3.0, None, True, [1]])
def test_action_of_wrong_type(action: object) -> None:
    with pytest.raises(hearth.InvalidActionError, match=r"action must be an integer.*0\.\.=17"):
        hearth.Sim.decode_action(action)  # type: ignore[arg-type]


def test_numpy_integer_actions_are_accepted() -> None:
    import numpy as np

    assert hearth.Sim.decode_action(np.int64(9), np.float32(0.25), 0.75) == (9, 0.25, 0.75)
    assert hearth.Sim.decode_action(17) == (17, 0.5, 0.5)
    assert hearth.Sim.decode_action(0, 0, 1) == (0, 0.0, 1.0)


@pytest.mark.parametrize(
    "x,y", [(-0.01, 0.5), (0.5, 1.01), (math.nan, 0.5), (0.5, math.inf), (2, 0)]
)
def test_point_out_of_range(x: float, y: float) -> None:
    with pytest.raises(hearth.InvalidPointError, match=r"\[0, 1\]"):
        hearth.Sim.decode_action(9, x, y)


@pytest.mark.parametrize("x", ["0.5", None, True, object()])
def test_point_of_wrong_type(x: object) -> None:
    # None means "the default", so only non-None values are wrong.
    if x is None:
        assert hearth.Sim.decode_action(9, x, 0.5) == (9, 0.5, 0.5)
        return
    with pytest.raises(hearth.InvalidPointError, match=r"number in \[0, 1\]"):
        hearth.Sim.decode_action(9, x, 0.5)  # type: ignore[arg-type]


def test_failure_info() -> None:
    codes = hearth.failure_codes()
    assert len(codes) == len(set(codes))
    assert "blocked_move" in codes and "episode_over" in codes
    message, category = hearth.failure_info("too_far")
    assert "1.5 m" in message
    assert category == "too far to interact"
    with pytest.raises(KeyError, match="failure_codes"):
        hearth.failure_info("nope")


def test_catalog_and_actions() -> None:
    names = hearth.action_names()
    assert len(names) == 18
    assert names[0] == "Stop" and names[9] == "Pickup" and names[17] == "Text"
    assert hearth.NUM_ACTIONS == 17
    ids = hearth.floorplan_ids()
    assert len(ids) == 120 and ids[0] == 1 and ids[-1] == 430
    types = hearth.object_types()
    assert [t["id"] for t in types] == list(range(len(types)))
    apple = next(t for t in types if t["name"] == "Apple")
    assert "pickupable" in apple["affordances"] and "sliceable" in apple["affordances"]
    assert not apple["fixed"]


def test_bad_resolution(sim: hearth.Sim) -> None:
    for w, h in [(0, 300), (300, 0), (4097, 10), (-5, 5)]:
        with pytest.raises(hearth.InvalidResolutionError, match=r"1\.\.=4096"):
            sim.render(w, h)
    with pytest.raises(hearth.InvalidResolutionError, match="integer"):
        sim.render("300", 300)  # type: ignore[arg-type]
    with pytest.raises(hearth.InvalidResolutionError, match="px_per_metre"):
        sim.top_down(0.0)
    with pytest.raises(hearth.InvalidResolutionError):
        sim.top_down(1e6)


def test_step_validates_before_acting(sim: hearth.Sim) -> None:
    before = sim.state_bytes()
    with pytest.raises(hearth.InvalidActionError):
        sim.step(18)
    with pytest.raises(hearth.InvalidPointError):
        sim.step(9, 1.5, 0.5)
    assert sim.steps == 0 and sim.failures == 0
    assert sim.state_bytes() == before


def test_stepping_a_finished_episode() -> None:
    sim = make_sim(201, 3)
    result = sim.step(0)  # Stop
    assert result["success"] and result["done"] and sim.done
    with pytest.raises(hearth.EpisodeFinishedError, match="create a new Sim"):
        sim.step(1)
    assert sim.steps == 1


def test_failure_limit_ends_the_episode(sim: hearth.Sim) -> None:
    # Looking up from the start pitch eventually hits the pitch limit, which fails every time.
    for _ in range(hearth.MAX_FAILURES + 5):
        if sim.done:
            break
        sim.step(hearth.action_names().index("Look Up"))
    assert sim.done
    assert sim.failures == hearth.MAX_FAILURES
    with pytest.raises(hearth.EpisodeFinishedError):
        sim.step(3)


def test_restore_needs_a_snapshot(sim: hearth.Sim) -> None:
    for bad in (b"not a snapshot", None, sim):
        with pytest.raises(hearth.InvalidSnapshotError, match=r"Sim\.snapshot"):
            sim.restore(bad)  # type: ignore[arg-type]


def test_unimplemented_core_is_an_internal_error_not_an_abort() -> None:
    """A panic in the core reaches Python as InternalError (today: scene generation is todo)."""
    try:
        sim = hearth.Sim(1, 0)
    except hearth.InternalError as e:
        assert "internal error in scene generation" in str(e)
        assert "bug in hearth" in str(e)
        return
    # Once scenes exist, the same guard must not disturb a working call.
    assert sim.steps == 0
