"""MaskablePPO on ``hearth/Pickup-v0``: a learning curve against a random policy.

Run ``python -m hearth.train.pickup --timesteps 20000``. It evaluates a uniformly random
(mask-respecting) policy and then the policy after every ``--eval-every`` training steps,
each on the same ``--eval-episodes`` seeded episodes, and prints success rate, mean return
and mean episode length (and writes them as JSON with ``--json``).
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from hearth.sb3 import HearthVecEnv, quiet_logger

EVAL_SEED = 1_000_000


def evaluate(
    policy: Callable[[dict[str, np.ndarray], np.ndarray], np.ndarray],
    episodes: int,
    num_envs: int = 8,
    **env_kwargs: Any,
) -> dict[str, float]:
    """Success rate, mean return and mean length of ``policy(obs, masks) -> actions``."""
    venv = HearthVecEnv("hearth/Pickup-v0", num_envs=num_envs, **env_kwargs)
    venv.seed(EVAL_SEED)
    obs = venv.reset()
    returns = np.zeros(num_envs)
    lengths = np.zeros(num_envs, dtype=int)
    done_eps: list[tuple[float, int, bool]] = []
    while len(done_eps) < episodes:
        actions = policy(obs, venv.action_masks())
        obs, rewards, dones, infos = venv.step(actions)
        returns += rewards
        lengths += 1
        for i in np.flatnonzero(dones):
            done_eps.append((float(returns[i]), int(lengths[i]), bool(infos[i]["success"])))
            returns[i], lengths[i] = 0.0, 0
    venv.close()
    done_eps = done_eps[:episodes]
    return {
        "success_rate": float(np.mean([s for *_, s in done_eps])),
        "mean_return": float(np.mean([r for r, *_ in done_eps])),
        "mean_length": float(np.mean([n for _, n, _ in done_eps])),
    }


def random_policy(seed: int) -> Callable[[dict[str, np.ndarray], np.ndarray], np.ndarray]:
    """Uniform over the valid (masked-in) actions."""
    rng = np.random.default_rng(seed)

    def act(_obs: dict[str, np.ndarray], masks: np.ndarray) -> np.ndarray:
        return np.array([rng.choice(np.flatnonzero(m)) for m in masks])

    return act


def main(argv: Sequence[str] | None = None) -> int:
    """Trains and prints the curve."""
    p = argparse.ArgumentParser(prog="python -m hearth.train.pickup", description=__doc__)
    p.add_argument("--timesteps", type=int, default=20_000)
    p.add_argument("--eval-every", type=int, default=4_000)
    p.add_argument("--eval-episodes", type=int, default=200)
    p.add_argument("--envs", type=int, default=8)
    p.add_argument("--size", type=int, default=64, help="observation side in pixels")
    p.add_argument("--k", type=int, default=8, help="visible-object slots")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--json", help="write the curve to this file")
    args = p.parse_args(argv)

    from sb3_contrib import MaskablePPO
    from stable_baselines3.common.vec_env import VecMonitor

    kw = {"k": args.k, "width": args.size, "height": args.size}
    start = time.perf_counter()
    rand = evaluate(random_policy(args.seed), args.eval_episodes, **kw)
    print(f"random policy: {rand}")
    venv = VecMonitor(HearthVecEnv("hearth/Pickup-v0", num_envs=args.envs, **kw))
    venv.seed(args.seed)
    model = MaskablePPO(
        "MultiInputPolicy",
        venv,
        n_steps=128,
        batch_size=256,
        n_epochs=4,
        learning_rate=3e-4,
        ent_coef=0.01,
        seed=args.seed,
        device="cpu",
        verbose=0,
    )
    model.set_logger(quiet_logger())

    def trained(obs: dict[str, np.ndarray], masks: np.ndarray) -> np.ndarray:
        action, _ = model.predict(obs, action_masks=masks, deterministic=True)
        return action

    curve = [{"timesteps": 0, **evaluate(trained, args.eval_episodes, **kw)}]
    print(f"{'timesteps':>9} {'success':>8} {'return':>7} {'length':>7}")
    print(
        f"{'random':>9} {rand['success_rate']:>8.3f} {rand['mean_return']:>7.3f} "
        f"{rand['mean_length']:>7.2f}"
    )

    def show(row: dict[str, float]) -> None:
        print(
            f"{int(row['timesteps']):>9} {row['success_rate']:>8.3f} {row['mean_return']:>7.3f} "
            f"{row['mean_length']:>7.2f}",
            flush=True,
        )

    show(curve[0])
    while model.num_timesteps < args.timesteps:
        model.learn(total_timesteps=args.eval_every, reset_num_timesteps=False)
        curve.append(
            {"timesteps": model.num_timesteps, **evaluate(trained, args.eval_episodes, **kw)}
        )
        show(curve[-1])
    report = {
        "env": "hearth/Pickup-v0",
        "algorithm": "MaskablePPO (MultiInputPolicy)",
        "args": vars(args),
        "random": rand,
        "curve": curve,
        "seconds": time.perf_counter() - start,
    }
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps(report, indent=2) + "\n")
    print(f"done in {report['seconds']:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
