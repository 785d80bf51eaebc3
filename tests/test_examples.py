"""``examples/``: the RLlib TATC wrapper keeps PettingZoo's contract; the script trains."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def _example(name: str) -> ModuleType:
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def rllib_tatc() -> ModuleType:
    """``examples/rllib_tatc.py`` as a module."""
    return _example("rllib_tatc")


# PettingZoo's parallel_api_test checks that reset takes options by passing
# {"options": 1}, which the TATC env rightly warns it ignores.
@pytest.mark.filterwarnings(r"ignore:ignoring unknown reset options \['options'\]")
def test_simple_tatc_keeps_the_parallel_api(rllib_tatc: ModuleType, dataset: Path) -> None:
    env = rllib_tatc.SimpleTatc(size=16, max_cycles=20, data=str(dataset))
    parallel_api_test(env, num_cycles=40)
    obs, _ = env.reset(seed=0)
    assert set(obs) == {"commander", "follower"}
    for agent, o in obs.items():
        assert o.shape == (3 * 16 * 16 + 3,) and o.dtype == np.float32
        assert env.observation_space(agent).contains(o)
    cycles = 0
    while env.agents:
        _, _, terms, truncs, infos = env.step({"commander": 1, "follower": 1})
        cycles += 1
    assert cycles <= 20 and (all(truncs.values()) or all(terms.values()))
    assert "metrics" in infos["follower"]


def test_the_commander_says_the_task_and_the_next_step(
    rllib_tatc: ModuleType, dataset: Path
) -> None:
    env = rllib_tatc.SimpleTatc(size=16, max_cycles=5, data=str(dataset))
    env.reset(seed=1)
    said = []
    for k in (3, 2, 1, 3):  # next step before any check (nothing), check, task, next step
        env.step({"commander": k, "follower": 2})
        said.append([u for s, u in env.env._dialog if s == "Commander"])
    assert said[0] == [] and len(said[2]) == 1 and len(said[3]) == 2
    assert said[2][0] == env.env._instance.task.description


def test_the_rllib_example_trains_a_few_steps(rllib_tatc: ModuleType, dataset: Path) -> Any:
    import ray.rllib  # noqa: F401  (make setup installs RLlib's dependencies)

    last = rllib_tatc.main(
        ["--iterations", "1", "--batch", "200", "--size", "16", "--data", str(dataset),
         "--env-runners", "0", "--interaction-bonus", "0.01"]
    )  # fmt: skip
    assert last["env_steps"] >= 200 and last["episodes"] >= 1
