"""Environment benchmarks for ``hearth bench``: the Gymnasium env, the native vector env
at 1, 2 and N envs, MiniGrid as a peer (when installed), and a long-run memory check.

Every rate is env steps per second of wall time with uniformly random actions (ids 1-16
with random points, so interactions are included; episodes that end are reset, which is
counted in the time). Resets use ``generate_dialog=False`` (no expert run per episode).
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from hearth.envs import HouseholdEnv
from hearth.envs.vector import HearthVectorEnv

#: (label, observations, resolution) of the single-env cases.
SINGLE_CASES: tuple[tuple[str, list[str], int], ...] = (
    ("env step (no rendering)", ["pose"], 300),
    ("env step + rgb/depth/instance 300x300", ["rgb", "depth", "instance"], 300),
    ("env step + rgb/depth/instance 128x128", ["rgb", "depth", "instance"], 128),
)


def rate(play: Callable[[int], int], seconds: float) -> float:
    """Steps per second of ``play(n) -> steps done`` over about ``seconds``."""
    play(2)
    done, batch, start = 0, 4, time.perf_counter()
    while True:
        done += play(batch)
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            return done / elapsed
        batch = max(1, min(4096, int(done / elapsed * (seconds - elapsed)) + 1))


def single_player(observations: list[str], res: int, seed: int) -> Callable[[int], int]:
    """Random play in one ``HouseholdEnv`` (Python API, Dict actions)."""
    env = HouseholdEnv(width=res, height=res, observations=observations, generate_dialog=False)
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)

    def play(n: int) -> int:
        acts = rng.integers(1, 17, size=n).tolist()
        pts = rng.random((n, 2)).astype(np.float32)
        for a, p in zip(acts, pts, strict=True):
            _, _, term, trunc, _ = env.step({"action": a, "point": p})
            if term or trunc:
                env.reset()
        return n

    return play


def vector_player(
    num_envs: int, observations: list[str], res: int, seed: int
) -> tuple[Callable[[int], int], HearthVectorEnv]:
    """Random play in a native vector env; ``play(n)`` takes ``n`` batched steps."""
    venv = HearthVectorEnv(
        num_envs, width=res, height=res, observations=observations, generate_dialog=False
    )
    venv.reset(seed=seed)
    rng = np.random.default_rng(seed)

    def play(n: int) -> int:
        for _ in range(n):
            venv.step(
                {
                    "action": rng.integers(1, 17, size=num_envs),
                    "point": rng.random((num_envs, 2)).astype(np.float32),
                }
            )
        return n * num_envs

    return play, venv


def minigrid_rate(seconds: float, seed: int) -> float | None:
    """Random-action steps/s of MiniGrid-Empty-8x8-v0, or None if minigrid is missing."""
    try:
        import gymnasium as gym
        import minigrid  # noqa: F401
    except ImportError:
        return None
    env = gym.make("MiniGrid-Empty-8x8-v0")
    env.reset(seed=seed)
    env.action_space.seed(seed)

    def play(n: int) -> int:
        for _ in range(n):
            _, _, term, trunc, _ = env.step(env.action_space.sample())
            if term or trunc:
                env.reset()
        return n

    return rate(play, seconds)


def rss_mib() -> float:
    """Resident set size of this process in MiB (Linux /proc; 0 elsewhere)."""
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024
    except OSError:
        pass
    return 0.0


def long_run(steps: int, num_envs: int, seed: int) -> dict[str, Any]:
    """Steps a vector env (pose observations) ``steps`` env steps; RSS before and after."""
    play, venv = vector_player(num_envs, ["pose"], 64, seed)
    play(200)
    before = rss_mib()
    start = time.perf_counter()
    done = 0
    while done < steps:
        done += play(1000)
    elapsed = time.perf_counter() - start
    after = rss_mib()
    venv.close()
    return {
        "env_steps": done,
        "num_envs": num_envs,
        "seconds": elapsed,
        "rss_mib_before": before,
        "rss_mib_after": after,
        "rss_growth_mib": after - before,
    }


def bench_envs(seconds: float, runs: int, seed: int, num_envs: int = 0) -> dict[str, Any]:
    """Median rates of the env cases (printed as a table as they finish)."""
    import statistics

    n = num_envs or max(4, 2 * (os.cpu_count() or 1))
    out: dict[str, Any] = {}
    for label, keys, res in SINGLE_CASES:
        play = single_player(keys, res, seed)
        rs = [rate(play, seconds) for _ in range(runs)]
        out[label] = {"median_steps_per_s": statistics.median(rs), "runs": rs, "resolution": res}
        print(f"  {label:<44} {statistics.median(rs):>12,.0f} steps/s", flush=True)
    for envs in (1, 2, n):
        play, venv = vector_player(envs, ["rgb"], 128, seed)
        t0 = os.times()
        rs = [rate(play, seconds) for _ in range(runs)]
        t1 = os.times()
        # CPU time of this process per wall second: below the thread count means the
        # machine was busy with other work (the rates then understate the scaling).
        busy = (t1.user + t1.system - t0.user - t0.system) / max(t1.elapsed - t0.elapsed, 1e-9)
        label = f"vector env {envs} envs, rgb 128x128 ({venv.threads} threads)"
        out[label] = {
            "median_steps_per_s": statistics.median(rs),
            "runs": rs,
            "num_envs": envs,
            "threads": venv.threads,
            "cpu_per_wall": busy,
        }
        print(
            f"  {label:<44} {statistics.median(rs):>12,.0f} steps/s  (cpu/wall {busy:.2f})",
            flush=True,
        )
    mg = [minigrid_rate(seconds, seed) for _ in range(runs)]
    if mg[0] is not None:
        med = statistics.median([m for m in mg if m is not None])
        out["minigrid Empty-8x8 random actions"] = {"median_steps_per_s": med, "runs": mg}
        print(f"  {'minigrid Empty-8x8 random actions':<44} {med:>12,.0f} steps/s", flush=True)
    else:
        print("  (minigrid not installed: `pip install minigrid` to measure the peer)")
    return out
