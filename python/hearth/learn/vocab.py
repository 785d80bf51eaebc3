"""A word-level dialog vocabulary built from a split's dialogs (saved inside checkpoints).

Words are lower-cased runs of ASCII letters and digits (the rule of :mod:`hearth.text`).
The vocabulary is the four special tokens of :mod:`hearth.text` (``<pad>`` = 0,
``<unk>`` = 1, ``<commander>`` = 2, ``<follower>`` = 3), then ``<start>`` = 4 (the first
token of every encoded dialog, so an empty dialog is never empty), then, sorted, every
word of :func:`hearth.dialog_vocabulary` (the dialog generator's phrase tables) and every
word seen at least ``min_count`` times in the split's dialogs (which adds the typos and
chatter of the recorded games). Being stored word by word in a checkpoint, an encoded
dialog never changes meaning when the core's phrase tables do.
"""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np

from hearth import _core, text
from hearth._core import InvalidOptionError

#: Special tokens, in id order (those of :mod:`hearth.text`, then ``<start>``).
SPECIALS: tuple[str, ...] = (*text.SPECIALS, "<start>")
PAD, UNK, COMMANDER, FOLLOWER, START = range(5)
_WORD = re.compile(r"[a-z0-9]+")


def words(utterance: str) -> list[str]:
    """The words of one utterance (lower-cased ASCII letter and digit runs)."""
    return _WORD.findall(utterance.lower())


class Vocabulary:
    """Token ids of dialog words.

    Args:
        tokens: every token string in id order, starting with :data:`SPECIALS`.
    """

    def __init__(self, tokens: Sequence[str]) -> None:
        tokens = tuple(str(t) for t in tokens)
        if tokens[: len(SPECIALS)] != SPECIALS:
            raise InvalidOptionError(
                f"a vocabulary must start with the special tokens {list(SPECIALS)}"
            )
        if len(set(tokens)) != len(tokens):
            raise InvalidOptionError("a vocabulary must not repeat a token")
        self.tokens = tokens
        self._index = {w: i for i, w in enumerate(tokens)}

    def __len__(self) -> int:
        return len(self.tokens)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Vocabulary) and self.tokens == other.tokens

    def __hash__(self) -> int:
        return hash(self.tokens)

    def __repr__(self) -> str:
        return f"Vocabulary({len(self)} tokens)"

    @classmethod
    def build(cls, dialogs: Iterable[Iterable[Any]], min_count: int = 1) -> Vocabulary:
        """The vocabulary of `dialogs` (each ``[[speaker, text], ...]`` or utterances
        with ``.text``) and of the core's phrase tables.

        Args:
            dialogs: the dialogs to count words in.
            min_count: a dialog word joins when seen at least this often.
        """
        if isinstance(min_count, bool) or not isinstance(min_count, int) or min_count < 1:
            raise InvalidOptionError(f"min_count must be a positive int, got {min_count!r}")
        counts: Counter[str] = Counter()
        for dialog in dialogs:
            for u in dialog:
                counts.update(words(u.text if hasattr(u, "text") else u[1]))
        found = {w for w, n in counts.items() if n >= min_count}
        found.update(w for w in _core.dialog_vocabulary() if _WORD.fullmatch(w))
        return cls(SPECIALS + tuple(sorted(found - set(SPECIALS))))

    @classmethod
    def from_split(cls, split: str = "train", data: Any = None, min_count: int = 1) -> Vocabulary:
        """The vocabulary of a split's game dialogs.

        Args:
            split: the split whose games' dialogs are counted (default "train").
            data: the dataset (a folder, :class:`hearth.data.Dataset` or ``None`` for the
                default one).
            min_count: as :meth:`build`.
        """
        from hearth.learn.demos import open_split

        part = open_split(split, data)
        return cls.build((g.dialog for g in part.instances("games")), min_count)

    def encode(self, dialog: Iterable[Sequence[str]]) -> np.ndarray:
        """Token ids (int64) of ``[[speaker, text], ...]``: ``<start>``, then per utterance
        its speaker token and its words (unknown words are ``<unk>``)."""
        ids = [START]
        for speaker, utterance in dialog:
            ids.append(COMMANDER if speaker == "Commander" else FOLLOWER)
            ids.extend(self._index.get(w, UNK) for w in words(utterance))
        return np.asarray(ids, dtype=np.int64)

    def decode(self, ids: Iterable[int]) -> str:
        """The tokens of `ids`, space-separated (padding dropped)."""
        return " ".join(self.tokens[int(i)] for i in ids if int(i) != PAD)

    def to_dict(self) -> dict[str, Any]:
        """A plain form for checkpoints."""
        return {"tokens": list(self.tokens)}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Vocabulary:
        """The inverse of :meth:`to_dict`."""
        if not isinstance(d, Mapping) or not isinstance(d.get("tokens"), list):
            raise InvalidOptionError("not a saved vocabulary (expected {'tokens': [...]})")
        return cls(d["tokens"])


__all__ = ["COMMANDER", "FOLLOWER", "PAD", "SPECIALS", "START", "UNK", "Vocabulary", "words"]
