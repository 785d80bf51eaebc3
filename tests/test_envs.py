"""The Gymnasium envs: checker, determinism, rewards, pickling, rendering, options."""

from __future__ import annotations

import pickle
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import hearth
from hearth.envs import HouseholdEnv, PickupEnv

HEARTH_IDS = [k for k in gym.registry if k.startswith("hearth/")]
KITCHEN_TASK = {"family": "N Slices Of X In Y", "params": ["1", "Tomato", "on", "Plate"]}


def test_envs_are_registered_on_import() -> None:
    assert "hearth/Household-v0" in HEARTH_IDS
    assert "hearth/Pickup-v0" in HEARTH_IDS


@pytest.mark.parametrize(
    "observations", [["rgb"], ["rgb", "depth", "instance", "semantic", "pose"]]
)
@pytest.mark.parametrize("env_id", HEARTH_IDS)
def test_gymnasium_check_env(env_id: str, observations: list[str]) -> None:
    env = gym.make(env_id, width=64, height=48, observations=observations)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # any checker warning fails the test
        check_env(env.unwrapped)
    env.close()


def _play(env: gym.Env, seed: int, actions: list[dict], options: dict | None = None) -> list:
    """Every (obs, reward, terminated, truncated, info) of an action sequence (resets on end)."""
    out = [env.reset(seed=seed, options=options)]
    for a in actions:
        step = env.step(a)
        out.append(step)
        if step[2] or step[3]:
            out.append(env.reset())
    return out


def _same(a: object, b: object) -> bool:
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, np.ndarray):
        return isinstance(b, np.ndarray) and a.dtype == b.dtype and np.array_equal(a, b)
    return type(a) is type(b) and a == b


def _random_actions(n: int, seed: int) -> list[dict]:
    rng = np.random.default_rng(seed)
    # No Stop, so episodes run long; interactions with random points are included.
    return [
        {"action": int(rng.integers(1, 17)), "point": rng.random(2).astype(np.float32)}
        for _ in range(n)
    ]


def test_two_envs_with_one_seed_agree_for_200_steps() -> None:
    kw = {
        "width": 48,
        "height": 48,
        "observations": ["rgb", "depth", "instance", "semantic", "pose"],
    }
    actions = _random_actions(200, 7)
    a = _play(gym.make("hearth/Household-v0", **kw), 11, actions)
    b = _play(gym.make("hearth/Household-v0", **kw), 11, actions)
    assert len(a) >= 201
    assert _same(a, b)
    c = _play(gym.make("hearth/Household-v0", **kw), 12, actions)
    assert not _same(a, c)


def test_observation_arrays_match_the_layout_and_are_fresh() -> None:
    keys = ["rgb", "depth", "instance", "semantic", "pose"]
    env = HouseholdEnv(width=40, height=30, observations=keys)
    obs, _ = env.reset(seed=0)
    assert sorted(obs) == sorted(keys)
    assert obs["rgb"].shape == (30, 40, 3) and obs["rgb"].dtype == np.uint8
    assert obs["depth"].shape == (30, 40) and obs["depth"].dtype == np.float32
    assert obs["instance"].dtype == np.int32 and obs["semantic"].dtype == np.int32
    assert obs["pose"].shape == (5,) and obs["pose"].dtype == np.float32
    assert obs in env.observation_space
    assert env.observation_space is env.observation_space
    # Semantic ids are the type ids + 1 of the instance pixels' objects.
    types = {o["id"] + 1: o["type_id"] + 1 for o in env.core.state()["objects"]}
    inst, sem = obs["instance"], obs["semantic"]
    for iid in np.unique(inst[inst > 0]).tolist():
        assert set(np.unique(sem[inst == iid]).tolist()) == {types[iid]}
    assert np.all(sem[inst == 0] == 0)
    obs2, *_ = env.step({"action": 3, "point": [0.5, 0.5]})
    for k in keys:
        assert not np.shares_memory(obs[k], obs2[k])


