"""Dialog tokenisation with a fixed vocabulary (no downloads).

The vocabulary is :func:`hearth.dialog_vocabulary` (every word of the dialog
generator's phrase tables, task statements and object names) after four special
tokens: ``<pad>`` = 0, ``<unk>`` = 1, ``<commander>`` = 2, ``<follower>`` = 3.
A dialog becomes, per utterance, its speaker token followed by its words
(lower-cased runs of ASCII letters and digits), cut or padded to a fixed length.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Sequence

import numpy as np

from hearth._core import dialog_vocabulary

SPECIALS = ("<pad>", "<unk>", "<commander>", "<follower>")
PAD, UNK, COMMANDER, FOLLOWER = range(4)
_WORD = re.compile(r"[a-z0-9]+")


@functools.lru_cache(maxsize=1)
def vocabulary() -> tuple[str, ...]:
    """The token strings in id order."""
    return SPECIALS + tuple(dialog_vocabulary())


@functools.lru_cache(maxsize=1)
def _index() -> dict[str, int]:
    return {w: i for i, w in enumerate(vocabulary())}


def tokenize(dialog: Sequence[Sequence[str]], length: int) -> np.ndarray:
    """Token ids (int64, shape ``(length,)``) of ``[[speaker, text], ...]``."""
    index = _index()
    ids: list[int] = []
    for speaker, text in dialog:
        ids.append(COMMANDER if speaker == "Commander" else FOLLOWER)
        ids.extend(index.get(w, UNK) for w in _WORD.findall(text.lower()))
        if len(ids) >= length:
            break
    out = np.zeros(length, dtype=np.int64)
    n = min(length, len(ids))
    out[:n] = ids[:n]
    return out


def detokenize(ids: Sequence[int]) -> str:
    """The words of token ids (padding dropped)."""
    vocab = vocabulary()
    return " ".join(vocab[i] for i in ids if i != PAD)
