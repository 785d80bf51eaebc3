"""Imitation learning on hearth: replayed demonstrations, a dialog vocabulary,
checkpoints, and the Episodic Transformer (E.T.) baseline as a :class:`hearth.Policy`.

- :class:`Demonstrations` (:mod:`hearth.learn.demos`): EDH / TfD instances of a split
  with their recorded games replayed in the simulator (frames at any size, actions,
  targets, subgoals); :func:`fewshot_subset` draws N games per family.
- :class:`Vocabulary` (:mod:`hearth.learn.vocab`): word-level dialog tokens.
- :func:`save_checkpoint` / :func:`load_checkpoint` (:mod:`hearth.learn.checkpoint`):
  one file with the weights and a manifest tied to the dataset it was trained on.
- :class:`ETPolicy` and :func:`load_policy` (:mod:`hearth.learn.et`): the E.T. agent;
  ``load_policy()`` loads the checkpoint shipped in ``hearth/learn/weights``.

Torch is imported only by the parts that need it (importing :mod:`hearth` never does);
train with ``python -m hearth.train.et``.
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "Demonstrations": "hearth.learn.demos",
    "GameReplay": "hearth.learn.demos",
    "fewshot_subset": "hearth.learn.demos",
    "manifest_sha256": "hearth.learn.demos",
    "Vocabulary": "hearth.learn.vocab",
    "Checkpoint": "hearth.learn.checkpoint",
    "CheckpointError": "hearth.learn.checkpoint",
    "load_checkpoint": "hearth.learn.checkpoint",
    "save_checkpoint": "hearth.learn.checkpoint",
    "ETConfig": "hearth.learn.et",
    "ETModel": "hearth.learn.et",
    "ETPolicy": "hearth.learn.et",
    "load_policy": "hearth.learn.et",
}


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'hearth.learn' has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)


def __dir__() -> list[str]:
    return sorted([*globals(), *_EXPORTS])


__all__ = sorted(_EXPORTS)
