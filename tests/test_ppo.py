"""Family-restricted Household envs, the shaping wrapper, the slot features and the PPO
training script (tiny budgets)."""

from __future__ import annotations

import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import hearth
from hearth.sb3 import HearthVecEnv
from hearth.train import ppo
from hearth.wrappers import SLOT_FIELDS, FlatActions, SlotFeatures, TaskShaping

FAST = {"width": 16, "height": 16, "observations": ["pose"], "generate_dialog": False}
TINY = [
    "--timesteps",
    "128",
    "--eval-every",
    "64",
    "--envs",
    "2",
    "--n-steps",
    "32",
    "--eval-episodes",
    "2",
    "--max-steps",
    "20",
]


@pytest.mark.parametrize("family", ["Water Plant", "Coffee", "Put All X On Y", "Sandwich"])
def test_family_kwarg_restricts_every_reset(family: str) -> None:
    env = gym.make("hearth/Household-v0", family=family, **FAST)
    params = set()
    for seed in range(6):
        _, info = env.reset(seed=seed)
        assert info["task_family"] == family
        assert len(info["task_params"]) == len(hearth.task_params(family))
        params.add(tuple(info["task_params"]))
    _, info = env.reset()  # unseeded resets too
    assert info["task_family"] == family
    if hearth.task_params(family) and family != "Sandwich":
        assert len(params) > 1  # the parameters vary with the seed


def test_family_only_task_option_draws_params() -> None:
    env = gym.make("hearth/Household-v0", **FAST)
    for seed in range(4):
        _, info = env.reset(seed=seed, options={"task": {"family": "Put All X On Y"}})
        assert info["task_family"] == "Put All X On Y"
        x, rel, y = info["task_params"]
        assert rel in ("on", "in") and x and y
    # Same seed, same start; and the start is what reset_to of its record gives.
    _, a = env.reset(seed=5, options={"task": {"family": "Put All X On Y"}})
    _, b = env.reset(seed=5, options={"task": {"family": "Put All X On Y"}})
    assert (a["floorplan"], a["seed"], a["task_params"]) == (
        b["floorplan"],
        b["seed"],
        b["task_params"],
    )
    task = {"family": "Put All X On Y", "params": a["task_params"]}
    _, c = env.unwrapped.reset_to(a["floorplan"], a["seed"], task=task)
    assert (c["goal_satisfied"], c["goal_total"]) == (a["goal_satisfied"], a["goal_total"])


def test_family_with_floorplan_option() -> None:
    env = gym.make("hearth/Household-v0", family="Put All X On Y", **FAST)
    for seed in range(3):
        _, info = env.reset(seed=seed, options={"floorplan": 301})
        assert (info["floorplan"], info["task_family"]) == (301, "Put All X On Y")


def test_unknown_family_names_the_allowed_ones() -> None:
    with pytest.raises(hearth.InvalidTaskError) as e:
        gym.make("hearth/Household-v0", family="Make Tea", **FAST)
    for f in hearth.task_families():
        assert f in str(e.value)
    with pytest.raises(hearth.InvalidTaskError, match="Water Plant"):
        gym.make_vec("hearth/Household-v0", num_envs=2, family="Make Tea", **FAST)
    env = gym.make("hearth/Household-v0", **FAST)
    with pytest.raises(hearth.InvalidTaskError, match="Water Plant"):
        env.reset(seed=0, options={"task": {"family": "Make Tea"}})


def test_reset_asking_for_another_family_is_refused() -> None:
    env = gym.make("hearth/Household-v0", family="Coffee", **FAST)
    with pytest.raises(hearth.InvalidTaskError, match="restricted to the family 'Coffee'"):
        env.reset(seed=0, options={"task": {"family": "Water Plant"}})
    _, info = env.reset(seed=0, options={"task": {"family": "Coffee"}})
    assert info["task_family"] == "Coffee"


@pytest.mark.parametrize("family", ["Coffee", "Put All X On Y"])
def test_vector_env_restricts_autoresets_and_matches_single_envs(family: str) -> None:
    venv = gym.make_vec("hearth/Household-v0", num_envs=3, family=family, max_steps=3, **FAST)
    _, info = venv.reset(seed=20)
    for i in range(3):
        _, single = gym.make("hearth/Household-v0", family=family, **FAST).reset(seed=20 + i)
        assert int(info["seed"][i]) == single["seed"]
        assert int(info["floorplan"][i]) == single["floorplan"]
    actions = {"action": np.full(3, 3), "point": np.full((3, 2), 0.5, np.float32)}
    for _ in range(10):  # NEXT_STEP autoresets
        venv.step(actions)
        assert all(venv.unwrapped.env_info(i)["task_family"] == family for i in range(3))
    sb3 = HearthVecEnv("hearth/Household-v0", num_envs=2, family=family, max_steps=3, **FAST)
    sb3.seed(0)
    sb3.reset()
    for _ in range(10):  # SAME_STEP autoresets
        sb3.step(np.array([3, 3]))
        assert all(sb3.venv.env_info(i)["task_family"] == family for i in range(2))


def _play(env: gym.Env, seed: int, actions: list[int]) -> list[tuple[float, dict]]:
    env.reset(seed=seed)
    out = []
    for a in actions:
        _, r, terminated, truncated, info = env.step(a)
        out.append((r, info))
        if terminated or truncated:
            break
    return out


def _shaping_env(**kw: float) -> gym.Env:
    base = FlatActions(gym.make("hearth/Household-v0", family="Put All X On Y", **FAST), k=8)
    return SlotFeatures(TaskShaping(base, **kw))


