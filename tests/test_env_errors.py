"""Bad actions and options in the Gymnasium envs raise HearthError subclasses with clear
messages, and change nothing."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import hearth
from hearth.envs import HouseholdEnv, PickupEnv


@pytest.fixture(scope="module")
def env() -> HouseholdEnv:
    e = HouseholdEnv(width=32, height=32, generate_dialog=False)
    e.reset(seed=0)
    return e


def test_option_errors_form_a_tree() -> None:
    assert issubclass(hearth.InvalidTaskError, hearth.InvalidOptionError)
    assert issubclass(hearth.InvalidOptionError, hearth.HearthError)
    assert issubclass(hearth.InvalidOptionError, ValueError)


P = np.array([0.5, 0.5], np.float32)


@pytest.mark.parametrize(
    ("action", "error", "words"),
    [
        (3, hearth.InvalidActionError, "must be a dict"),
        ({"action": 3}, hearth.InvalidActionError, "lacks ['point']"),
        ({"point": P}, hearth.InvalidActionError, "lacks ['action']"),
        ({"action": 3, "point": P, "x": 1}, hearth.InvalidActionError, "unknown action keys"),
        ({"action": 17, "point": P}, hearth.InvalidActionError, "0-16"),
        ({"action": -1, "point": P}, hearth.InvalidActionError, "0-16"),
        ({"action": 2.0, "point": P}, hearth.InvalidActionError, "integer"),
        ({"action": True, "point": P}, hearth.InvalidActionError, "integer"),
        ({"action": "Forward", "point": P}, hearth.InvalidActionError, "integer"),
        ({"action": 9, "point": [math.nan, 0.5]}, hearth.InvalidPointError, "[0, 1]"),
        ({"action": 9, "point": [0.5, 1.5]}, hearth.InvalidPointError, "[0, 1]"),
        ({"action": 9, "point": [-0.1, 0.5]}, hearth.InvalidPointError, "[0, 1]"),
        ({"action": 9, "point": [0.5]}, hearth.InvalidPointError, "shape (2,)"),
        ({"action": 9, "point": "middle"}, hearth.InvalidPointError, "two numbers"),
        # The shape the action space samples, which the core reads in one call.
        ({"action": np.int64(17), "point": P}, hearth.InvalidActionError, "0-16"),
        (
            {"action": 9, "point": np.array([0.5, 1.5], np.float32)},
            hearth.InvalidPointError,
            "[0, 1]",
        ),
        ({"action": 9, "point": np.array([math.nan, 0.5])}, hearth.InvalidPointError, "[0, 1]"),
    ],
)
def test_bad_actions(env: HouseholdEnv, action: object, error: type, words: str) -> None:
    before = env.core.get_state()
    with pytest.raises(error) as e:
        env.step(action)  # type: ignore[arg-type]
    assert words in str(e.value)
    assert env.core.get_state() == before


@pytest.mark.parametrize(
    ("options", "error", "words"),
    [
        ({"floorplan": 31}, hearth.UnknownFloorplanError, "1-30"),
        ({"floorplan": -5}, hearth.UnknownFloorplanError, "unknown floorplan"),
        ({"floorplan": "kitchen"}, hearth.UnknownFloorplanError, "integer id"),
        ({"task": {"family": "Make Tea"}}, hearth.InvalidTaskError, '"Water Plant"'),
        ({"task": {"family": "Boil X", "params": []}}, hearth.InvalidTaskError, "takes 1"),
        (
            {"task": {"family": "N Slices Of X In Y", "params": ["2", "Sofa", "on", "Plate"]}},
            hearth.InvalidTaskError,
            "Sofa",
        ),
        ({"task": "Coffee"}, hearth.InvalidTaskError, "must be a dict"),
        ({"task": {"family": "Coffee", "params": "x"}}, hearth.InvalidTaskError, "list"),
        ({"task": {"family": "Coffee", "n": 2}}, hearth.InvalidTaskError, "unknown task keys"),
        ({"dialog": "hello"}, hearth.InvalidOptionError, "[speaker, text]"),
        ({"dialog": [["Robot", "hi"]]}, hearth.InvalidOptionError, "unknown speaker"),
        ({"dialog": [["Commander"]]}, hearth.InvalidOptionError, "pair"),
        ({"dialog": [["Commander", 3]]}, hearth.InvalidOptionError, "string"),
        ({"level": 3}, hearth.InvalidOptionError, "allowed are"),
        ([1, 2], hearth.InvalidOptionError, "must be a dict"),
    ],
)
def test_bad_options(env: HouseholdEnv, options: object, error: type, words: str) -> None:
    with pytest.raises(error) as e:
        env.reset(seed=1, options=options)  # type: ignore[arg-type]
    assert words in str(e.value), str(e.value)


def test_infeasible_or_done_tasks_are_refused() -> None:
    env = HouseholdEnv(width=32, height=32, generate_dialog=False)
    # No coffee machine in a bathroom.
    with pytest.raises(hearth.InvalidTaskError):
        env.reset(seed=0, options={"floorplan": 401, "task": {"family": "Coffee"}})
    with pytest.raises(hearth.InvalidOptionError, match="takes no task"):
        PickupEnv().reset(seed=0, options={"task": {"family": "Coffee"}})


def test_bad_constructor_arguments() -> None:
    with pytest.raises(hearth.InvalidOptionError, match="unknown observation"):
        HouseholdEnv(observations=["rgb", "normals"])
    with pytest.raises(hearth.InvalidResolutionError):
        HouseholdEnv(width=0)
    with pytest.raises(hearth.InvalidOptionError, match="render_mode"):
        HouseholdEnv(render_mode="human")
    with pytest.raises(hearth.UnknownFloorplanError):
        HouseholdEnv(floorplans=[1, 99])
    with pytest.raises(hearth.InvalidOptionError, match="max_steps"):
        HouseholdEnv(max_steps=5000)


def test_step_before_reset_and_after_the_end() -> None:
    env = gym.make("hearth/Pickup-v0", width=36, height=36)
    with pytest.raises(gym.error.ResetNeeded):
        env.step({"action": 1, "point": P})  # OrderEnforcing
    raw = PickupEnv(width=36, height=36)
    with pytest.raises(hearth.EpisodeFinishedError, match="reset"):
        raw.step({"action": 1, "point": P})
    raw.reset(seed=0)
    _, _, terminated, _, _ = raw.step({"action": 0, "point": P})
    assert terminated
    with pytest.raises(hearth.EpisodeFinishedError, match="over"):
        raw.step({"action": 1, "point": P})
    with pytest.raises(hearth.EpisodeFinishedError, match="over"):
        raw.step({"action": 1, "point": [0.5, 0.5]})  # the parsed path says the same
    raw.reset()
    raw.step({"action": 3, "point": P})  # usable again


def test_every_action_shape_steps_alike() -> None:
    """The sampled shape (read by the core in one call) and the shapes parsed in Python
    (lists, tuples, other integer and float types) take the same steps."""
    rng = np.random.default_rng(3)
    ids = rng.integers(0, 17, 60)
    points = rng.random((60, 2))
    shapes = [
        lambda a, p: {"action": np.int64(a), "point": p.astype(np.float32)},
        lambda a, p: {"action": int(a), "point": p},
        lambda a, p: {"action": np.int32(a), "point": [float(v) for v in p.astype(np.float32)]},
        lambda a, p: {"point": tuple(p.astype(np.float32).tolist()), "action": a},
    ]
    runs = []
    for shape in shapes:
        env = HouseholdEnv(width=32, height=32, generate_dialog=False, build_ahead=False)
        env.reset(seed=5)
        steps = []
        for a, p in zip(ids, points, strict=True):
            obs, r, term, trunc, info = env.step(shape(a, p))
            steps.append((obs["rgb"].tobytes(), r, term, trunc, info["action"], info["target"]))
            if term or trunc:
                env.reset()
        runs.append(steps)
    assert all(r == runs[0] for r in runs[1:])
    assert len({s[4] for s in runs[0]}) > 5
    assert len({s[5] for s in runs[0]}) > 5  # the points pick different targets
