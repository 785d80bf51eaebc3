"""The native vector envs: equal to N single envs, autoreset modes, AsyncVectorEnv spawn."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AsyncVectorEnv, AutoresetMode, VectorEnv

import hearth
from hearth.envs.vector import HearthVectorEnv

KW = {"width": 32, "height": 32, "observations": ["rgb", "depth", "pose"], "max_steps": 15}


def _actions(n: int, steps: int, seed: int) -> list[dict]:
    rng = np.random.default_rng(seed)
    return [
        {
            "action": rng.integers(0, 17, size=n).astype(np.int64),
            "point": rng.random((n, 2)).astype(np.float32),
        }
        for _ in range(steps)
    ]


@pytest.mark.parametrize("env_id", ["hearth/Household-v0", "hearth/Pickup-v0"])
def test_make_vec_is_native_and_declares_autoreset(env_id: str) -> None:
    venv = gym.make_vec(env_id, num_envs=3, **KW)
    assert isinstance(venv, VectorEnv) and isinstance(venv, HearthVectorEnv)
    assert venv.metadata["autoreset_mode"] is AutoresetMode.NEXT_STEP
    assert venv.num_envs == 3
    obs, info = venv.reset(seed=0)
    assert obs["rgb"].shape == (3, 32, 32, 3) and obs in venv.observation_space
    assert info["steps"].tolist() == [0, 0, 0] and info["_steps"].all()


def test_vector_env_equals_single_envs_with_next_step_autoreset() -> None:
    n, steps = 3, 40
    venv = gym.make_vec("hearth/Household-v0", num_envs=n, generate_dialog=False, **KW)
    singles = [gym.make("hearth/Household-v0", generate_dialog=False, **KW) for _ in range(n)]
    _obs, _ = venv.reset(seed=100)
    single_obs = [e.reset(seed=100 + i)[0] for i, e in enumerate(singles)]
    needs_reset = [False] * n
    ends = 0
    for act in _actions(n, steps, 1):
        vobs, vrew, vterm, vtrunc, vinfo = venv.step(act)
        for i, e in enumerate(singles):
            if needs_reset[i]:
                o, info = e.reset()
                r, te, tr = 0.0, False, False
            else:
                a = {"action": int(act["action"][i]), "point": act["point"][i]}
                o, r, te, tr, info = e.step(a)
            needs_reset[i] = te or tr
            ends += te or tr
            for k in o:
                assert np.array_equal(vobs[k][i], o[k]), (k, i)
            assert (float(vrew[i]), bool(vterm[i]), bool(vtrunc[i])) == (r, te, tr)
            assert int(vinfo["steps"][i]) == info["steps"]
            assert int(vinfo["goal_satisfied"][i]) == info["goal_satisfied"]
            assert int(vinfo["seed"][i]) == info["seed"]
    assert ends >= 3  # autoresets happened (Stop, failures or the 15-step limit)
    assert single_obs[0]["rgb"].shape == (32, 32, 3)


def test_starts_built_ahead_give_the_episodes_single_envs_play() -> None:
    # Two threads: between steps the idle worker builds each env's next start
    # (with its dialog); the episodes, dialogs included, are the single envs'.
    import time

    n = 3
    venv = HearthVectorEnv(num_envs=n, threads=2, **KW)
    singles = [gym.make("hearth/Household-v0", **KW) for _ in range(n)]
    venv.reset(seed=40)
    for i, e in enumerate(singles):
        e.reset(seed=40 + i)
    needs_reset, built, starts = [False] * n, 0, 0
    for act in _actions(n, 45, 2):
        deadline = time.monotonic() + 2.0
        while venv._core.prepared < n and time.monotonic() < deadline:
            time.sleep(0.001)
        built = max(built, venv._core.prepared)
        vobs, vrew, vterm, vtrunc, vinfo = venv.step(act)
        for i, e in enumerate(singles):
            if needs_reset[i]:
                o, info = e.reset()
                r, te, tr = 0.0, False, False
                starts += 1
                assert venv._core.env_info(i)["dialog"] == info["dialog"]
                assert info["dialog_generated"] and len(info["dialog"]) > 2
            else:
                a = {"action": int(act["action"][i]), "point": act["point"][i]}
                o, r, te, tr, info = e.step(a)
            needs_reset[i] = te or tr
            assert np.array_equal(vobs["rgb"][i], o["rgb"]), i
            assert (float(vrew[i]), bool(vterm[i]), bool(vtrunc[i])) == (r, te, tr)
            assert int(vinfo["seed"][i]) == info["seed"]
    assert starts >= 3 and built == n


def test_same_step_autoreset_reports_the_final_observation() -> None:
    venv = HearthVectorEnv(num_envs=2, autoreset_mode=AutoresetMode.SAME_STEP, **KW)
    venv.reset(seed=0)
    stop = {"action": np.array([0, 3]), "point": np.full((2, 2), 0.5, np.float32)}
    obs, _, term, _trunc, info = venv.step(stop)
    assert term.tolist() == [True, False]
    assert info["_final_obs"].tolist() == [True, False]
    assert info["final_obs"][0]["rgb"].shape == (32, 32, 3)
    assert obs["rgb"].shape == (2, 32, 32, 3)
    assert info["steps"].tolist() == [0, 1]  # env 0 was reset in the same step


class _NoResetCore:
    """A core whose ``reset`` fails: steps must restart ended envs themselves."""

    def __init__(self, core: object) -> None:
        self._core = core

    def reset(self, *args: object, **kwargs: object) -> None:
        raise AssertionError("an autoreset went through a second, serial core call")

    def __getattr__(self, name: str) -> object:
        return getattr(self._core, name)


def _episode_starts(mode: AutoresetMode, threads: int, steps: int = 30) -> list[list[int]]:
    """Per env, the seeds of the episodes it played (``info["seed"]`` at each start)."""
    venv = HearthVectorEnv(
        num_envs=3, threads=threads, autoreset_mode=mode, generate_dialog=False, **KW
    )
    _, info = venv.reset(seed=7)
    starts = [[int(s)] for s in info["seed"]]
    if mode is AutoresetMode.SAME_STEP:
        venv._core = _NoResetCore(venv._core)
    pending = np.zeros(3, dtype=bool)
    for a in _actions(3, steps, 7):
        _, _, term, trunc, info = venv.step(a)
        done = term | trunc
        for i in range(3):
            if mode is AutoresetMode.SAME_STEP and done[i]:
                assert info["final_info"][i]["seed"] == starts[i][-1]
                starts[i].append(int(info["seed"][i]))
            elif mode is AutoresetMode.NEXT_STEP and pending[i]:
                starts[i].append(int(info["seed"][i]))
        pending = done
    return starts


@pytest.mark.parametrize("threads", [1, 2])
def test_same_step_autoresets_run_in_the_step_and_start_the_next_step_episodes(
    threads: int,
) -> None:
    same = _episode_starts(AutoresetMode.SAME_STEP, threads)
    nxt = _episode_starts(AutoresetMode.NEXT_STEP, threads)
    assert sum(len(s) for s in same) >= 6  # episodes ended and restarted
    # The same episode seeds in the same order: a step that looks ahead at an env's
    # next seed does not use it up unless that env restarts.
    for a, b in zip(same, nxt, strict=True):
        assert a == b[: len(a)] or b == a[: len(b)]
    assert same == _episode_starts(AutoresetMode.SAME_STEP, 3 - threads)


def test_vector_env_results_do_not_depend_on_threads() -> None:
    acts = _actions(4, 20, 5)
    outs = []
    for threads in (1, 2, 4):
        venv = HearthVectorEnv(num_envs=4, threads=threads, generate_dialog=False, **KW)
        venv.reset(seed=3)
        outs.append([venv.step(a)[0]["rgb"] for a in acts])
    for other in outs[1:]:
        assert all(np.array_equal(a, b) for a, b in zip(outs[0], other, strict=True))


def test_vector_env_rejects_bad_actions() -> None:
    venv = HearthVectorEnv(num_envs=2, **KW)
    venv.reset(seed=0)
    with pytest.raises(hearth.InvalidActionError):
        venv.step({"action": np.array([1, 17]), "point": np.full((2, 2), 0.5, np.float32)})
    with pytest.raises(hearth.InvalidPointError):
        venv.step({"action": np.array([1, 9]), "point": np.array([[0.5, 0.5], [np.nan, 0.5]])})
    with pytest.raises(hearth.InvalidPointError):
        venv.step({"action": np.array([1, 9]), "point": np.full((3, 2), 0.5)})
    with pytest.raises(hearth.InvalidActionError):
        venv.step([1, 2])
    with pytest.raises(hearth.InvalidOptionError):
        HearthVectorEnv(num_envs=2, autoreset_mode="sometimes")


def _make_pickup() -> gym.Env:
    return gym.make("hearth/Pickup-v0", width=36, height=36)


def test_async_vector_env_with_spawn() -> None:
    venv = AsyncVectorEnv([_make_pickup, _make_pickup], context="spawn")
    try:
        obs, _ = venv.reset(seed=[4, 5])
        acts = {"action": np.array([3, 9]), "point": np.full((2, 2), 0.5, np.float32)}
        obs2, rew, _term, _trunc, _ = venv.step(acts)
    finally:
        venv.close()
    single = _make_pickup()
    o, _ = single.reset(seed=5)
    assert np.array_equal(obs["rgb"][1], o["rgb"])
    o2, r, *_ = single.step({"action": 9, "point": np.array([0.5, 0.5], np.float32)})
    assert np.array_equal(obs2["rgb"][1], o2["rgb"]) and float(rew[1]) == r


def test_gymnasium_sync_vector_env_batches_the_infos() -> None:
    venv = gym.make_vec("hearth/Pickup-v0", num_envs=2, vectorization_mode="sync", **KW)
    venv.reset(seed=0)
    acts = {"action": np.array([9, 3]), "point": np.full((2, 2), 0.5, np.float32)}
    for _ in range(3):
        _, _, _, _, info = venv.step(acts)
    assert info["target"].dtype.kind == "i" and info["steps"].dtype.kind == "i"
    venv.close()
