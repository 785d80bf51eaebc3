"""EDH-v0, TfD-v0 and the TATC PettingZoo envs over the small generated dataset."""

from __future__ import annotations

import pickle
import warnings

import gymnasium as gym
import numpy as np
import pytest
from pettingzoo.test import api_test, parallel_api_test, render_test

import hearth
import hearth.tatc
from hearth import data


def _act(a: data.Action) -> dict:
    return {"action": a.action, "point": np.array([a.x, a.y], dtype=np.float32)}


def _split() -> data.SplitData:
    return data.load("valid_seen")


def test_tfd_replaying_the_recorded_game_succeeds_with_full_weight() -> None:
    split = _split()
    inst = split.instances("tfd")[1]
    game = next(g for g in split.games() if g.id == inst.game)
    env = gym.make("hearth/TfD-v0", split="valid_seen", width=48, height=48)
    _obs, info = env.reset(seed=0, options={"instance": inst.id})
    assert info["instance"] == inst.id and info["benchmark"] == "tfd"
    assert info["dialog"] == [[u.speaker, u.text] for u in inst.dialog]
    assert info["ref_len"] == len(game.actions) and info["steps"] == 0
    steps = 0
    for a in game.actions:
        _obs, _reward, terminated, truncated, info = env.step(_act(a))
        steps += 1
        if terminated:
            break
    assert terminated and not truncated and steps == len(game.actions)
    m = info["metrics"]
    assert m["success"] and m["gc"] == 1.0 and m["weight"] == 1.0
    assert m["path_len"] == m["ref_len"] == len(game.actions)


def test_edh_starts_where_the_history_ends_and_the_reference_segment_solves_it() -> None:
    split = _split()
    inst = next(i for i in split.instances("edh") if i.start > 0)
    game = next(g for g in split.games() if g.id == inst.game)
    env = gym.make("hearth/EDH-v0", split="valid_seen", width=48, height=48, history_frames=True)
    obs, info = env.reset(options={"instance": inst.id})
    hist = info["history"]
    assert len(hist["actions"]) == len(hist["frames"]) == inst.start
    assert [a[0] for a in hist["actions"]] == [a.action for a in game.actions[: inst.start]]
    assert hist["subgoals"] == [[s.verb, s.object] for s in inst.history_subgoals]
    assert info["steps"] == 0 and info["goal_satisfied"] == inst.expected_init[0]
    assert info["dialog"] == [[u.speaker, u.text] for u in inst.dialog]
    # The first observation is the recorded game's view after its history.
    sim = hearth.Sim(game.floorplan, game.seed)
    for a in game.actions[: inst.start]:
        sim.step(a.action, a.x, a.y)
    assert np.array_equal(obs["rgb"], sim.render(48, 48)["rgb"])
    total = 0.0
    for a in game.actions[inst.start : inst.end]:
        obs, reward, terminated, _truncated, info = env.step(_act(a))
        total += reward
        if terminated:
            break
    assert terminated and info["success"]
    assert abs(total - 1.0) < 1e-9
    m = info["metrics"]
    assert m["success"] and m["weight"] == 1.0 and m["path_len"] == inst.ref_len


def test_edh_stop_at_once_fails_and_options_are_checked() -> None:
    env = gym.make("hearth/EDH-v0", split="valid_seen", width=32, height=32)
    _obs, info = env.reset(seed=3)
    *_, terminated, _truncated, info = env.step({"action": 0, "point": np.zeros(2, np.float32)})
    assert terminated and not info["metrics"]["success"] and info["metrics"]["gc"] == 0.0
    assert info["metrics"]["path_len"] == 1, "the Stop is an action of the path"
    with pytest.raises(hearth.InvalidOptionError, match="unknown instance"):
        env.reset(options={"instance": "nope"})
    with pytest.raises(hearth.InvalidOptionError, match="allowed are"):
        env.reset(options={"floorplan": 1})
    with pytest.raises(hearth.InvalidOptionError, match="speaker"):
        env.reset(options={"dialog": [["Robot", "hi"]]})
    _, info = env.reset(options={"dialog": [["Commander", "make coffee"]]})
    assert info["dialog"] == [["Commander", "make coffee"]]
    with pytest.raises(hearth.UnknownSplitError):
        gym.make("hearth/EDH-v0", split="dev")


def test_benchmark_envs_are_seeded_and_pickle_mid_episode() -> None:
    acts = [{"action": int(a), "point": np.array([0.5, 0.6], np.float32)} for a in (4, 1, 9, 3)]
    for env_id in ("hearth/EDH-v0", "hearth/TfD-v0"):
        a = gym.make(env_id, split="valid_seen", width=32, height=32).unwrapped
        b = gym.make(env_id, split="valid_seen", width=32, height=32).unwrapped
        oa, ia = a.reset(seed=5)
        ob, ib = b.reset(seed=5)
        assert ia["instance"] == ib["instance"] and np.array_equal(oa["rgb"], ob["rgb"])
        a.step(acts[0])
        c = pickle.loads(pickle.dumps(a))
        for x in acts[1:]:
            ra, rc = a.step(x), c.step(x)
            assert np.array_equal(ra[0]["rgb"], rc[0]["rgb"]) and ra[1:4] == rc[1:4]
            assert ra[4]["instance"] == rc[4]["instance"]


