"""A stable-baselines3 ``VecEnv`` over the native hearth vector env.

:class:`HearthVecEnv` keeps SB3's conventions: same-step autoreset (``done =
terminated or truncated``; the final observation in ``infos[i]["terminal_observation"]``,
``infos[i]["TimeLimit.truncated"]`` on truncation), ``reset()`` returning only the
observation (reset infos in ``reset_infos``), seeds and options from ``seed()`` /
``set_options()`` applied at the next reset, and ``env_method("action_masks")`` for
sb3-contrib's ``MaskablePPO``. Actions are the flat view of
:class:`hearth.wrappers.FlatActions`; observations are the env's Dict plus the
``"dialog"`` tokens of :class:`hearth.wrappers.DialogTokens` when ``dialog_length`` is set.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode
from stable_baselines3.common.logger import Logger
from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvIndices

from hearth._core import InvalidOptionError
from hearth.envs.vector import INFO_KEYS, HearthVectorEnv
from hearth.text import tokenize, vocabulary


class HearthVecEnv(VecEnv):
    """SB3 vector env of ``num_envs`` hearth envs (``env_id``'s native vector env)."""

    def __init__(
        self,
        env_id: str = "hearth/Pickup-v0",
        num_envs: int = 4,
        k: int = 8,
        dialog_length: int | None = None,
        **kwargs: Any,
    ) -> None:
        spec = gym.spec(env_id)
        if spec.vector_entry_point is None:
            raise InvalidOptionError(f"{env_id} has no native vector env")
        creator = gym.envs.registration.load_env_creator(spec.vector_entry_point)
        venv = creator(
            num_envs=num_envs,
            target_slots=k,
            autoreset_mode=AutoresetMode.SAME_STEP,
            **{**spec.kwargs, **kwargs},
        )
        if not isinstance(venv, HearthVectorEnv):
            raise InvalidOptionError(f"{env_id}'s vector env is not a hearth vector env")
        self.venv = venv
        self.dialog_length = dialog_length
        obs_space = venv.single_observation_space
        if dialog_length:
            obs_space = spaces.Dict(
                {
                    **obs_space.spaces,
                    "dialog": spaces.Box(
                        0, len(vocabulary()) - 1, shape=(dialog_length,), dtype=np.int64
                    ),
                }
            )
        super().__init__(num_envs, obs_space, venv.single_action_space)
        self._tokens = np.zeros((num_envs, dialog_length or 0), dtype=np.int64)
        self._actions: np.ndarray | None = None

    def _retokenize(self, which: Sequence[int]) -> None:
        for i in which:
            self._tokens[i] = tokenize(self.venv.env_info(i)["dialog"], self.dialog_length or 0)

    def _with_tokens(self, obs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        if self.dialog_length:
            obs = {**obs, "dialog": self._tokens.copy()}
        return obs

    def reset(self) -> dict[str, np.ndarray]:
        """Resets every env (with the seeds/options set since the last reset)."""
        seeds = self._seeds if any(s is not None for s in self._seeds) else None
        options = self._options[0] if self._options and self._options[0] else None
        obs, info = self.venv.reset(seed=seeds, options=options)
        self._reset_seeds()
        self._reset_options()
        if self.dialog_length:
            self._retokenize(range(self.num_envs))
        self.reset_infos = [{k: info[k][i] for k in INFO_KEYS} for i in range(self.num_envs)]
        return self._with_tokens(obs)

    def step_async(self, actions: np.ndarray) -> None:
        """Stores the actions."""
        self._actions = np.asarray(actions).reshape(self.num_envs).astype(np.int64)

    def step_wait(self) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray, list[dict]]:
        """Steps; finished envs are reset in the same step."""
        obs, reward, terminated, truncated, info = self.venv.step(self._actions)
        dones = terminated | truncated
        infos: list[dict[str, Any]] = []
        final_obs = info.get("final_obs")
        ended = np.flatnonzero(dones).tolist()
        old_tokens = self._tokens.copy()
        if self.dialog_length and ended:
            self._retokenize(ended)
        for i in range(self.num_envs):
            if dones[i]:
                final = dict(final_obs[i])
                if self.dialog_length:
                    final["dialog"] = old_tokens[i].copy()
                d = dict(info["final_info"][i])
                d["terminal_observation"] = final
                d["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
            else:
                d = {k: info[k][i] for k in INFO_KEYS}
            infos.append(d)
        return self._with_tokens(obs), reward.astype(np.float32), dones, infos

    def action_masks(self) -> np.ndarray:
        """(num_envs, n) bool masks of the flat actions."""
        return self.venv.action_masks()

    def close(self) -> None:
        """Closes the native vector env."""
        self.venv.close()

    def _indices(self, indices: VecEnvIndices) -> list[int]:
        if indices is None:
            return list(range(self.num_envs))
        if isinstance(indices, int):
            return [indices]
        return list(indices)

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """Attributes of the vector env (the same for every index); AttributeError if none."""
        value = getattr(self, attr_name) if hasattr(self, attr_name) else None
        if value is None:
            value = getattr(self.venv, attr_name)
        return [value for _ in self._indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        """Sets an attribute on the vector env."""
        setattr(self.venv, attr_name, value)

    def env_method(
        self, method_name: str, *method_args: Any, indices: VecEnvIndices = None, **kwargs: Any
    ) -> list[Any]:
        """``env_method("action_masks")`` gives one mask row per env; ``env_info`` per env."""
        idx = self._indices(indices)
        if method_name == "action_masks":
            masks = self.action_masks()
            return [masks[i] for i in idx]
        if method_name == "env_info":
            return [self.venv.env_info(i) for i in idx]
        raise AttributeError(f"HearthVecEnv has no per-env method {method_name!r}")

    def env_is_wrapped(self, wrapper_class: type, indices: VecEnvIndices = None) -> list[bool]:
        """No per-env Gymnasium wrappers exist."""
        return [False for _ in self._indices(indices)]


def quiet_logger() -> Logger:
    """An SB3 logger that writes nothing anywhere. SB3's default logger of a
    ``verbose=0`` model still makes an empty ``SB3-<date>`` folder in the temp
    directory on every ``learn()``; ``model.set_logger(quiet_logger())`` makes none."""
    return Logger(folder=None, output_formats=[])
