"""Multi-agent PPO (RLlib) on Hearth's TATC env: one policy for the commander, one for
the follower.

Install (plain ``ray`` and RLlib's own dependencies, listed one by one)::

    pip install 'hearth[gym]' torch ray pandas pyarrow scipy dm_tree lz4 ormsgpack \\
        tensorboardX pydantic pyyaml requests fsspec

``pip install 'ray[rllib]'`` is not used because that extra pins an older Gymnasium
(``gymnasium==1.2.2`` for Ray 2.61), which conflicts with the Gymnasium 1.4 that Hearth's
envs and PettingZoo 1.27 need; RLlib itself runs on Gymnasium 1.4.

Run::

    python examples/rllib_tatc.py [--iterations 4] [--batch 1000] [--size 32] [--data DIR]

What it does:

* Env: ``hearth.tatc.parallel_env`` (a generated split's TATC instances; the default
  dataset is generated on first use) with small RGB frames, wrapped by :class:`SimpleTatc`
  into the spaces RLlib's default modules take, then by RLlib's ``ParallelPettingZooEnv``.
* Observation (both agents, as in TEACh both see the follower's view): the ``size`` x
  ``size`` RGB frame flattened to [0, 1], then three numbers: the goal conditions
  satisfied / total, whether the agent heard something this cycle, and the cycle / the
  episode's ``max_cycles``. ``Box(0, 1, (3 * size * size + 3,))``.
* Follower actions: ``Discrete(16)``, the 16 actions of ``hearth/Household-v0`` after
  Stop (Forward ... Pour) at the image centre. Stop is left out, so an episode runs to
  success, 30 failures or ``max_cycles``.
* Commander actions: ``Discrete(4)``: nothing, ProgressCheck, say the task, say the first
  unmet step of its last ProgressCheck (nothing before the first one).
* Reward: both agents get the increase of the task's goal-condition progress; with
  ``--interaction-bonus B`` the follower also gets B for each interaction that succeeds
  (random play in these homes almost never makes progress, so without it every return
  of a short run is 0 and PPO has nothing to learn from).
* Training: RLlib's new API stack (RLModule + Learner, EnvRunner + ConnectorV2; Ray
  2.61's default, the one this script is written for), PPO with two RLModules mapped by
  agent id, an MLP (64, 64) each, ``--env-runners`` remote EnvRunners (default 1).

It prints, per iteration, the env steps so far, the episodes finished, the mean episode
return per agent and the time. On frames this small and a few thousand steps it learns
nothing useful: it shows the plumbing, not a result.
"""

from __future__ import annotations

import argparse
import dataclasses
import time
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

import hearth.tatc


@dataclass
class Args:
    """The script's arguments (``--help`` lists them)."""

    iterations: int = 4
    """PPO iterations (each samples ``batch`` env steps)."""
    batch: int = 1000
    """Env steps per iteration (``train_batch_size_per_learner``)."""
    size: int = 32
    """Frame side in pixels."""
    max_cycles: int = 64
    """Cycles (commander + follower) per episode at most."""
    split: str = "valid_unseen"
    """The dataset split of the TATC instances."""
    commander_info: str = "no_location"
    """The commander's information level (full, no_segmentation, no_location)."""
    data: str | None = None
    """The dataset folder (default: the cache; generated if missing)."""
    env_runners: int = 1
    """Remote EnvRunners (0: sample in the driver)."""
    seed: int = 0
    """Seed of RLlib and of the env runners' resets."""
    interaction_bonus: float = 0.0
    """Added to the follower's reward for each interaction that succeeds (0: none)."""


#: The follower's actions: Household-v0's ids 1 (Forward) .. 16 (Pour), at the centre.
FOLLOWER_ACTIONS = tuple(range(1, 17))
#: Household-v0's first interaction (Pickup); the ones after it are interactions too.
FIRST_INTERACTION = 9
#: The commander's actions.
COMMANDER_ACTIONS = ("nothing", "progress_check", "say_task", "say_next_step")