def _greedy(env: gym.Env, seed: int, steps: int) -> tuple[list[int], list[float], list[dict]]:
    """Picks up a task object whenever its Pickup is in the mask, else moves at random."""
    rng = np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed)
    features = env.get_wrapper_attr("slot_features")
    task_type = SLOT_FIELDS.index("task_type")
    actions, rewards, infos = [], [], []
    for _ in range(steps):
        masks = env.action_masks()
        slots = features(obs)
        pick = [s for s in range(len(slots)) if slots[s, task_type] and masks[17 + 8 * s]]
        a = 17 + 8 * pick[0] if pick else int(rng.choice(np.flatnonzero(masks[:9])))
        obs, r, terminated, truncated, info = env.step(a)
        actions.append(a)
        rewards.append(r)
        infos.append(info)
        if terminated or truncated:
            break
    return actions, rewards, infos


def test_shaping_adds_the_documented_bonuses() -> None:
    plain = ppo.make_env("Put All X On Y", max_steps=200)
    shaped = ppo.make_env("Put All X On Y", max_steps=200, shaping=True)
    actions, rewards, infos = _greedy(shaped, 3, 200)
    replay = _play(plain, 3, actions)
    assert len(replay) == len(actions)
    visible, pickup = 0.02, 0.05
    n_vis = n_pick = 0
    for (r_plain, info_plain), r, info in zip(replay, rewards, infos, strict=True):
        assert r_plain == pytest.approx(info["env_reward"])
        assert r == pytest.approx(r_plain + info["shaping"])
        assert info_plain["progress"] == info["progress"]
        picked = info["action"] == 9 and info["shaping"] >= pickup - 1e-9
        n_pick += int(picked)
        seen = (info["shaping"] - pickup * picked) / visible
        assert seen == pytest.approx(round(seen))  # whole bonuses only
        n_vis += round(seen)
    assert n_vis >= 1, "the trajectory should see a new task object"
    assert n_pick >= 1, "the greedy trajectory should pick up a task object"
    total = sum(i["shaping"] for i in infos)
    assert total == pytest.approx(visible * n_vis + pickup * n_pick)


def test_shaping_coefficients() -> None:
    actions = [3, 1, 4, 1, 1, 3, 5, 6, 1, 2] * 3
    plain = _play(_shaping_env(visible_bonus=0.0, pickup_bonus=0.0), 1, actions)
    base = _play(
        SlotFeatures(
            FlatActions(gym.make("hearth/Household-v0", family="Put All X On Y", **FAST), k=8)
        ),
        1,
        actions,
    )
    assert [r for r, _ in plain] == [r for r, _ in base]
    assert all(i["shaping"] == 0.0 for _, i in plain)
    penalised = _play(
        _shaping_env(visible_bonus=0.0, pickup_bonus=0.0, step_penalty=0.01), 1, actions
    )
    for (r, i), (r0, _) in zip(penalised, base, strict=True):
        assert r == pytest.approx(r0 - 0.01)
        assert i["shaping"] == pytest.approx(-0.01)
    with pytest.raises(hearth.InvalidOptionError, match="visible_bonus"):
        _shaping_env(visible_bonus=-1.0)
    with pytest.raises(hearth.InvalidOptionError, match="FlatActions"):
        TaskShaping(gym.make("hearth/Household-v0", **FAST))


def test_slot_features_and_learner_masks() -> None:
    env = ppo.make_env("Coffee", k=4, max_steps=50)
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    masks = env.action_masks()
    assert masks.shape == (17 + 8 * 4,)
    assert not masks[0] and not masks[9:17].any() and masks[1:9].all()
    full = SlotFeatures(
        FlatActions(gym.make("hearth/Household-v0", family="Coffee", **FAST), k=4),
        allow_stop=True,
        centre_actions=True,
    )
    full.reset(seed=0)
    assert full.action_masks()[:17].all()
    for _ in range(20):
        obs, *_ = env.step(int(np.flatnonzero(env.action_masks())[-1]))
        assert env.observation_space.contains(obs)


def _curve(path: Path) -> dict:
    return json.loads((path / "curve.json").read_text())


def test_training_script_end_to_end(tmp_path: Path) -> None:
    out = tmp_path / "run"
    assert ppo.main(["--family", "Put All X On Y", "--out", str(out), "--shaping", *TINY]) == 0
    report = _curve(out)
    assert report["family"] == "Put All X On Y"
    assert [row["timesteps"] for row in report["curve"]] == [0, 64, 128]
    for row in [*report["curve"], report["random"], report["jarvis"]]:
        assert 0.0 <= row["success_rate"] <= 1.0
        assert 0.0 <= row["mean_gc"] <= 1.0
        assert isinstance(row["mean_return"], float)
        assert len(row["episodes"]) == 2
    # Every policy played the same episodes.
    specs = [(e["floorplan"], e["seed"], e["params"]) for e in report["random"]["episodes"]]
    for row in [*report["curve"], report["jarvis"]]:
        assert [(e["floorplan"], e["seed"], e["params"]) for e in row["episodes"]] == specs
    assert (out / "curve.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_same_seed_same_curve(tmp_path: Path) -> None:
    args = ["--family", "Coffee", "--no-jarvis", "--seed", "4", *TINY]
    ppo.main([*args, "--out", str(tmp_path / "a")])
    ppo.main([*args, "--out", str(tmp_path / "b")])
    a, b = _curve(tmp_path / "a"), _curve(tmp_path / "b")
    assert a["curve"] == b["curve"]
    assert a["random"] == b["random"]


def test_script_refuses_an_unknown_family(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        ppo.parse_args(["--family", "Make Tea", "--out", "x"])
    assert "Water Plant" in capsys.readouterr().err
