"""Environment benchmarks for ``hearth bench``: Household-v0 as a new user meets it
(``gym.make`` / ``gym.make_vec``, random actions, resets included) beside MiniGrid in
the same process, reset times, the Gymnasium layer's cost over ``Sim.step``, the native
vector env at 1, 2 and N envs on 1 and 2 threads, and a long-run memory check.

Random actions are uniform over the 17 action ids (Stop included, so random episodes
are short and resets weigh as they do for a new user) with uniform points; MiniGrid's
are uniform over its actions. Every rate is env steps per second of wall time with
the resets counted. A single env builds its next starts on a background thread while
an episode runs (``build_ahead``, on by default, so random play uses a second core for
that); the ``build_ahead=False`` case plays on one thread, and the reset case times
resets back to back with nothing built ahead (the reset's own cost). Medians over runs
in one process. A shared machine's speed drifts within seconds, so each run of a
random-play case is paired with a MiniGrid run just before it, and the ratio to
MiniGrid is the median of those pairs' ratios (a single env's worker may finish the
few starts queued for it while MiniGrid runs: at most ``AHEAD`` resets' work per pair).
"""

from __future__ import annotations

import os
import statistics
import time
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np

import hearth
from hearth.envs.vector import HearthVectorEnv

#: Image sides of the random-play cases.
RESOLUTIONS = (64, 128, 300)
#: (envs, threads) of the vector cases (N is added by ``bench_envs``).
VECTOR_CASES = ((1, 1), (2, 1), (2, 2))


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


def household(
    res: int,
    observations: list[str],
    dialog: bool,
    solvable_only: bool = True,
    build_ahead: bool = True,
) -> gym.Env:
    """``gym.make("hearth/Household-v0")`` at ``res`` (``dialog``: generate_dialog)."""
    return gym.make(
        "hearth/Household-v0",
        width=res,
        height=res,
        observations=observations,
        generate_dialog=dialog,
        solvable_only=solvable_only,
        build_ahead=build_ahead,
    )


#: The Household-v0 variants of random play: (generate_dialog, solvable_only,
#: build_ahead, label suffix).
VARIANTS = (
    (True, True, True, ""),
    (True, True, False, ", build_ahead=False"),
    (False, True, True, ", generate_dialog=False"),
    (False, False, True, ", generate_dialog=False, solvable_only=False"),
)
#: The reset variants (resets back to back, nothing built ahead: the reset's own cost).
RESET_VARIANTS = tuple((d, s, x) for d, s, a, x in VARIANTS if a)


def random_actions(rng: np.random.Generator, n: int) -> list[dict[str, Any]]:
    """``n`` uniform Dict actions (ids 0..=16, Stop included; float32 points)."""
    ids = rng.integers(0, 17, size=n).tolist()
    pts = rng.random((n, 2)).astype(np.float32)
    return [{"action": a, "point": p} for a, p in zip(ids, pts, strict=True)]


def env_player(env: gym.Env, seed: int) -> Callable[[int], int]:
    """Random play in one Gymnasium env, resetting episodes that end."""
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)

    def play(n: int) -> int:
        for a in random_actions(rng, n):
            _, _, term, trunc, _ = env.step(a)
            if term or trunc:
                env.reset()
        return n

    return play


def minigrid_player(seed: int) -> Callable[[int], int] | None:
    """Random play in MiniGrid-Empty-8x8-v0, or None if minigrid is missing."""
    try:
        import minigrid  # noqa: F401
    except ImportError:
        return None
    env = gym.make("MiniGrid-Empty-8x8-v0")
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    n_actions = int(env.action_space.n)

    def play(n: int) -> int:
        for a in rng.integers(0, n_actions, size=n).tolist():
            _, _, term, trunc, _ = env.step(a)
            if term or trunc:
                env.reset()
        return n

    return play


def reset_times(
    dialog: bool, res: int, seconds: float, seed: int, solvable_only: bool = True
) -> list[float]:
    """Milliseconds of successive ``reset()`` calls over about ``seconds`` (nothing
    built ahead: each reset builds its start)."""
    env = household(res, ["rgb"], dialog, solvable_only, build_ahead=False)
    env.reset(seed=seed)
    out: list[float] = []
    start = time.perf_counter()
    while time.perf_counter() - start < seconds or len(out) < 5:
        t = time.perf_counter()
        env.reset()
        out.append(1000 * (time.perf_counter() - t))
    return out


