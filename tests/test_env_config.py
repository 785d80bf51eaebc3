"""One ``EnvConfig`` per env, validated by the core, and the core's TEACh metrics."""

from __future__ import annotations

import pickle

import gymnasium as gym
import numpy as np
import pytest

import hearth
from hearth import EnvConfig
from hearth.envs import HouseholdEnv, PickupEnv


def test_defaults_come_from_the_core_per_kind() -> None:
    h, p = EnvConfig("household"), EnvConfig("pickup")
    assert (h.width, h.height, h.max_steps, h.generate_dialog) == (300, 300, 1000, True)
    assert (p.width, p.height, p.max_steps, p.generate_dialog) == (64, 64, 20, False)
    assert h.observations == ["rgb"] and h.target_slots == 0 and h.flat_n == 17
    assert h.floorplans == hearth.floorplan_ids()
    # The Gymnasium envs hold exactly these.
    assert HouseholdEnv().config == h
    assert PickupEnv().config == p
    assert HouseholdEnv(width=40, target_slots=2).config == h.replace(width=40, target_slots=2)


def test_a_config_is_validated_once_and_says_what_is_allowed() -> None:
    with pytest.raises(hearth.InvalidResolutionError, match=r"1\.\.=4096"):
        EnvConfig(width=0)
    with pytest.raises(hearth.InvalidOptionError, match=r"1\.\.=1000"):
        EnvConfig(max_steps=1001)
    with pytest.raises(hearth.InvalidOptionError, match=r"0\.\.=64"):
        EnvConfig(target_slots=65)
    with pytest.raises(hearth.UnknownFloorplanError, match="401-430"):
        EnvConfig(floorplans=[1, 99])
    with pytest.raises(hearth.InvalidOptionError, match="must not be empty"):
        EnvConfig(floorplans=[])
    with pytest.raises(hearth.InvalidOptionError, match="unknown observation"):
        EnvConfig(observations=["lidar"])
    with pytest.raises(hearth.InvalidOptionError, match='"household", "pickup"'):
        EnvConfig("garden")
    with pytest.raises(hearth.InvalidOptionError, match="EnvConfig"):
        hearth.EnvCore({"width": 32})


def test_a_config_pickles_by_value_and_reads_back() -> None:
    c = EnvConfig(
        "pickup", width=24, height=16, observations=["pose", "depth"], floorplans=[1, 201]
    )
    back = pickle.loads(pickle.dumps(c))
    assert back == c and back is not c
    assert back.observations == ["depth", "pose"] and back.floorplans == [1, 201]
    assert "floorplans=[1, 201]" in repr(c) and "kind='pickup'" in repr(c)
    assert c.layout()["depth"][0] == [16, 24]
    assert c.replace(target_slots=3).flat_n == 17 + 8 * 3
    assert c.target_slots == 0, "replace makes a copy"
    loose = EnvConfig(solvable_only=False)
    assert EnvConfig().solvable_only and not loose.solvable_only
    assert pickle.loads(pickle.dumps(loose)) == loose and "solvable_only=False" in repr(loose)


def test_a_reset_hands_out_solvable_tasks_unless_told_otherwise() -> None:
    # Seed 3 first draws a task the expert cannot solve: by default the reset draws
    # on (the same episode with or without the dialog); with solvable_only=False it
    # plays that task, and its dialog is the task statement.
    kw = {"width": 16, "height": 16}
    task = lambda i: (i["floorplan"], i["task_family"], i["task_params"])  # noqa: E731
    _, talk = HouseholdEnv(**kw).reset(seed=3)
    _, quiet = HouseholdEnv(generate_dialog=False, **kw).reset(seed=3)
    _, loose = HouseholdEnv(solvable_only=False, **kw).reset(seed=3)
    _, loose_quiet = HouseholdEnv(solvable_only=False, generate_dialog=False, **kw).reset(seed=3)
    assert task(talk) == task(quiet) and talk["dialog_generated"] and len(talk["dialog"]) > 2
    assert task(loose) == task(loose_quiet) != task(talk)
    assert not loose["dialog_generated"]
    assert loose["dialog"] == [["Commander", loose["task_description"]]]


def test_vector_envs_take_the_same_config() -> None:
    venv = gym.make_vec("hearth/Pickup-v0", num_envs=2, width=20, height=20, threads=1)
    env = PickupEnv(width=20, height=20)
    assert venv.unwrapped.config == env.config
    obs, _ = venv.reset(seed=3)
    one, _ = env.reset(seed=3)
    assert np.array_equal(obs["rgb"][0], one["rgb"])
    with pytest.raises(hearth.InvalidOptionError, match="at least 1"):
        hearth.VecCore(0, env.config)


def test_benchmark_metrics_come_from_the_core_and_count_the_stop() -> None:
    split = hearth.data.load("valid_seen")
    inst = split.instances("tatc")[0]
    core = hearth.EnvCore(EnvConfig(width=16, height=16, generate_dialog=False))
    _obs, info, history = core.reset_instance("tatc", inst.raw)
    assert history == {"actions": [], "frames": []} and info["dialog"] == []
    m = core.metrics()
    assert (m["init_satisfied"], m["init_total"]) == tuple(inst.init_gc)
    assert (m["path_len"], m["ref_len"], m["success"]) == (0, inst.ref_len, False)
    core.step(3, 0.5, 0.5)
    core.step(0, 0.5, 0.5)
    m = core.metrics()
    assert m["path_len"] == 2 and core.ended
    assert m["weight"] == 1.0 and m["gc"] == 0.0
    with pytest.raises(hearth.InvalidOptionError, match="unknown benchmark"):
        core.reset_instance("alfred", inst.raw)
    edh = split.instances("edh")[0]
    with pytest.raises(hearth.DatasetError, match="is not given"):
        core.reset_instance("edh", edh.raw)