def _tatc(**kw) -> hearth.tatc.TatcParallelEnv:
    return hearth.tatc.parallel_env(split="valid_seen", width=32, height=32, **kw)


def test_tatc_passes_the_pettingzoo_api_and_render_tests() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the tests' arbitrary reset options are warned about
        parallel_api_test(_tatc(), num_cycles=40)
        api_test(hearth.tatc.env(split="valid_seen", width=32, height=32), num_cycles=40)
        render_test(
            lambda render_mode=None: hearth.tatc.env(
                split="valid_seen",
                width=32,
                height=32,
                # "human" is only used to read the metadata; there is no display.
                render_mode=None if render_mode == "human" else render_mode,
            )
        )


def _play_tatc(seed: int, n: int) -> list:
    env = _tatc()
    out = [env.reset(seed=seed)]
    for agent, space in ((a, env.action_space(a)) for a in env.possible_agents):
        space.seed(seed + len(agent))
    for _ in range(n):
        if not env.agents:
            out.append(env.reset())
            continue
        acts = {a: env.action_space(a).sample() for a in env.agents}
        out.append((acts, *env.step(acts)))
    return out


def _same(a: object, b: object) -> bool:
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, np.ndarray):
        return np.array_equal(a, b)
    return a == b


def test_tatc_two_envs_with_one_seed_agree_for_200_cycles() -> None:
    a, b = _play_tatc(9, 200), _play_tatc(9, 200)
    assert len(a) == 201 and _same(a, b)
    assert not _same(a, _play_tatc(10, 200))


def test_tatc_utterances_oracle_calls_and_information_levels() -> None:
    split = _split()
    inst = split.instances("tatc")[0]
    idle = {"action": hearth.tatc.SAY, "point": np.zeros(2, np.float32), "text": ""}
    for level in hearth.tatc.COMMANDER_INFO:
        env = _tatc(commander_info=level)
        _obs, infos = env.reset(options={"instance": inst.id})
        assert infos["commander"]["task_description"] == inst.task.description
        assert "task_description" not in infos["follower"]
        say = {"kind": 1, "object_id": 0, "text": "grab the mug please"}
        *_, infos = env.step({"commander": say, "follower": idle})
        assert infos["follower"]["heard"] == ["grab the mug please"]
        assert infos["commander"]["dialog"] == [["Commander", "grab the mug please"]]
        check = {"kind": 2, "object_id": 0, "text": ""}
        fol = {"action": hearth.tatc.SAY, "point": np.zeros(2, np.float32), "text": "where?"}
        _, _, _, _, infos = env.step({"commander": check, "follower": fol})
        assert infos["commander"]["heard"] == ["where?"]
        oracle = infos["commander"]["oracle"]
        assert oracle["call"] == "progress_check" and oracle["result"]["success"] is False
        step = next(s for g in oracle["result"]["subgoals"] for s in g["steps"] if not s["done"])
        ask = {"kind": 4, "object_id": 0, "text": step["object_type"] or "Mug"}
        _, _, _, _, infos = env.step({"commander": ask, "follower": idle})
        found = infos["commander"]["oracle"]["result"]
        if level == "no_location":
            assert set(found) == {"object_type"}
        else:
            assert "pose" in found and "map_px" in found
            assert (found["hotspots"] == []) if level == "no_segmentation" else True
    # Thirty failed commander calls end the episode for both agents.
    env = _tatc()
    env.reset(options={"instance": inst.id})
    bad = {"kind": 3, "object_id": 1023, "text": ""}
    for _k in range(30):
        _, _, term, _trunc, infos = env.step({"commander": bad, "follower": idle})
    assert term == {"commander": True, "follower": True} and env.agents == []
    assert infos["commander"]["metrics"]["commander_failures"] == 30
    # The follower's Stop ends it too, with the TATC metrics.
    env.reset(options={"instance": inst.id})
    stop = {"action": 0, "point": np.zeros(2, np.float32), "text": ""}
    _, _, term, _, infos = env.step({"commander": {"kind": 0}, "follower": stop})
    assert term["follower"] and infos["follower"]["metrics"]["success"] is False
    assert infos["follower"]["metrics"]["gc"] == 0.0
    with pytest.raises(hearth.EpisodeFinishedError):
        env.step({"commander": {"kind": 0}, "follower": stop})
    with pytest.raises(hearth.InvalidOptionError, match="commander_info"):
        _tatc(commander_info="omniscient")