def step_players(seed: int) -> tuple[Callable[[int], int], Callable[[int], int]]:
    """Timed-step players of the Gymnasium env (``gym.make``, pose only, no rendering)
    and of ``Sim.step``, on one action stream (ids 1..=16); only the step calls are
    timed (ended episodes restart untimed). ``play(n)`` returns ``n`` and adds the
    seconds spent stepping to ``play.spent``."""
    env = household(300, ["pose"], False)
    env.reset(seed=seed)
    sim = hearth.Sim(1, seed)
    start = sim.snapshot()
    rng_env, rng_sim = np.random.default_rng(seed), np.random.default_rng(seed)
    clock = time.perf_counter

    def play_env(n: int) -> int:
        acts = random_actions(rng_env, n)
        for a in acts:
            a["action"] = a["action"] % 16 + 1
        spent = 0.0
        for a in acts:
            t = clock()
            _, _, term, trunc, _ = env.step(a)
            spent += clock() - t
            if term or trunc:
                env.reset()
        play_env.spent += spent  # type: ignore[attr-defined]
        return n

    def play_sim(n: int) -> int:
        acts = random_actions(rng_sim, n)
        spent = 0.0
        for a in acts:
            x, y = a["point"].tolist()
            t = clock()
            sim.step(a["action"] % 16 + 1, x, y)
            spent += clock() - t
            if sim.done:
                sim.restore(start)
        play_sim.spent += spent  # type: ignore[attr-defined]
        return n

    play_env.spent = 0.0  # type: ignore[attr-defined]
    play_sim.spent = 0.0  # type: ignore[attr-defined]
    return play_env, play_sim


def step_rate(play: Callable[[int], int], seconds: float) -> float:
    """Steps per second of stepping time alone (see :func:`step_players`)."""
    play(10)
    play.spent = 0.0  # type: ignore[attr-defined]
    done, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        done += play(256)
    return done / max(play.spent, 1e-9)  # type: ignore[attr-defined]


def vector_player(
    num_envs: int, threads: int, res: int, seed: int, dialog: bool
) -> tuple[Callable[[int], int], HearthVectorEnv]:
    """Random play in the native vector env (``gym.make_vec``, NEXT_STEP autoresets on
    its workers); ``play(n)`` takes ``n`` batched steps."""
    venv = gym.make_vec(
        "hearth/Household-v0",
        num_envs=num_envs,
        threads=threads,
        width=res,
        height=res,
        observations=["rgb"],
        generate_dialog=dialog,
    )
    venv.reset(seed=seed)
    rng = np.random.default_rng(seed)

    def play(n: int) -> int:
        for _ in range(n):
            venv.step(
                {
                    "action": rng.integers(0, 17, size=num_envs),
                    "point": rng.random((num_envs, 2)).astype(np.float32),
                }
            )
        return n * num_envs

    return play, venv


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
    venv = HearthVectorEnv(num_envs, observations=["pose"], generate_dialog=False)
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


def _row(label: str, value: str, note: str = "") -> None:
    print(f"  {label:<58} {value:>16}  {note}", flush=True)


