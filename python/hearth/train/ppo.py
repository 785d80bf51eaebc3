"""MaskablePPO on ``hearth/Household-v0`` restricted to one task family, with a learning
curve against a random policy and JARVIS on the same episodes.

Run ``python -m hearth.train.ppo --family "Water Plant" --timesteps 163840 --out DIR
[--seed 0] [--shaping]`` (the defaults take about 10 minutes on one core). It writes
``DIR/curve.json`` and ``DIR/curve.png``.

* Env: ``hearth/Household-v0`` made with ``family=...`` (every reset a task of that
  family, its parameters feasible in the scene and drawn from the seed), the flat action
  view with ``--k`` target slots (:class:`hearth.wrappers.FlatActions`), episodes cut at
  ``--max-steps``.
* Observation: :class:`hearth.wrappers.SlotFeatures`, a feature vector of the objects in
  the slots (type, state, task flags, mask bits, click point), the agent (heading, pitch,
  held object), the task (task types, progress) and a coarse 8 x 8 depth grid (free
  space; blocked moves count as failures and 30 end an episode). Pixels are not learned
  from: the flat view's targeting render costs about 1.7 ms a step on one core whatever
  the observation, so the budget allows some 10^5 steps, too few for a CNN trained on
  CPU, while an MLP on these features trains at the speed of the simulator; they carry
  what oracle segmentation gives JARVIS.
* Actions: the flat view, masked; for the learner and the random policy Stop (success ends
  an episode by itself), the image-centre interactions and looks past the pitch limits
  are masked off as well (see :class:`hearth.wrappers.SlotFeatures`).
* Reward: the env's goal-condition progress increase; with ``--shaping`` also
  :class:`hearth.wrappers.TaskShaping` (a bonus the first time each task object is seen
  and picked up in an episode). Evaluation always reports the env's own return.
* Evaluation: ``--eval-episodes`` episodes seeded ``EVAL_SEED + i`` (the same for every
  policy), every ``--eval-every`` timesteps: success rate, mean GC (goal conditions
  satisfied / total at the end, as TEACh counts them), mean return (the progress), mean
  length. The PPO policy samples its actions (a seeded torch generator, restored after);
  ``--deterministic-eval`` takes the most likely action. The random policy draws
  uniformly among the masked-in actions. JARVIS (:class:`hearth.agents.Jarvis`, oracle
  perception at 300 x 300, the generated dialog) plays the same episodes with the same
  step limit; its numbers are the reference line.
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

import hearth
from hearth.envs._family import check_family
from hearth.wrappers import FlatActions, SlotFeatures, TaskShaping

#: Seed of the first evaluation episode (episode ``i`` is seeded ``EVAL_SEED + i``).
EVAL_SEED = 1_000_000
ENV_ID = "hearth/Household-v0"

Policy = Callable[[np.ndarray, np.ndarray], np.ndarray]


def make_env(
    family: str,
    k: int = 8,
    max_steps: int = 300,
    shaping: bool = False,
    floorplans: Sequence[int] | None = None,
) -> gym.Env:
    """The learner's env: a family-restricted Household env with the flat view, optional
    shaping and :class:`SlotFeatures`.

    Args:
        family: one of ``hearth.task_families()``.
        k: target slots of the flat view.
        max_steps: episode step limit.
        shaping: add :class:`TaskShaping` (default coefficients).
        floorplans: the floorplan pool (None: all 120).
    """
    env: gym.Env = gym.make(
        ENV_ID,
        family=family,
        width=16,
        height=16,
        observations=["depth"],
        generate_dialog=False,
        max_steps=max_steps,
        floorplans=floorplans,
    )
    env = FlatActions(env, k=k)
    if shaping:
        env = TaskShaping(env)
    return SlotFeatures(env)


def _summary(episodes: list[dict[str, Any]]) -> dict[str, Any]:
    return {
        "success_rate": float(np.mean([e["success"] for e in episodes])),
        "mean_gc": float(np.mean([e["gc"] for e in episodes])),
        "mean_return": float(np.mean([e["return"] for e in episodes])),
        "mean_length": float(np.mean([e["length"] for e in episodes])),
        "episodes": episodes,
    }


def _result(info: dict[str, Any], ret: float, length: int) -> dict[str, Any]:
    return {
        "floorplan": int(info["floorplan"]),
        "seed": int(info["seed"]),
        "params": list(info["task_params"]),
        "success": bool(info["success"]),
        "gc": float(info["goal_satisfied"]) / max(1, int(info["goal_total"])),
        "return": float(ret),
        "length": int(length),
    }


def evaluate(
    policy: Policy,
    family: str,
    episodes: int,
    num_envs: int = 8,
    **env_kwargs: Any,
) -> dict[str, Any]:
    """Plays episodes ``EVAL_SEED + i`` (``i < episodes``) with ``policy(obs, masks) ->
    actions`` (batched over up to ``num_envs`` envs; env ``j`` plays episodes ``j, j +
    num_envs, ...``) and returns the summary and the per-episode results.

    Args:
        policy: maps (B, n) observations and (B, actions) masks to (B,) flat actions.
        family: the task family.
        episodes: number of episodes.
        num_envs: envs stepped together.
        **env_kwargs: arguments of :func:`make_env` (``shaping`` is forced off: the
            return is the env's own).
    """
    env_kwargs = {**env_kwargs, "shaping": False}
    n = max(1, min(num_envs, episodes))
    envs = [make_env(family, **env_kwargs) for _ in range(n)]
    queue = [list(range(j, episodes, n)) for j in range(n)]
    results: list[dict[str, Any] | None] = [None] * episodes
    current: list[int | None] = [None] * n
    obs = [np.zeros(envs[0].observation_space.shape, np.float32) for _ in range(n)]
    returns, lengths = np.zeros(n), np.zeros(n, dtype=int)

    def start(j: int) -> None:
        if queue[j]:
            current[j] = queue[j].pop(0)
            obs[j], _ = envs[j].reset(seed=EVAL_SEED + current[j])
            returns[j], lengths[j] = 0.0, 0
        else:
            current[j] = None

    for j in range(n):
        start(j)
    while any(c is not None for c in current):
        live = [j for j in range(n) if current[j] is not None]
        masks = np.stack([envs[j].action_masks() for j in live])
        actions = policy(np.stack([obs[j] for j in live]), masks)
        for j, a in zip(live, actions, strict=True):
            obs[j], reward, terminated, truncated, info = envs[j].step(int(a))
            returns[j] += reward
            lengths[j] += 1
            if terminated or truncated:
                results[current[j]] = _result(info, returns[j], lengths[j])
                start(j)
    for e in envs:
        e.close()
    return _summary([r for r in results if r is not None])


def random_policy(seed: int) -> Policy:
    """Uniform over the masked-in actions, from a seeded generator."""
    rng = np.random.default_rng(seed)

    def act(_obs: np.ndarray, masks: np.ndarray) -> np.ndarray:
        return np.array([rng.choice(np.flatnonzero(m)) for m in masks])

    return act


def evaluate_jarvis(
    specs: Sequence[dict[str, Any]],
    family: str,
    max_steps: int,
    floorplans: Sequence[int] | None = None,
    seed: int = 0,
) -> dict[str, Any]:
    """JARVIS on the episodes ``specs`` (floorplan, seed, params of each), at 300 x 300
    with the generated dialog and the same step limit.

    Args:
        specs: the evaluation episodes as :func:`evaluate` reports them.
        family: their task family.
        max_steps: the step limit.
        floorplans: the floorplan pool (only the env's config; starts are explicit).
        seed: JARVIS's seed.
    """
    from hearth.agents import Jarvis

    env = gym.make(
        ENV_ID,
        observations=list(Jarvis.required_observations),
        max_steps=max_steps,
        floorplans=floorplans,
    ).unwrapped
    out = []
    for spec in specs:
        task = {"family": family, "params": spec["params"]}
        obs, info = env.reset_to(spec["floorplan"], spec["seed"], task=task)
        agent = Jarvis(seed=seed)
        ret, length, done = 0.0, 0, False
        while not done:
            obs, reward, terminated, truncated, info = env.step(agent.act(obs, info))
            ret += reward
            length += 1
            done = terminated or truncated
        out.append(_result(info, ret, length))
    env.close()
    return _summary(out)


def _without_episodes(row: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in row.items() if k != "episodes"}


def plot(report: dict[str, Any], path: Path) -> None:
    """Writes the learning curve (success rate, mean GC and mean return against
    timesteps, random and JARVIS as horizontal lines) as a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    curve = report["curve"]
    ts = [row["timesteps"] for row in curve]
    fig, axes = plt.subplots(1, 3, figsize=(14, 4), constrained_layout=True)
    for ax, key, label in (
        (axes[0], "success_rate", "success rate"),
        (axes[1], "mean_gc", "mean GC (satisfied / total at the end)"),
        (axes[2], "mean_return", "mean return (progress from the start)"),
    ):
        ax.plot(ts, [row[key] for row in curve], "o-", color="tab:blue", label="MaskablePPO")
        ax.axhline(report["random"][key], color="tab:gray", ls="--", label="random (masked)")
        if report.get("jarvis") is not None:
            ax.axhline(report["jarvis"][key], color="tab:red", ls=":", label="JARVIS")
        ax.set_xlabel("training timesteps")
        ax.set_ylabel(label)
        ax.set_ylim(-0.02 if key != "mean_return" else None, 1.02)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best")
    args = report["args"]
    fig.suptitle(
        f"{args['family']}: {report['eval_episodes']} eval episodes, max {args['max_steps']} "
        f"steps, shaping {'on' if args['shaping'] else 'off'}, seed {args['seed']}"
    )
    fig.savefig(path, dpi=100)
    plt.close(fig)


def parse_args(argv: Sequence[str] | None = None) -> argparse.Namespace:
    """The command line (see the module docstring)."""
    p = argparse.ArgumentParser(prog="python -m hearth.train.ppo", description=__doc__)
    p.add_argument("--family", required=True, help="a task family, e.g. 'Water Plant'")
    p.add_argument("--timesteps", type=int, default=163_840)
    p.add_argument("--out", required=True, help="folder for curve.json and curve.png")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--shaping", action="store_true", help="add the TaskShaping bonuses")
    p.add_argument("--eval-every", type=int, default=40_960)
    p.add_argument("--eval-episodes", type=int, default=32)
    p.add_argument("--max-steps", type=int, default=300, help="episode step limit")
    p.add_argument("--envs", type=int, default=8, help="training envs")
    p.add_argument("--n-steps", type=int, default=256, help="rollout steps per env")
    p.add_argument("--batch-size", type=int, default=256)
    p.add_argument("--epochs", type=int, default=10)
    p.add_argument("--lr", type=float, default=3e-4)
    p.add_argument("--gamma", type=float, default=0.99)
    p.add_argument("--ent-coef", type=float, default=0.01)
    p.add_argument("--k", type=int, default=8, help="target slots of the flat view")
    p.add_argument("--deterministic-eval", action="store_true")
    p.add_argument("--no-jarvis", action="store_true", help="skip the JARVIS reference")
    args = p.parse_args(argv)
    try:
        check_family(args.family)
    except hearth.InvalidTaskError as e:
        p.error(str(e))
    for name in ("timesteps", "eval_every", "eval_episodes", "max_steps", "envs", "n_steps"):
        if getattr(args, name) < 1:
            p.error(f"--{name.replace('_', '-')} must be at least 1")
    return args


def run(args: argparse.Namespace) -> dict[str, Any]:
    """Trains and evaluates; writes ``curve.json`` and ``curve.png`` into ``args.out``."""
    import torch
    from sb3_contrib import MaskablePPO
    from stable_baselines3.common.vec_env import DummyVecEnv, VecMonitor

    from hearth.sb3 import quiet_logger

    torch.set_num_threads(1)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    kw = {"k": args.k, "max_steps": args.max_steps}
    start = time.perf_counter()
    timing: dict[str, Any] = {"eval_s": []}

    t = time.perf_counter()
    rand = evaluate(random_policy(args.seed), args.family, args.eval_episodes, **kw)
    timing["random_s"] = time.perf_counter() - t
    specs = [{k: e[k] for k in ("floorplan", "seed", "params")} for e in rand["episodes"]]
    print(f"random: {_without_episodes(rand)}", flush=True)
    jarvis = None
    if not args.no_jarvis:
        t = time.perf_counter()
        jarvis = evaluate_jarvis(specs, args.family, args.max_steps, seed=args.seed)
        timing["jarvis_s"] = time.perf_counter() - t
        print(f"JARVIS: {_without_episodes(jarvis)}", flush=True)

    def make() -> gym.Env:
        return make_env(args.family, shaping=args.shaping, **kw)

    venv = VecMonitor(DummyVecEnv([make] * args.envs))
    model = MaskablePPO(
        "MlpPolicy",
        venv,
        n_steps=args.n_steps,
        batch_size=min(args.batch_size, args.n_steps * args.envs),
        n_epochs=args.epochs,
        learning_rate=args.lr,
        gamma=args.gamma,
        gae_lambda=0.95,
        ent_coef=args.ent_coef,
        policy_kwargs={"net_arch": [256, 256]},
        seed=args.seed,
        device="cpu",
        verbose=0,
    )
    model.set_logger(quiet_logger())

    def trained(obs: np.ndarray, masks: np.ndarray) -> np.ndarray:
        action, _ = model.predict(obs, action_masks=masks, deterministic=args.deterministic_eval)
        return np.asarray(action).reshape(-1)

    def eval_point() -> dict[str, Any]:
        t0 = time.perf_counter()
        rng_state = torch.get_rng_state()
        torch.manual_seed(EVAL_SEED + args.seed)
        row = evaluate(trained, args.family, args.eval_episodes, **kw)
        torch.set_rng_state(rng_state)
        timing["eval_s"].append(time.perf_counter() - t0)
        # Training episodes finished so far (the last 100; returns include any shaping).
        recent = list(model.ep_info_buffer or [])
        train = {
            "recent_episodes": len(recent),
            "mean_return": float(np.mean([e["r"] for e in recent])) if recent else None,
            "mean_length": float(np.mean([e["l"] for e in recent])) if recent else None,
        }
        return {"timesteps": int(model.num_timesteps), **row, "train": train}

    curve = [eval_point()]
    print(
        f"{'timesteps':>9} {'success':>8} {'GC':>6} {'return':>7} {'length':>7} "
        f"{'train return':>12}",
        flush=True,
    )

    def show(row: dict[str, Any]) -> None:
        tr = row["train"]["mean_return"]
        print(
            f"{row['timesteps']:>9} {row['success_rate']:>8.3f} {row['mean_gc']:>6.3f} "
            f"{row['mean_return']:>7.3f} {row['mean_length']:>7.1f} "
            f"{'-' if tr is None else f'{tr:.3f}':>12}",
            flush=True,
        )

    show(curve[0])
    train_s = 0.0
    while model.num_timesteps < args.timesteps:
        t = time.perf_counter()
        step = min(args.eval_every, args.timesteps - model.num_timesteps)
        model.learn(total_timesteps=step, reset_num_timesteps=False)
        train_s += time.perf_counter() - t
        curve.append(eval_point())
        show(curve[-1])
    venv.close()
    timing["train_s"] = train_s
    timing["train_steps_per_s"] = model.num_timesteps / train_s if train_s else 0.0
    timing["wall_s"] = time.perf_counter() - start
    report = {
        "env": ENV_ID,
        "family": args.family,
        "algorithm": "MaskablePPO (MlpPolicy 256x256) on hearth.wrappers.SlotFeatures",
        "args": vars(args),
        "eval_seed": EVAL_SEED,
        "eval_episodes": args.eval_episodes,
        "random": rand,
        "jarvis": jarvis,
        "curve": curve,
        "timing": timing,
    }
    (out / "curve.json").write_text(json.dumps(report, indent=2) + "\n")
    plot(report, out / "curve.png")
    print(
        f"done in {timing['wall_s']:.0f} s ({timing['train_steps_per_s']:.0f} training "
        f"steps/s); {out / 'curve.json'}, {out / 'curve.png'}",
        flush=True,
    )
    return report


def main(argv: Sequence[str] | None = None) -> int:
    """Parses the command line, trains and writes the curve."""
    run(parse_args(argv))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