def test_rewards_sum_to_one_at_success_and_types_are_native() -> None:
    env = PickupEnv(width=36, height=36, target_slots=8)
    _obs, info = env.reset(seed=3)
    slot = next(i for i, v in enumerate(env.core.action_mask()[17:]) if v and i % 8 == 0)
    _, reward, terminated, truncated, info = env.step_flat(17 + slot)
    assert type(reward) is float and type(terminated) is bool and type(truncated) is bool
    assert info["action_success"], info
    assert (reward, terminated, truncated) == (1.0, True, False)
    assert info["success"] and info["goal_satisfied"] == info["goal_total"] == 1
    with pytest.raises(hearth.EpisodeFinishedError):
        env.step({"action": 1, "point": [0.5, 0.5]})


def test_household_task_option_and_progress() -> None:
    env = HouseholdEnv(width=32, height=32)
    _, info = env.reset(seed=0, options={"floorplan": 1, "task": KITCHEN_TASK})
    assert info["floorplan"] == 1
    assert (info["task_family"], info["task_params"]) == (
        KITCHEN_TASK["family"],
        KITCHEN_TASK["params"],
    )
    assert info["goal_satisfied"] < info["goal_total"] and info["progress"] == 0.0
    assert info["dialog_generated"] and info["dialog"][0][0] in ("Commander", "Follower")
    # Without a floorplan, one where the task is feasible (a kitchen) is drawn from the seed.
    _, info = env.reset(seed=5, options={"task": KITCHEN_TASK})
    assert hearth.room_type(info["floorplan"]) == "kitchen"
    dialog = [["Commander", "Slice a tomato."], ["Follower", "ok"]]
    _, info = env.reset(seed=5, options={"floorplan": 2, "dialog": dialog})
    assert info["dialog"] == dialog and not info["dialog_generated"]


def test_reset_without_seed_continues_the_rng_and_seed_is_reproducible() -> None:
    env = HouseholdEnv(width=32, height=32, generate_dialog=False)
    _, i1 = env.reset(seed=4)
    _, i2 = env.reset()
    _, j1 = env.reset(seed=4)
    _, j2 = env.reset()
    assert (i1["seed"], i2["seed"]) == (j1["seed"], j2["seed"])
    assert i1["seed"] != i2["seed"]


def _episode_texts(info: dict) -> tuple:
    return (
        info["seed"],
        info["floorplan"],
        info["task_family"],
        info["task_params"],
        info["dialog"],
    )


@pytest.mark.parametrize("env_id", ["hearth/Household-v0", "hearth/Pickup-v0"])
def test_starts_built_ahead_are_the_episodes_a_reset_makes(env_id: str) -> None:
    # A plain reset draws the next AHEAD episode seeds; a background thread builds
    # their starts, and the next seedless resets take them. The episodes, dialogs
    # included, are those of an env that builds nothing ahead.
    import time

    kw = {"width": 24, "height": 24, "floorplans": [1, 2, 201, 301]}
    ahead = gym.make(env_id, **kw)
    alone = gym.make(env_id, build_ahead=False, **kw)
    stop = {"action": 0, "point": np.array([0.5, 0.5], np.float32)}
    turn = {"action": 3, "point": np.array([0.5, 0.5], np.float32)}
    a, b = ahead.reset(seed=11), alone.reset(seed=11)
    assert alone.unwrapped.core.prepared() == []
    for k in range(6):
        prepared = ahead.unwrapped.core.prepared()
        assert len(prepared) == ahead.unwrapped.AHEAD and prepared == ahead.unwrapped._peeked[1]
        if k % 2:  # let the worker finish (it must not matter)
            deadline = time.monotonic() + 5.0
            while time.monotonic() < deadline and a[1]["seed"] in prepared:
                time.sleep(0.001)
        assert np.array_equal(a[0]["rgb"], b[0]["rgb"])
        assert _episode_texts(a[1]) == _episode_texts(b[1])
        for act in (turn, stop):
            sa, sb = ahead.step(act), alone.step(act)
            assert np.array_equal(sa[0]["rgb"], sb[0]["rgb"]) and sa[1:4] == sb[1:4]
        a, b = ahead.reset(), alone.reset()
        assert a[1]["seed"] == prepared[0]


