"""Learner views: flat actions with masks, dialog tokens, SB3 check_env, the SB3 VecEnv,
and a short MaskablePPO run."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces
from gymnasium.vector import AutoresetMode
from sb3_contrib import MaskablePPO
from sb3_contrib.common.maskable.utils import get_action_masks, is_masking_supported
from stable_baselines3.common.env_checker import check_env as sb3_check_env
from stable_baselines3.common.vec_env import VecMonitor

import hearth
from hearth import text
from hearth.envs.vector import HearthVectorEnv
from hearth.sb3 import HearthVecEnv, quiet_logger
from hearth.wrappers import FlatActions, learner_env


def test_vocabulary_is_fixed_and_tokenize_pads() -> None:
    vocab = text.vocabulary()
    assert vocab[:4] == text.SPECIALS
    assert len(vocab) == len(set(vocab)) > 300
    for w in ("tomato", "slice", "plate", "knife", "fridge", "coffee", "hello"):
        assert w in vocab, w
    ids = text.tokenize([["Commander", "Slice the tomato."], ["Follower", "xyzzy ok"]], 10)
    assert ids.dtype == np.int64 and ids.shape == (10,)
    assert text.detokenize(ids) == "<commander> slice the tomato <follower> <unk> ok"
    assert ids[7:].tolist() == [0, 0, 0]


def test_generated_dialogs_are_mostly_in_vocabulary() -> None:
    env = learner_env("hearth/Household-v0", k=4, dialog_length=256, width=36, height=36)
    known = total = 0
    for seed in range(4):
        obs, _ = env.reset(seed=seed)
        tokens = obs["dialog"][obs["dialog"] > 0]
        known += int(np.sum(tokens != text.UNK))
        total += tokens.size
    assert total > 0 and known / total > 0.9, known / total


def test_flat_actions_decode_to_slot_points_and_masks() -> None:
    env = learner_env("hearth/Pickup-v0", k=8, dialog_length=16, width=36, height=36)
    obs, info = env.reset(seed=1)
    assert env.action_space == spaces.Discrete(17 + 64)
    mask = env.action_masks()
    assert mask.dtype == bool and mask.shape == (81,) and mask[:17].all()
    core = env.unwrapped.core
    for s, slot in enumerate(info["visible"]):
        a, x, y = core.decode_flat(17 + 8 * s)
        assert (a, [x, y]) == (9, slot["point"])
    assert core.decode_flat(4) == (4, 0.5, 0.5) and core.decode_flat(9) == (9, 0.5, 0.5)
    assert obs["dialog"][0] == text.COMMANDER and obs in env.observation_space
    with pytest.raises(hearth.InvalidActionError):
        env.step(81)
    with pytest.raises(hearth.InvalidActionError):
        env.step(1.5)


@pytest.mark.parametrize("env_id", [k for k in gym.registry if k.startswith("hearth/")])
def test_sb3_check_env_accepts_the_learner_view(env_id: str) -> None:
    env = learner_env(env_id, k=4, dialog_length=16, width=40, height=40)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sb3_check_env(env, warn=True)


def test_sb3_vec_env_conventions() -> None:
    venv = HearthVecEnv("hearth/Pickup-v0", num_envs=2, k=4, dialog_length=8, width=36, height=36)
    venv.seed(3)
    obs = venv.reset()
    assert set(obs) == {"rgb", "dialog"} and obs["rgb"].shape == (2, 36, 36, 3)
    assert obs["dialog"][:, 0].tolist() == [text.COMMANDER] * 2
    assert len(venv.reset_infos) == 2
    assert is_masking_supported(venv)
    masks = get_action_masks(venv)
    assert masks.shape == (2, 17 + 32)
    # Stop in env 0 ends its episode: same-step reset with the terminal observation.
    obs, rewards, dones, infos = venv.step(np.array([0, 3]))
    assert dones.tolist() == [True, False] and rewards.dtype == np.float32
    assert infos[0]["terminal_observation"]["rgb"].shape == (36, 36, 3)
    assert infos[0]["TimeLimit.truncated"] is False and "terminal_observation" not in infos[1]
    assert int(obs["rgb"].shape[0]) == 2
    single = HearthVectorEnv(num_envs=2, target_slots=4, autoreset_mode=AutoresetMode.SAME_STEP)
    assert single.single_action_space == spaces.Discrete(49)
    venv.close()


def test_maskable_ppo_smoke_run() -> None:
    venv = VecMonitor(
        HearthVecEnv("hearth/Pickup-v0", num_envs=2, k=4, dialog_length=8, width=36, height=36)
    )
    model = MaskablePPO(
        "MultiInputPolicy", venv, n_steps=32, batch_size=32, n_epochs=1, seed=0, device="cpu"
    )
    model.set_logger(quiet_logger())
    model.learn(total_timesteps=128)
    obs = venv.reset()
    masks = get_action_masks(venv)
    action, _ = model.predict(obs, action_masks=masks, deterministic=True)
    assert action.shape == (2,) and all(masks[i, a] for i, a in enumerate(action))
    assert model.num_timesteps >= 128


def test_flat_actions_wrapper_needs_a_hearth_env() -> None:
    import gymnasium as gym

    with pytest.raises(hearth.InvalidOptionError):
        FlatActions(gym.make("CartPole-v1"))