class SimpleTatc(ParallelEnv):
    """TATC with Box observations and Discrete actions (see the module docstring)."""

    metadata: ClassVar[dict[str, Any]] = {
        "name": "hearth_simple_tatc_v0",
        "render_modes": [],
        "is_parallelizable": True,
    }

    def __init__(
        self,
        size: int = 32,
        max_cycles: int = 64,
        split: str = "valid_unseen",
        commander_info: str = "no_location",
        data: str | None = None,
        interaction_bonus: float = 0.0,
    ) -> None:
        self.interaction_bonus = interaction_bonus
        self.env = hearth.tatc.parallel_env(
            split=split,
            commander_info=commander_info,
            data_path=data,
            width=size,
            height=size,
            observations=["rgb"],
            max_cycles=max_cycles,
        )
        self.max_cycles = max_cycles
        self.possible_agents = list(self.env.possible_agents)
        self.agents: list[str] = []
        self._obs = spaces.Box(0.0, 1.0, (3 * size * size + 3,), np.float32)
        self._act = {
            "commander": spaces.Discrete(len(COMMANDER_ACTIONS)),
            "follower": spaces.Discrete(len(FOLLOWER_ACTIONS)),
        }
        self._last_check: dict[str, Any] | None = None
        self._commander_info: dict[str, Any] = {}
        self._cycle = 0

    def observation_space(self, agent: str) -> spaces.Space:
        """The flattened frame and three numbers (one cached object, as PettingZoo asks)."""
        return self._obs

    def action_space(self, agent: str) -> spaces.Space:
        """``Discrete`` actions of the agent (a cached object)."""
        return self._act[agent]

    def _observe(self, obs: dict[str, Any], infos: dict[str, Any]) -> dict[str, np.ndarray]:
        c = self._commander_info = infos["commander"]
        progress = c["goal_satisfied"] / c["goal_total"] if c["goal_total"] else 0.0
        frame = next(iter(obs.values()))["rgb"].astype(np.float32).ravel() / 255.0
        out = {}
        for a in obs:
            extra = [progress, float(bool(infos[a]["heard"])), self._cycle / self.max_cycles]
            out[a] = np.concatenate([frame, np.asarray(extra, np.float32)]).clip(0.0, 1.0)
        return out

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """A new TATC instance (drawn from the seed)."""
        obs, infos = self.env.reset(seed=seed, options=options)
        self.agents = list(self.env.agents)
        self._last_check = None
        self._cycle = 0
        return self._observe(obs, infos), {a: {} for a in self.agents}

    def _commander(self, k: int, info: dict[str, Any]) -> dict[str, Any]:
        name = COMMANDER_ACTIONS[k]
        if name == "progress_check":
            return {"kind": 2}
        if name == "say_task":
            return {"kind": 1, "text": info["task_description"]}
        if name == "say_next_step" and self._last_check is not None:
            for sub in self._last_check["subgoals"]:
                for step in sub["steps"]:
                    if not step["done"]:
                        return {"kind": 1, "text": step["description"]}
        return {"kind": 0}

    def step(self, actions: dict[str, Any]) -> tuple[dict[str, Any], ...]:
        """One cycle: the commander's and the follower's actions by index."""
        follower = FOLLOWER_ACTIONS[int(actions["follower"])]
        obs, rewards, terms, truncs, infos = self.env.step(
            {
                "commander": self._commander(int(actions["commander"]), self._commander_info),
                "follower": {"action": follower, "point": (0.5, 0.5)},
            }
        )
        oracle = infos["commander"]["oracle"]
        if oracle is not None and oracle["call"] == "progress_check" and "result" in oracle:
            self._last_check = oracle["result"]
        if follower >= FIRST_INTERACTION and infos["follower"]["action_success"]:
            rewards["follower"] += self.interaction_bonus
        self._cycle += 1
        self.agents = list(self.env.agents)
        metrics = {a: {k: v for k, v in infos[a].items() if k == "metrics"} for a in obs}
        return self._observe(obs, infos), rewards, terms, truncs, metrics

    def close(self) -> None:
        """Closes the TATC env."""
        self.env.close()


def parse_args(argv: list[str] | None = None) -> Args:
    """The :class:`Args` from the command line."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    for f in dataclasses.fields(Args):
        kind = {"int": int, "float": float}.get(str(f.type), str)
        p.add_argument(f"--{f.name.replace('_', '-')}", type=kind, default=f.default)
    return Args(**vars(p.parse_args(argv)))


def main(argv: list[str] | None = None) -> dict[str, Any]:
    """Trains and prints one line per iteration; returns the last result's numbers."""
    args = parse_args(argv)
    import ray
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.rllib.core.rl_module.default_model_config import DefaultModelConfig
    from ray.rllib.core.rl_module.multi_rl_module import MultiRLModuleSpec
    from ray.rllib.core.rl_module.rl_module import RLModuleSpec
    from ray.rllib.env.wrappers.pettingzoo_env import ParallelPettingZooEnv
    from ray.tune.registry import register_env

    env_config = {
        "size": args.size,
        "max_cycles": args.max_cycles,
        "split": args.split,
        "commander_info": args.commander_info,
        "data": args.data,
        "interaction_bonus": args.interaction_bonus,
    }
    register_env("hearth_simple_tatc", lambda cfg: ParallelPettingZooEnv(SimpleTatc(**cfg)))
    ray.init(include_dashboard=False, logging_level="warning")
    config = (
        PPOConfig()
        .environment("hearth_simple_tatc", env_config=env_config)
        .env_runners(num_env_runners=args.env_runners, num_envs_per_env_runner=1)
        .multi_agent(
            policies={"commander", "follower"},
            policy_mapping_fn=lambda agent_id, episode, **kwargs: agent_id,
        )
        .rl_module(
            rl_module_spec=MultiRLModuleSpec(
                rl_module_specs={"commander": RLModuleSpec(), "follower": RLModuleSpec()}
            ),
            model_config=DefaultModelConfig(fcnet_hiddens=[64, 64]),
        )
        .training(
            train_batch_size_per_learner=args.batch,
            minibatch_size=max(args.batch // 4, 32),
            num_epochs=2,
            lr=3e-4,
        )
        .debugging(seed=args.seed)
    )
    algo = config.build_algo()
    t0 = time.monotonic()
    last: dict[str, Any] = {}
    try:
        for i in range(args.iterations):
            r = algo.train()
            runners = r.get("env_runners", {})
            returns = runners.get("agent_episode_returns_mean", {})
            last = {
                "iteration": i + 1,
                "env_steps": int(r.get("num_env_steps_sampled_lifetime", 0)),
                "episodes": int(runners.get("num_episodes_lifetime", 0)),
                "return_mean": runners.get("episode_return_mean", float("nan")),
                "commander_return_mean": returns.get("commander", float("nan")),
                "follower_return_mean": returns.get("follower", float("nan")),
                "episode_len_mean": runners.get("episode_len_mean", float("nan")),
                "seconds": round(time.monotonic() - t0, 1),
            }
            print(
                f"iter {last['iteration']}: {last['env_steps']} env steps, "
                f"{last['episodes']} episodes, return {last['return_mean']:.4f} "
                f"(commander {last['commander_return_mean']:.4f}, "
                f"follower {last['follower_return_mean']:.4f}), mean length "
                f"{last['episode_len_mean']:.1f}, {last['seconds']} s",
                flush=True,
            )
    finally:
        algo.stop()
        ray.shutdown()
    return last


if __name__ == "__main__":
    main()