def test_resets_with_their_own_seeds_or_options_build_nothing_ahead() -> None:
    env = HouseholdEnv(width=16, height=16, floorplans=[1, 201])
    env.reset(seed=1)
    assert len(env.core.prepared()) == env.AHEAD
    # A new seed wastes what was built for the old stream once, and then the env
    # builds nothing while resets keep passing seeds.
    _, i2 = env.reset(seed=2)
    assert env.core.prepared() == []
    env.reset(seed=3)
    assert env.core.prepared() == []
    # A seedless reset starts it again; options consume the stream but are built
    # where they are asked for.
    _, i4 = env.reset()
    assert len(env.core.prepared()) == env.AHEAD
    env.reset(options={"floorplan": 201})
    assert env.core.prepared() == env._peeked[1] and len(env._peeked[1]) == env.AHEAD - 1
    # The seed stream is the same as without building ahead.
    ref = HouseholdEnv(width=16, height=16, floorplans=[1, 201], build_ahead=False)
    ref.reset(seed=1)
    assert ref.reset(seed=2)[1]["seed"] == i2["seed"]
    ref.reset(seed=3)
    assert ref.reset()[1]["seed"] == i4["seed"]
    ref.reset(options={"floorplan": 201})
    assert ref.reset()[1]["seed"] == env.reset()[1]["seed"]
    # Closing gives up what is queued.
    assert len(env.core.prepared()) == env.AHEAD
    env.close()
    assert env.core.prepared() == []


def test_a_forked_child_plays_the_starts_its_parent_prepared() -> None:
    # The child has no copy of the parent's background thread: it builds the
    # start itself (no hang) and gets the same episode.
    import multiprocessing as mp

    env = HouseholdEnv(width=16, height=16, floorplans=[1, 201, 301])
    env.reset(seed=5)
    assert len(env.core.prepared()) == env.AHEAD
    ctx = mp.get_context("fork")
    q = ctx.Queue()

    def child() -> None:
        _, info = env.reset()
        q.put(_episode_texts(info))

    p = ctx.Process(target=child)
    p.start()
    got = q.get(timeout=60)
    p.join(timeout=60)
    assert p.exitcode == 0
    _, info = env.reset()
    assert got == _episode_texts(info)


@pytest.mark.parametrize("env_id", HEARTH_IDS)
def test_pickle_mid_episode_continues_identically(env_id: str) -> None:
    env = gym.make(env_id, width=40, height=40, observations=["rgb", "pose"])
    env.reset(seed=2)
    actions = _random_actions(40, 3)
    for a in actions[:10]:
        if any(env.step(a)[2:4]):
            env.reset()
    copy = pickle.loads(pickle.dumps(env))
    rest_a = [env.step(a) if not env.unwrapped.core.ended else env.reset() for a in actions[10:]]
    rest_b = [copy.step(a) if not copy.unwrapped.core.ended else copy.reset() for a in actions[10:]]
    assert _same(rest_a, rest_b)


def test_render_modes() -> None:
    env = HouseholdEnv(render_mode="rgb_array", width=50, height=40, render_top_down=True)
    env.reset(seed=0)
    img = env.render()
    assert img.dtype == np.uint8 and img.shape[0] == 40 and img.shape[1] > 50
    plain = HouseholdEnv(render_mode="rgb_array", width=50, height=40)
    plain.reset(seed=0)
    assert plain.render().shape == (40, 50, 3)
    text = HouseholdEnv(render_mode="ansi", width=32, height=32)
    text.reset(seed=0)
    s = text.render()
    assert isinstance(s, str) and "goal conditions" in s
    assert HouseholdEnv.metadata["render_fps"] > 0


