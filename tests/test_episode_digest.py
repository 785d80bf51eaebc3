"""Episodes do not change when resets, steps or the vector env get faster: digests of
every byte the envs hand out (observations, rewards, flags, info with the dialog) over
seeded episodes, and of games the generator writes (the expert's every action and the
dialog), recorded before the speed work, must stay the same."""

from __future__ import annotations

import hashlib
import json
from typing import Any

import gymnasium as gym
import numpy as np
import pytest

import hearth  # noqa: F401  (registers the envs)

#: Seeds 18 and 43 start where the first drawn task is unsolvable (the next one is played).
SEEDS = (0, 1, 18, 43, 56, 116)
KW = {"width": 48, "height": 40, "observations": ["rgb", "depth", "instance", "semantic", "pose"]}


def _feed(h: Any, obs: dict[str, np.ndarray], info: dict[str, Any], *rest: Any) -> None:
    for k in sorted(obs):
        h.update(k.encode() + np.ascontiguousarray(obs[k]).tobytes())
    h.update(json.dumps(info, sort_keys=True, default=repr).encode())
    h.update(repr(rest).encode())


def single_digest(steps: int = 12) -> str:
    """sha256 of reset and step outputs of Household-v0 over SEEDS (random actions)."""
    h = hashlib.sha256()
    env = gym.make("hearth/Household-v0", **KW)
    for seed in SEEDS:
        obs, info = env.reset(seed=seed)
        _feed(h, obs, info)
        rng = np.random.default_rng(seed)
        for _ in range(steps):
            a = {"action": int(rng.integers(1, 17)), "point": rng.random(2).astype(np.float32)}
            obs, r, term, trunc, info = env.step(a)
            _feed(h, obs, info, r, term, trunc)
            if term or trunc:
                obs, info = env.reset()
                _feed(h, obs, info)
    return h.hexdigest()


def vector_digest(threads: int, steps: int = 25) -> str:
    """sha256 of a 3-env native vector env's outputs, with each env's full info after."""
    h = hashlib.sha256()
    venv = gym.make_vec("hearth/Household-v0", num_envs=3, threads=threads, max_steps=8, **KW)
    obs, info = venv.reset(seed=5)
    _feed(h, obs, info)
    rng = np.random.default_rng(5)
    for _ in range(steps):
        acts = {
            "action": rng.integers(1, 17, size=3),
            "point": rng.random((3, 2)).astype(np.float32),
        }
        obs, r, term, trunc, info = venv.step(acts)
        _feed(h, obs, info, r.tolist(), term.tolist(), trunc.tolist())
        for i in range(3):
            h.update(json.dumps(venv.env_info(i), sort_keys=True, default=repr).encode())
    return h.hexdigest()


#: Recorded with the code before resets were made cheap.
SINGLE = "f4f4aca40abbbe2eed03a4b04f29eaa900483ac411cd69f4480f715c194b9c89"
VECTOR = "d8c3c0e62bcfc9f0ec88483792aef8e6055985a82e196c22658e53bb6a3536f4"


def test_single_env_episodes_are_byte_identical_to_the_recorded_ones() -> None:
    assert single_digest() == SINGLE


@pytest.mark.parametrize("threads", [1, 2])
def test_vector_env_episodes_are_byte_identical_to_the_recorded_ones(threads: int) -> None:
    assert vector_digest(threads) == VECTOR


#: sha256 of the first 40 valid_unseen games of the default dataset (seed 0, human
#: expert) as the generator wrote them before the expert's views got cheaper.
GAMES = "f7a45ad1a73aa6a73d32aefa52f4480e4736a1f49349ab37d3eda379c5190e60"


def test_generated_games_are_byte_identical_to_the_recorded_ones() -> None:
    from hearth import _core

    slots = _core.generate_slots("valid_unseen", 0, 0, 40, None, "human", 1)
    games = [s["game"] for s in slots if s.get("game")]
    assert len(games) == 40
    assert hashlib.sha256("\n".join(games).encode()).hexdigest() == GAMES
