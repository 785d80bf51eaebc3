"""``hearth.agents.Jarvis`` on the Gymnasium benchmark envs."""

from __future__ import annotations

import json
from pathlib import Path

import gymnasium as gym
import pytest

import hearth
from hearth import evaluation as evaluate
from hearth.agents import Jarvis


def _fnv(s: str) -> int:
    h = 0xCBF29CE484222325
    for b in s.encode():
        h = ((h ^ b) * 0x100000001B3) % 2**64
    return h


def _episode(env: gym.Env, agent: Jarvis, instance: str) -> tuple[dict, list[int]]:
    obs, info = env.reset(options={"instance": instance})
    agent.reset()
    actions, done = [], False
    while not done:
        a = agent.act(obs, info)
        actions.append(a["action"])
        obs, _, terminated, truncated, info = env.step(a)
        done = terminated or truncated
    return info, actions


def test_jarvis_needs_its_observations_and_the_dialog() -> None:
    assert Jarvis.required_observations == ("rgb", "depth", "semantic", "instance")
    env = gym.make("hearth/TfD-v0", split="valid_seen", width=32, height=32)
    obs, info = env.reset(seed=0)
    with pytest.raises(hearth.InvalidOptionError, match=r"observations=\['rgb', 'depth'"):
        Jarvis().act(obs, info)
    env = gym.make("hearth/TfD-v0", split="valid_seen", observations=Jarvis.required_observations)
    obs, info = env.reset(seed=0)
    with pytest.raises(hearth.InvalidOptionError, match="dialog"):
        Jarvis().act(obs, {})
    with pytest.raises(hearth.InvalidOptionError, match="frontier"):
        Jarvis(explorer="teleport")


def test_jarvis_from_python_matches_the_rust_evaluator(dataset: Path, tmp_path: Path) -> None:
    split = hearth.data.load("valid_seen", dataset)
    edh = split.instances("edh")[:6]
    env = gym.make("hearth/EDH-v0", split="valid_seen", observations=Jarvis.required_observations)
    evaluate.run("jarvis", "edh", "valid_seen", tmp_path, dataset=dataset, limit=6, progress=False)
    recs = [json.loads(x) for x in (tmp_path / "results.jsonl").read_text().splitlines()]
    solved = 0
    for inst, rec in zip(edh, recs, strict=True):
        info, actions = _episode(env, Jarvis(seed=_fnv(inst.id)), inst.id)
        m = info["metrics"]
        # The env ends at success; the evaluator waits for JARVIS's Stop, one more action
        # of the path.
        assert m["success"] == rec["success"], inst.id
        assert rec["path_len"] == m["path_len"] + m["success"], inst.id
        solved += m["success"]
        # Same seed, same actions.
        again = _episode(env, Jarvis(seed=_fnv(inst.id)), inst.id)[1]
        assert again == actions
    assert solved >= 1