def test_replay_and_reset_to_reproduce_a_trajectory() -> None:
    env = HouseholdEnv(width=32, height=32, observations=["rgb"])
    _, info = env.reset(seed=9)
    actions = [(3, 0.5, 0.5), (1, 0.5, 0.5), (9, 0.4, 0.7), (4, 0.5, 0.5)]
    for a, x, y in actions:
        env.step({"action": a, "point": [x, y]})
    want = env.core.state()
    other = HouseholdEnv(width=32, height=32, observations=["rgb"], generate_dialog=False)
    task = {"family": info["task_family"], "params": info["task_params"]}
    other.reset_to(info["floorplan"], info["seed"], task=task, dialog=info["dialog"])
    results = other.replay(actions)
    assert len(results) == 4
    assert other.core.state() == want
    assert other.core.info()["dialog"] == info["dialog"]


def test_replay_stops_at_the_end_of_the_episode() -> None:
    env = PickupEnv(width=36, height=36)
    env.reset(seed=0)
    results = env.replay([(3, 0.5, 0.5), (0, 0.5, 0.5), (1, 0.5, 0.5)])
    assert [r["action"] for r in results] == [3, 0]
    assert env.core.ended
    with pytest.raises(hearth.EpisodeFinishedError):
        env.step({"action": 1, "point": [0.5, 0.5]})


def test_rewards_sum_to_the_goal_progress() -> None:
    env = HouseholdEnv(width=32, height=32, generate_dialog=False)
    _, info = env.reset(seed=21, options={"floorplan": 3, "task": KITCHEN_TASK})
    total = 0.0
    for a in _random_actions(150, 2):
        _, reward, terminated, truncated, info = env.step(a)
        total += reward
        if terminated or truncated:
            break
    base = info["goal_total"] - info["goal_satisfied"]
    assert total == pytest.approx(info["progress"], abs=1e-12)
    assert info["progress"] <= 1.0 and (base == 0) == info["success"]


def test_fast_action_parsing_equals_the_checked_path() -> None:
    from hearth.envs import _common

    for action, point in [
        (3, np.array([0.25, 0.7], np.float32)),
        (np.int64(9), np.array([0.1, 1.0])),
    ]:
        fast = _common.parse_action({"action": action, "point": point})
        checked = _common.parse_action(
            {"point": list(point.astype(np.float64)), "action": int(action)}
        )
        assert fast == checked and type(fast[0]) is int and type(fast[1]) is float
    with pytest.raises(hearth.InvalidActionError):
        _common.parse_action({"action": True, "point": np.array([0.5, 0.5], np.float32)})
    with pytest.raises(hearth.InvalidPointError):
        _common.parse_action({"action": 3, "point": np.zeros(3, np.float32)})


def test_info_texts_follow_the_episode_and_lists_are_fresh() -> None:
    env = gym.make("hearth/Household-v0", observations=["pose"], generate_dialog=False)
    _, first = env.reset(seed=0, options={"task": {"family": "Coffee"}})
    step = env.step({"action": 3, "point": np.array([0.5, 0.5], np.float32)})[4]
    assert step["dialog"] == first["dialog"] and step["dialog"] is not first["dialog"]
    assert step["dialog"][0] is not first["dialog"][0]
    assert step["task_params"] is not first["task_params"]
    step["dialog"][0][1] = "edited"
    assert env.unwrapped.core.info()["dialog"] == first["dialog"]
    _, other = env.reset(seed=0, options={"task": {"family": "Water Plant"}})
    assert other["task_family"] == "Water Plant" and other["dialog"] != first["dialog"]
    _, mine = env.reset(seed=0, options={"dialog": [["Commander", "hello"]]})
    assert mine["dialog"] == [["Commander", "hello"]]
    clone = pickle.loads(pickle.dumps(env))
    assert clone.unwrapped.core.info()["dialog"] == [["Commander", "hello"]]