def bench_envs(seconds: float, runs: int, seed: int, num_envs: int = 0) -> dict[str, Any]:
    """The env cases (a table printed as they finish); returns them for the JSON report.

    Keys: ``random play`` (per case: median steps/s, runs, resolution, dialog, and, when
    MiniGrid is installed, its paired runs and the median of the pairs' ratios),
    ``reset`` (median and p99 ms, count),
    ``step overhead`` (Gymnasium ``env.step`` and ``Sim.step`` steps/s and the median
    ratio of runs taken in turns),
    ``vector`` (per (envs, threads): median env steps/s, cpu/wall),
    ``vector scaling`` (2 threads over 1 at N envs, with and without dialogs: the
    median ratio of runs taken in turns) and ``vector scaling pairs`` (those ratios).
    """
    n = num_envs or 8
    out: dict[str, Any] = {
        "random play": {},
        "vector": {},
        "vector scaling": {},
        "vector scaling pairs": {},
    }

    print("  random actions, resets included (steps/s):", flush=True)
    mg_play = minigrid_player(seed)
    if mg_play is None:
        print("  (minigrid not installed: `pip install minigrid` to measure the peer)")
    mg_all: list[float] = []
    for res in RESOLUTIONS:
        for dialog, solvable, ahead, suffix in VARIANTS:
            label = f"Household-v0 rgb {res}x{res}{suffix}"
            env = household(res, ["rgb"], dialog, solvable, ahead)
            play = env_player(env, seed)
            rs, mgs = [], []
            for _ in range(runs):
                if mg_play is not None:
                    mgs.append(rate(mg_play, seconds))
                rs.append(rate(play, seconds))
            env.close()
            med = statistics.median(rs)
            case = {
                "median_steps_per_s": med,
                "runs": rs,
                "resolution": res,
                "dialog": dialog,
                "solvable_only": solvable,
                "build_ahead": ahead,
            }
            note = ""
            if mgs:
                ratio = statistics.median(r / m for r, m in zip(rs, mgs, strict=True))
                case["vs_minigrid"] = ratio
                case["minigrid_runs"] = mgs
                mg_all += mgs
                note = f"{ratio:.2f}x MiniGrid (paired)"
            out["random play"][label] = case
            _row(label, f"{med:,.0f}", note)
    if mg_all:
        mg = statistics.median(mg_all)
        out["random play"]["MiniGrid-Empty-8x8-v0"] = {"median_steps_per_s": mg, "runs": mg_all}
        _row("MiniGrid-Empty-8x8-v0 (gym.make), all paired runs", f"{mg:,.0f}")

    print("  reset (ms), back to back with nothing built ahead:", flush=True)
    out["reset"] = {}
    for dialog, solvable, suffix in RESET_VARIANTS:
        label = f"Household-v0 reset, rgb 128x128{suffix}"
        ms = [t for _ in range(runs) for t in reset_times(dialog, 128, seconds, seed, solvable)]
        med, p99 = statistics.median(ms), float(np.percentile(ms, 99))
        out["reset"][label] = {"median_ms": med, "p99_ms": p99, "resets": len(ms)}
        _row(label, f"{med:.2f} ms", f"p99 {p99:.2f} ms, {len(ms)} resets")

    print("  stepping alone, no rendering (steps/s):", flush=True)
    play_env, play_sim = step_players(seed)
    # In turns, so that each pair shares the machine's state; the ratio is the
    # median of the pairs'.
    turns = [(step_rate(play_env, seconds), step_rate(play_sim, seconds)) for _ in range(runs)]
    env_rs, sim_rs = [e for e, _ in turns], [s for _, s in turns]
    e, s = statistics.median(env_rs), statistics.median(sim_rs)
    ratio = statistics.median(s / e for e, s in turns)
    out["step overhead"] = {
        "gym_env_step_per_s": e,
        "sim_step_per_s": s,
        "sim_over_env": ratio,
        "runs_env": env_rs,
        "runs_sim": sim_rs,
    }
    _row("Gymnasium env.step (gym.make, pose only)", f"{e:,.0f}")
    _row(
        "Sim.step (same actions)",
        f"{s:,.0f}",
        f"env.step takes {ratio:.2f}x Sim.step's time (median of {runs} paired runs)",
    )

    print(f"  vector env (gym.make_vec), rgb 128x128 (env steps/s), {os.cpu_count()} cores:")

    def vector_case(
        envs: int, dialog: bool, venv: HearthVectorEnv, timings: list[tuple[float, float, float]]
    ) -> None:
        rs = [r for r, _, _ in timings]
        # CPU time of this process per wall second: below the thread count means the
        # machine was busy with other work (the rates then understate the scaling).
        busy = sum(c for _, c, _ in timings) / max(sum(w for _, _, w in timings), 1e-9)
        label = f"{envs} envs, {venv.threads} threads" + ("" if dialog else ", no dialog")
        med = statistics.median(rs)
        out["vector"][label] = {
            "median_steps_per_s": med,
            "runs": rs,
            "num_envs": envs,
            "threads": venv.threads,
            "dialog": dialog,
            "cpu_per_wall": busy,
        }
        _row(label, f"{med:,.0f}", f"cpu/wall {busy:.2f}")

    def timed(play: Callable[[int], int]) -> tuple[float, float, float]:
        """One run's rate, this process's CPU seconds and the wall seconds."""
        t0 = os.times()
        r = rate(play, seconds)
        t1 = os.times()
        return r, t1.user + t1.system - t0.user - t0.system, t1.elapsed - t0.elapsed

    for envs, threads in VECTOR_CASES:
        play, venv = vector_player(envs, threads, 128, seed, True)
        vector_case(envs, True, venv, [timed(play) for _ in range(runs)])
        venv.close()
    # The scaling cases: 1 and 2 threads built side by side and run in turns, so
    # that each pair shares the machine's state; the scaling is the median of the
    # pairs' ratios.
    for dialog in (True, False):
        (p1, v1), (p2, v2) = (vector_player(n, t, 128, seed, dialog) for t in (1, 2))
        pairs = [(timed(p1), timed(p2)) for _ in range(runs)]
        vector_case(n, dialog, v1, [a for a, _ in pairs])
        vector_case(n, dialog, v2, [b for _, b in pairs])
        v1.close()
        v2.close()
        suffix = "" if dialog else ", no dialog"
        ratios = [b[0] / a[0] for a, b in pairs]
        out["vector scaling"][f"{n} envs{suffix}"] = statistics.median(ratios)
        out["vector scaling pairs"][f"{n} envs{suffix}"] = ratios
        q = np.percentile(ratios, [25, 75])
        _row(
            f"2 threads over 1, {n} envs{suffix}",
            f"{statistics.median(ratios):.2f}x",
            f"median of {len(ratios)} paired runs (quartiles {q[0]:.2f}-{q[1]:.2f})",
        )
    return out
