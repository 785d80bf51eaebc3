"""E.T. (Episodic Transformer), the TEACh baseline, in PyTorch, and :class:`ETPolicy`.

The model is a transformer encoder over one sequence per episode window:

``[dialog tokens; past actions; frames t0..t; previous actions t0..t]``

- dialog tokens: ``<start>``, then per utterance the speaker and its words
  (:class:`~hearth.learn.vocab.Vocabulary`); a long dialog keeps its first
  ``dialog_head`` tokens (the task statement) and its most recent ones, ``max_dialog`` in
  all;
- past actions: the actions before the window (EDH's history actions, then the agent's
  own older actions), the last ``max_history`` of them, each an action embedding plus
  the embedding of its target object class; no frames, because the benchmark envs give
  a policy none for the history (train and evaluation see the same inputs);
- frames: the egocentric RGB views of the window (at most ``max_steps``), each encoded
  by a small CNN trained from scratch;
- previous actions: for frame ``i`` the action taken before it (a start token for the
  window's first frame).

The context (dialog and past actions) attends to itself; frame ``i`` and previous action
``i`` attend to the context and to frames and actions up to ``i`` (causal over time). The
output at frame ``i`` predicts action ``i`` (18 classes, the env's 17 and ``Text``;
``Text`` never occurs in the demonstrations and is never chosen) and, for interactions,
the target object class (the 116 types of :func:`hearth.object_types`).

Training uses teacher forcing (``python -m hearth.train.et``). TfD games longer than
``max_steps`` are cut into windows of ``max_steps`` frames whose earlier actions join the
past actions. At evaluation a window grows a step at a time (computed incrementally
against cached keys and values, equal to the full forward pass) up to ``max_steps``
frames, then restarts on its most recent ``max_steps // 2`` frames, the older actions
joining the past actions.

:class:`ETPolicy` turns predictions into env actions: the most likely action (never
``Text``); for an interaction, the most likely target class that is visible in
``obs["semantic"]`` among the ``class_topk`` best, clicked at the pixel of its largest
connected region nearest that region's centroid; when none of them is visible, the most
likely navigation action instead.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
import torch
from torch import nn

from hearth import _core
from hearth._core import InvalidOptionError
from hearth.learn import checkpoint as ckpt
from hearth.learn.demos import INTERACTIONS, NO_CLASS, STOP, TEXT, class_id
from hearth.learn.vocab import PAD, Vocabulary

#: Actions the model predicts: the env's 17 and ``Text``.
NUM_ACTIONS = 18
#: Navigation actions (Forward .. Pan Right): the fallback when no target is visible.
NAVIGATION = range(1, 9)
#: The shipped checkpoint (E.T. trained on EDH train of the default dataset).
DEFAULT_WEIGHTS = Path(__file__).parent / "weights" / "et_edh.pt"
#: Ignored target value of the losses.
IGNORE = -100


def num_classes() -> int:
    """Object classes (the core's object types)."""
    return len(_core.object_types())


@dataclass(frozen=True)
class ETConfig:
    """The model's shape.

    Args:
        vocab_size: dialog vocabulary size.
        size: frame side in pixels (the policy's ``observation_size``).
        d_model: embedding width.
        layers: transformer encoder layers.
        heads: attention heads.
        ff: feed-forward width.
        dropout: dropout on the inputs and in the encoder (not on attention weights).
        max_dialog: dialog tokens kept.
        dialog_head: of those, the first ones always kept (the task statement).
        max_history: past actions kept.
        max_steps: frames per window.
        cnn_channels: channels of the four stride-2 convolutions of the frame encoder.
        n_actions: action classes (18).
        n_classes: object classes (116).
    """

    vocab_size: int
    size: int = 64
    d_model: int = 128
    layers: int = 2
    heads: int = 4
    ff: int = 256
    dropout: float = 0.1
    max_dialog: int = 192
    dialog_head: int = 32
    max_history: int = 64
    max_steps: int = 128
    cnn_channels: tuple[int, ...] = (16, 32, 64, 64)
    n_actions: int = NUM_ACTIONS
    n_classes: int = 116

    def __post_init__(self) -> None:
        for name in ("vocab_size", "size", "d_model", "layers", "heads", "ff"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise InvalidOptionError(f"ETConfig.{name} must be a positive int, got {v!r}")
        for name in ("max_dialog", "max_history", "max_steps"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise InvalidOptionError(f"ETConfig.{name} must be a positive int, got {v!r}")
        if self.d_model % self.heads:
            raise InvalidOptionError(
                f"ETConfig.d_model ({self.d_model}) must be a multiple of heads ({self.heads})"
            )
        if not 0 <= self.dialog_head < self.max_dialog:
            raise InvalidOptionError("ETConfig.dialog_head must be in 0..max_dialog-1")
        if len(self.cnn_channels) != 4 or self.size % 16:
            raise InvalidOptionError(
                "ETConfig: the frame encoder has 4 stride-2 convolutions: cnn_channels needs "
                f"4 entries and size a multiple of 16 (got {self.cnn_channels}, {self.size})"
            )
        if not 0.0 <= self.dropout < 1.0:
            raise InvalidOptionError(f"ETConfig.dropout must be in [0, 1), got {self.dropout}")

    def to_dict(self) -> dict[str, Any]:
        """Plain values for a checkpoint."""
        d = dataclasses.asdict(self)
        d["cnn_channels"] = list(self.cnn_channels)
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> ETConfig:
        """The inverse of :meth:`to_dict` (unknown keys are an error)."""
        names = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(d) - names)
        if unknown:
            raise InvalidOptionError(
                f"unknown ETConfig keys {unknown}: allowed are {sorted(names)}"
            )
        kw = dict(d)
        if "cnn_channels" in kw:
            kw["cnn_channels"] = tuple(int(c) for c in kw["cnn_channels"])
        return cls(**kw)


class FrameEncoder(nn.Module):
    """A small CNN: uint8 ``[N, S, S, 3]`` frames to ``[N, d]`` embeddings."""

    def __init__(self, size: int, channels: Sequence[int], d_model: int) -> None:
        super().__init__()
        c1, c2, c3, c4 = channels
        self.net = nn.Sequential(
            nn.Conv2d(3, c1, 5, 2, 2),
            nn.ReLU(),
            nn.Conv2d(c1, c2, 3, 2, 1),
            nn.ReLU(),
            nn.Conv2d(c2, c3, 3, 2, 1),
            nn.ReLU(),
            nn.Conv2d(c3, c4, 3, 2, 1),
            nn.ReLU(),
            nn.Flatten(),
            nn.Linear(c4 * (size // 16) ** 2, d_model),
        )

    def forward(self, frames: torch.Tensor) -> torch.Tensor:
        """Embeddings of uint8 HWC frames."""
        x = frames.permute(0, 3, 1, 2).float().div(255.0).sub(0.5)
        return self.net(x)


class ETModel(nn.Module):
    """The Episodic Transformer (see the module docs).

    Args:
        config: its shape.
    """

    def __init__(self, config: ETConfig) -> None:
        super().__init__()
        self.config = config
        d = config.d_model
        self.word = nn.Embedding(config.vocab_size, d, padding_idx=PAD)
        self.action = nn.Embedding(config.n_actions + 1, d)  # + the start token
        self.object = nn.Embedding(config.n_classes + 1, d)  # + "no target"
        self.kind = nn.Embedding(4, d)  # dialog, past action, frame, previous action
        self.pos_dialog = nn.Embedding(config.max_dialog, d)
        self.pos_history = nn.Embedding(config.max_history, d)
        self.pos_step = nn.Embedding(config.max_steps, d)
        self.frames = FrameEncoder(config.size, config.cnn_channels, d)
        self.norm_in = nn.LayerNorm(d)
        self.drop = nn.Dropout(config.dropout)
        layer = nn.TransformerEncoderLayer(
            d, config.heads, config.ff, config.dropout, batch_first=True, norm_first=True
        )
        # No dropout on the attention weights: on a CPU it costs as much as the attention.
        layer.self_attn.dropout = 0.0
        self.encoder = nn.TransformerEncoder(
            layer, config.layers, enable_nested_tensor=False, norm=nn.LayerNorm(d)
        )
        self.action_head = nn.Linear(d, config.n_actions)
        self.class_head = nn.Linear(d, config.n_classes)

    @property
    def start_action(self) -> int:
        """The previous-action id of a window's first frame."""
        return self.config.n_actions

    @property
    def no_class(self) -> int:
        """The class id of "no target" in the inputs."""
        return self.config.n_classes

    def _act_embed(self, actions: torch.Tensor, classes: torch.Tensor) -> torch.Tensor:
        return self.action(actions) + self.object(classes)

    def encode_frames(self, frames: torch.Tensor) -> torch.Tensor:
        """CNN embeddings ``[N, d]`` of uint8 frames ``[N, S, S, 3]``."""
        return self.frames(frames)

    @staticmethod
    def _mask(ctx: int, steps: int, device: torch.device) -> torch.Tensor:
        total = ctx + 2 * steps
        mask = torch.zeros(total, total, dtype=torch.bool, device=device)
        mask[:ctx, ctx:] = True
        causal = torch.ones(steps, steps, dtype=torch.bool, device=device).triu(1)
        f, a = ctx, ctx + steps
        for rows in (slice(f, f + steps), slice(a, a + steps)):
            mask[rows, f : f + steps] = causal
            mask[rows, a : a + steps] = causal
        return mask

    def forward(
        self, batch: Mapping[str, torch.Tensor], frame_embeddings: torch.Tensor | None = None
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Action logits ``[B, T, n_actions]`` and class logits ``[B, T, n_classes]``.

        Args:
            batch: a batch from :func:`collate` (``frames`` may be left out when
                `frame_embeddings` is given).
            frame_embeddings: precomputed ``[B, T, d]`` frame embeddings.
        """
        dialog, steps_mask = batch["dialog"], batch["step_mask"]
        b, t = steps_mask.shape
        dev = dialog.device
        k = self.kind.weight
        x_d = self.word(dialog) + self.pos_dialog(torch.arange(dialog.shape[1], device=dev)) + k[0]
        h = batch["history_actions"].shape[1]
        x_h = (
            self._act_embed(batch["history_actions"], batch["history_classes"])
            + self.pos_history(torch.arange(h, device=dev))
            + k[1]
        )
        if frame_embeddings is None:
            emb = self.encode_frames(batch["frames"][steps_mask])
            frame_embeddings = emb.new_zeros(b, t, emb.shape[-1])
            frame_embeddings[steps_mask] = emb
        pos = self.pos_step(torch.arange(t, device=dev))
        x_f = frame_embeddings + pos + k[2]
        x_a = self._act_embed(batch["prev_actions"], batch["prev_classes"]) + pos + k[3]
        x = self.drop(self.norm_in(torch.cat([x_d, x_h, x_f, x_a], dim=1)))
        pad = torch.cat([dialog == PAD, ~batch["history_mask"], ~steps_mask, ~steps_mask], dim=1)
        ctx = dialog.shape[1] + h
        out = self.encoder(x, mask=self._mask(ctx, t, dev), src_key_padding_mask=pad)
        y = out[:, ctx : ctx + t]
        return self.action_head(y), self.class_head(y)

    # -- incremental inference ---------------------------------------------------
    #
    # Context tokens never attend to steps, and step i attends only to the context and
    # steps <= i, so a token's layer outputs never change once computed: an episode
    # window can be extended two tokens at a time against cached keys and values, with
    # the same result as :meth:`forward` on the whole window.

    def _layer_kv(self, layer: nn.TransformerEncoderLayer, x: torch.Tensor) -> tuple[Any, ...]:
        d = self.config.d_model
        h = self.config.heads
        q, k, v = nn.functional.linear(
            layer.norm1(x), layer.self_attn.in_proj_weight, layer.self_attn.in_proj_bias
        ).split(d, dim=-1)
        shape = (x.shape[0], h, d // h)
        return (
            q.view(shape).transpose(0, 1),
            k.view(shape).transpose(0, 1),
            v.view(shape).transpose(0, 1),
        )

    def _layer_step(
        self,
        layer: nn.TransformerEncoderLayer,
        x: torch.Tensor,
        cache: list[torch.Tensor],
        mask: torch.Tensor | None = None,
    ) -> torch.Tensor:
        q, k, v = self._layer_kv(layer, x)
        keys = torch.cat([cache[0], k], dim=1) if cache else k
        values = torch.cat([cache[1], v], dim=1) if cache else v
        cache[:] = [keys, values]
        att = nn.functional.scaled_dot_product_attention(q, keys, values, attn_mask=mask)
        att = att.transpose(0, 1).reshape(x.shape[0], self.config.d_model)
        x = x + layer.self_attn.out_proj(att)
        return x + layer.linear2(layer.activation(layer.linear1(layer.norm2(x))))

    def start_window(
        self, dialog: torch.Tensor, actions: torch.Tensor, classes: torch.Tensor
    ) -> list[list[torch.Tensor]]:
        """The per-layer key/value cache of a window's context (eval mode only).

        Args:
            dialog: ``[Ld]`` token ids (no padding).
            actions: ``[H]`` past action ids (may be empty).
            classes: ``[H]`` their input class ids.
        """
        if self.training:
            raise InvalidOptionError("incremental inference needs model.eval()")
        dev = dialog.device
        k = self.kind.weight
        x = self.word(dialog) + self.pos_dialog(torch.arange(len(dialog), device=dev)) + k[0]
        if len(actions):
            x_h = (
                self._act_embed(actions, classes)
                + self.pos_history(torch.arange(len(actions), device=dev))
                + k[1]
            )
            x = torch.cat([x, x_h])
        x = self.norm_in(x)
        caches: list[list[torch.Tensor]] = []
        for layer in self.encoder.layers:
            cache: list[torch.Tensor] = []
            x = self._layer_step(layer, x, cache)
            caches.append(cache)
        return caches

    def extend_window(
        self,
        caches: list[list[torch.Tensor]],
        frame_embedding: torch.Tensor,
        prev_action: int,
        prev_class: int,
        position: int,
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Adds step `position` (its frame embedding ``[d]`` and previous action) to a
        window cache; returns its action and class logits."""
        dev = frame_embedding.device
        k = self.kind.weight
        pos = self.pos_step(torch.tensor(position, device=dev))
        a = torch.tensor(prev_action, device=dev)
        c = torch.tensor(prev_class, device=dev)
        x = torch.stack([frame_embedding + pos + k[2], self._act_embed(a, c) + pos + k[3]])
        x = self.norm_in(x)
        for layer, cache in zip(self.encoder.layers, caches, strict=True):
            x = self._layer_step(layer, x, cache)
        y = self.encoder.norm(x[0])
        return self.action_head(y), self.class_head(y)


# ---------------------------------------------------------------------------
# Samples and batches


def cut_dialog(tokens: np.ndarray, config: ETConfig) -> np.ndarray:
    """The dialog tokens the model sees: all of them, or the first ``dialog_head`` and the
    last ``max_dialog - dialog_head``."""
    if len(tokens) <= config.max_dialog:
        return tokens
    tail = config.max_dialog - config.dialog_head
    return np.concatenate([tokens[: config.dialog_head], tokens[len(tokens) - tail :]])


def _input_classes(classes: np.ndarray, config: ETConfig) -> np.ndarray:
    c = np.asarray(classes, dtype=np.int64)
    return np.where(c < 0, config.n_classes, c)


def windows(item: Mapping[str, Any], config: ETConfig) -> list[dict[str, np.ndarray]]:
    """Training samples of one demonstration item: windows of at most ``max_steps``
    frames (one for EDH, whose segments are shorter)."""
    t = len(item["actions"])
    out = []
    acts, classes = item["actions"], item["classes"]
    in_classes = _input_classes(classes, config)
    hist_a, hist_c = item["history_actions"], _input_classes(item["history_classes"], config)
    dialog = cut_dialog(item["dialog_tokens"], config)
    for s in range(0, t, config.max_steps):
        e = min(t, s + config.max_steps)
        past_a = np.concatenate([hist_a, acts[:s]])[-config.max_history :]
        past_c = np.concatenate([hist_c, in_classes[:s]])[-config.max_history :]
        prev_a = np.concatenate([[config.n_actions], acts[s : e - 1]])
        prev_c = np.concatenate([[config.n_classes], in_classes[s : e - 1]])
        target_c = np.where(
            np.isin(acts[s:e], list(INTERACTIONS)) & (classes[s:e] >= 0), classes[s:e], IGNORE
        )
        out.append(
            {
                "dialog": dialog.astype(np.int64),
                "history_actions": past_a.astype(np.int64),
                "history_classes": past_c.astype(np.int64),
                "frames": np.asarray(item["rgb"][s:e]),
                "prev_actions": prev_a.astype(np.int64),
                "prev_classes": prev_c.astype(np.int64),
                "target_actions": np.asarray(acts[s:e], dtype=np.int64),
                "target_classes": target_c.astype(np.int64),
            }
        )
    return out


def collate(samples: Sequence[Mapping[str, np.ndarray]]) -> dict[str, torch.Tensor]:
    """Pads samples from :func:`windows` into one batch of tensors."""
    b = len(samples)
    ld = max(len(s["dialog"]) for s in samples)
    lh = max(1, max(len(s["history_actions"]) for s in samples))
    t = max(len(s["target_actions"]) for s in samples)
    size = samples[0]["frames"].shape[1:]
    out = {
        "dialog": torch.zeros(b, ld, dtype=torch.long),
        "history_actions": torch.zeros(b, lh, dtype=torch.long),
        "history_classes": torch.zeros(b, lh, dtype=torch.long),
        "history_mask": torch.zeros(b, lh, dtype=torch.bool),
        "frames": torch.zeros(b, t, *size, dtype=torch.uint8),
        "step_mask": torch.zeros(b, t, dtype=torch.bool),
        "prev_actions": torch.zeros(b, t, dtype=torch.long),
        "prev_classes": torch.zeros(b, t, dtype=torch.long),
        "target_actions": torch.full((b, t), IGNORE, dtype=torch.long),
        "target_classes": torch.full((b, t), IGNORE, dtype=torch.long),
    }
    for i, s in enumerate(samples):
        n, h = len(s["target_actions"]), len(s["history_actions"])
        out["dialog"][i, : len(s["dialog"])] = torch.from_numpy(s["dialog"])
        if h:
            out["history_actions"][i, :h] = torch.from_numpy(s["history_actions"])
            out["history_classes"][i, :h] = torch.from_numpy(s["history_classes"])
            out["history_mask"][i, :h] = True
        out["frames"][i, :n] = torch.from_numpy(np.ascontiguousarray(s["frames"]))
        out["step_mask"][i, :n] = True
        for k in ("prev_actions", "prev_classes", "target_actions", "target_classes"):
            out[k][i, :n] = torch.from_numpy(s[k])
    return out


def losses(
    model: ETModel, batch: Mapping[str, torch.Tensor]
) -> tuple[torch.Tensor, dict[str, float]]:
    """The training loss (action + target-class cross-entropy) and its counts."""
    a_logits, c_logits = model(batch)
    ta, tc = batch["target_actions"], batch["target_classes"]
    la = nn.functional.cross_entropy(a_logits.flatten(0, 1), ta.flatten(), ignore_index=IGNORE)
    has_c = bool((tc != IGNORE).any())
    lc = (
        nn.functional.cross_entropy(c_logits.flatten(0, 1), tc.flatten(), ignore_index=IGNORE)
        if has_c
        else a_logits.sum() * 0.0
    )
    with torch.no_grad():
        va, vc, vs = ta != IGNORE, tc != IGNORE, ta == STOP
        pred = a_logits.argmax(-1)
        stats = {
            "steps": int(va.sum()),
            "action_correct": int((pred == ta)[va].sum()),
            "interactions": int(vc.sum()),
            "class_correct": int((c_logits.argmax(-1) == tc)[vc].sum()),
            "stops": int(vs.sum()),
            "stop_correct": int((pred == STOP)[vs].sum()),
        }
    loss = la + lc
    return loss, {"loss": loss.item(), "action_loss": la.item(), **stats}


@torch.no_grad()
def offline_metrics(
    model: ETModel, samples: Sequence[Mapping[str, np.ndarray]], batch_size: int = 16
) -> dict[str, float]:
    """Teacher-forced next-action accuracy (every step, Stop included), target-class
    accuracy (interaction steps with a target) and mean loss over `samples`."""
    was = model.training
    model.eval()
    tot = dict.fromkeys(
        ("steps", "action_correct", "interactions", "class_correct", "stops", "stop_correct"), 0
    )
    loss_sum = 0.0
    order = sorted(range(len(samples)), key=lambda i: len(samples[i]["target_actions"]))
    for k in range(0, len(order), batch_size):
        batch = collate([samples[i] for i in order[k : k + batch_size]])
        loss, st = losses(model, batch)
        loss_sum += float(loss) * st["steps"]
        for key in tot:
            tot[key] += st[key]
    model.train(was)
    return {
        "action_acc": tot["action_correct"] / max(1, tot["steps"]),
        "class_acc": tot["class_correct"] / max(1, tot["interactions"]),
        "stop_acc": tot["stop_correct"] / max(1, tot["stops"]),
        "loss": loss_sum / max(1, tot["steps"]),
        "steps": tot["steps"],
        "interactions": tot["interactions"],
        "episodes": len(samples),
    }


# ---------------------------------------------------------------------------
# Clicking


def largest_region_point(mask: np.ndarray) -> tuple[int, int] | None:
    """(row, col) of the pixel of the largest 4-connected region of `mask` nearest that
    region's centroid, or None for an empty mask."""
    mask = np.asarray(mask, dtype=bool)
    if not mask.any():
        return None
    h, w = mask.shape
    big = np.iinfo(np.int64).max
    labels = np.where(mask, np.arange(h * w, dtype=np.int64).reshape(h, w), big)
    while True:  # min-label propagation until every region holds one label
        new = labels.copy()
        new[1:, :] = np.minimum(new[1:, :], labels[:-1, :])
        new[:-1, :] = np.minimum(new[:-1, :], labels[1:, :])
        new[:, 1:] = np.minimum(new[:, 1:], labels[:, :-1])
        new[:, :-1] = np.minimum(new[:, :-1], labels[:, 1:])
        new = np.where(mask, new, big)
        if np.array_equal(new, labels):
            break
        labels = new
    ids, counts = np.unique(labels[mask], return_counts=True)
    best = ids[np.argmax(counts)]  # ties: the region whose first pixel comes first
    rows, cols = np.nonzero(labels == best)
    cy, cx = rows.mean(), cols.mean()
    j = int(np.argmin((rows - cy) ** 2 + (cols - cx) ** 2))
    return int(rows[j]), int(cols[j])


# ---------------------------------------------------------------------------
# The policy


class ETPolicy:
    """E.T. as a :class:`hearth.Policy`: ``act(obs, info) -> {"action", "point"}``.

    Args:
        model: the trained model.
        vocabulary: its dialog vocabulary.
        class_topk: how many of the most likely target classes may be clicked (the most
            likely visible one is); none visible means a navigation action instead.
        manifest: the checkpoint manifest it came from (kept for reference).
    """

    #: The observation keys it needs (make the env with these).
    required_observations: ClassVar[tuple[str, ...]] = ("rgb", "semantic")

    def __init__(
        self,
        model: ETModel,
        vocabulary: Vocabulary,
        class_topk: int = 5,
        manifest: Mapping[str, Any] | None = None,
    ) -> None:
        if len(vocabulary) != model.config.vocab_size:
            raise InvalidOptionError(
                f"the vocabulary has {len(vocabulary)} tokens, the model {model.config.vocab_size}"
            )
        if isinstance(class_topk, bool) or not isinstance(class_topk, int) or class_topk < 1:
            raise InvalidOptionError(f"class_topk must be a positive int, got {class_topk!r}")
        self.model = model.eval()
        self.vocabulary = vocabulary
        self.class_topk = class_topk
        self.manifest = dict(manifest or {})
        self.reset()

    def __repr__(self) -> str:
        c = self.model.config
        return (
            f"ETPolicy(size={c.size}, d_model={c.d_model}, layers={c.layers}, vocab={c.vocab_size})"
        )

    @property
    def observation_size(self) -> int:
        """The frame side it was trained on (make the env with this width and height)."""
        return self.model.config.size

    @classmethod
    def load(
        cls,
        path: str | Path,
        data: Any = None,
        *,
        check_dataset: bool = True,
        class_topk: int = 5,
    ) -> ETPolicy:
        """The policy of a checkpoint written by ``python -m hearth.train.et``.

        Args:
            path: the checkpoint file.
            data: the dataset in use (see :func:`hearth.learn.load_checkpoint`).
            check_dataset: refuse weights trained on another dataset.
            class_topk: as the constructor.
        """
        c = ckpt.load_checkpoint(path, data, check_dataset=check_dataset)
        if c.kind != "et":
            raise ckpt.CheckpointError(f"{path}: a {c.kind!r} checkpoint, not an E.T. one")
        try:
            config = ETConfig.from_dict(c.model_config)
            model = ETModel(config)
            model.load_state_dict(c.state_dict)
        except (InvalidOptionError, RuntimeError, TypeError) as e:
            raise ckpt.CheckpointError(f"{path}: the weights do not fit the model ({e})") from None
        return cls(model, c.vocabulary("dialog"), class_topk=class_topk, manifest=c.manifest)

    def reset(self, seed: int | None = None) -> None:
        """Forgets the episode.

        Args:
            seed: accepted for the evaluator's per-instance seeding; E.T. acts
                deterministically, so it is not used.
        """
        del seed
        self._started = False
        self._dialog_key: Any = None
        self._heard: list[tuple[str, str]] = []
        self._dialog = np.zeros(1, dtype=np.int64)
        self._past: list[tuple[int, int]] = []  # (action, input class) before the episode
        self._own: list[tuple[int, int]] = []  # the episode's actions
        self._frames: list[torch.Tensor] = []  # CNN embeddings of the episode's frames
        self._start_at = 0  # the window's first frame
        self._cache: list[list[torch.Tensor]] | None = None

    def _start(self, info: Mapping[str, Any]) -> None:
        no = self.model.no_class
        past = []
        for a in (info.get("history") or {}).get("actions", []):
            act = int(a[0])
            if act == TEXT or not 0 <= act < NUM_ACTIONS:
                continue
            c = class_id(a[5] if len(a) > 5 else None) if act in INTERACTIONS else NO_CLASS
            past.append((act, no if c < 0 else c))
        self._past = past
        self._started = True

    def _set_dialog(self, info: Mapping[str, Any]) -> bool:
        # TATC: what the commander says joins the dialog as Commander turns.
        self._heard.extend(("Commander", str(t)) for t in info.get("heard") or [])
        dialog = info.get("dialog") or []
        key = tuple((str(s), str(t)) for s, t in dialog) + tuple(self._heard)
        if key == self._dialog_key:
            return False
        self._dialog_key = key
        self._dialog = cut_dialog(self.vocabulary.encode(key), self.model.config)
        return True

    def _check_obs(self, obs: Mapping[str, np.ndarray]) -> np.ndarray:
        missing = [k for k in self.required_observations if k not in obs]
        if missing:
            raise InvalidOptionError(
                f"ETPolicy needs the observations {list(self.required_observations)}; missing "
                f"{missing}: make the env with observations={list(self.required_observations)}"
            )
        rgb = np.asarray(obs["rgb"])
        s = self.observation_size
        if rgb.shape != (s, s, 3) or np.asarray(obs["semantic"]).shape != (s, s):
            raise InvalidOptionError(
                f"ETPolicy was trained on {s} x {s} frames but got rgb {rgb.shape}: make the "
                f"env with width={s}, height={s}"
            )
        return rgb

    def window_batch(self) -> dict[str, torch.Tensor]:
        """The current window as a one-episode batch for :meth:`ETModel.forward` (with
        ``frame_embeddings`` from :meth:`window_embeddings`); for checks."""
        s, n = self._start_at, len(self._frames)
        before = self._window_past(s)
        prev = [(self.model.start_action, self.model.no_class), *self._own[s : n - 1]]
        return {
            "dialog": torch.from_numpy(self._dialog)[None],
            "history_actions": torch.tensor([[a for a, _ in before] or [0]], dtype=torch.long),
            "history_classes": torch.tensor([[c for _, c in before] or [0]], dtype=torch.long),
            "history_mask": torch.tensor([[True] * len(before) or [False]]),
            "step_mask": torch.ones(1, n - s, dtype=torch.bool),
            "prev_actions": torch.tensor([[a for a, _ in prev]], dtype=torch.long),
            "prev_classes": torch.tensor([[c for _, c in prev]], dtype=torch.long),
        }

    def window_embeddings(self) -> torch.Tensor:
        """The current window's frame embeddings ``[1, T, d]``."""
        return torch.stack(self._frames[self._start_at :])[None]

    def _window_past(self, s: int) -> list[tuple[int, int]]:
        return (self._past + self._own[:s])[-self.model.config.max_history :]

    def _restart(self, s: int) -> tuple[torch.Tensor, torch.Tensor]:
        """Starts the window at frame `s` and feeds it every frame from there on."""
        self._start_at = s
        past = self._window_past(s)
        self._cache = self.model.start_window(
            torch.from_numpy(self._dialog),
            torch.tensor([a for a, _ in past], dtype=torch.long),
            torch.tensor([c for _, c in past], dtype=torch.long),
        )
        out: tuple[torch.Tensor, torch.Tensor] | None = None
        for i in range(s, len(self._frames)):
            out = self._extend(i)
        assert out is not None
        return out

    def _extend(self, i: int) -> tuple[torch.Tensor, torch.Tensor]:
        if i == self._start_at:
            prev = (self.model.start_action, self.model.no_class)
        else:
            prev = self._own[i - 1]
        return self.model.extend_window(
            self._cache, self._frames[i], prev[0], prev[1], i - self._start_at
        )

    @torch.no_grad()
    def scores(self, obs: Mapping[str, np.ndarray], info: Mapping[str, Any]) -> tuple[Any, Any]:
        """Observes one frame and returns (action logits, class logits) for it (numpy); the
        frame joins the episode's memory, so call it once per step (``act`` does).

        The window (at most ``max_steps`` frames) is extended incrementally; when it is
        full it restarts on its most recent ``max_steps // 2`` frames, the older actions
        joining the past actions. A new dialog (TATC) restarts it too.
        """
        rgb = self._check_obs(obs)
        if not self._started:
            self._start(info)
        changed = self._set_dialog(info)
        cfg = self.model.config
        frame = torch.from_numpy(np.ascontiguousarray(rgb, dtype=np.uint8))[None]
        self._frames.append(self.model.encode_frames(frame)[0])
        n = len(self._frames)
        if self._cache is None or changed:
            a_logits, c_logits = self._restart(self._start_at)
        elif n - self._start_at > cfg.max_steps:
            a_logits, c_logits = self._restart(n - max(1, cfg.max_steps // 2))
        else:
            a_logits, c_logits = self._extend(n - 1)
        return a_logits.numpy(), c_logits.numpy()

    def act(self, obs: Mapping[str, np.ndarray], info: Mapping[str, Any]) -> dict[str, Any]:
        """The next action ``{"action": id, "point": float32 (x, y)}`` for the env."""
        a_logits, c_logits = self.scores(obs, info)
        a_logits = a_logits.copy()
        a_logits[TEXT] = -math.inf
        action = int(np.argmax(a_logits))
        point = (0.5, 0.5)
        cls = self.model.no_class
        if action in INTERACTIONS:
            clicked = self._click(np.asarray(obs["semantic"]), c_logits)
            if clicked is None:
                nav = list(NAVIGATION)
                action = nav[int(np.argmax(a_logits[nav]))]
            else:
                cls, point = clicked
        self._own.append((action, cls))
        return {"action": action, "point": np.array(point, dtype=np.float32)}

    def _click(
        self, semantic: np.ndarray, class_logits: np.ndarray
    ) -> tuple[int, tuple[float, float]] | None:
        h, w = semantic.shape
        visible = set((np.unique(semantic) - 1).tolist()) - {-1}
        for c in np.argsort(-class_logits, kind="stable")[: self.class_topk]:
            if int(c) in visible:
                rc = largest_region_point(semantic == int(c) + 1)
                if rc is not None:
                    r, col = rc
                    return int(c), ((col + 0.5) / w, (r + 0.5) / h)
        return None


def load_policy(
    path: str | Path | None = None,
    data: Any = None,
    *,
    check_dataset: bool = True,
    class_topk: int = 5,
) -> ETPolicy:
    """The E.T. policy of `path`, or of the shipped checkpoint (:data:`DEFAULT_WEIGHTS`,
    trained on EDH train of the default dataset) when `path` is None.

    Args:
        path: a checkpoint from ``python -m hearth.train.et``.
        data: the dataset in use (default: the default dataset).
        check_dataset: refuse weights trained on another dataset.
        class_topk: see :class:`ETPolicy`.
    """
    file = DEFAULT_WEIGHTS if path is None else Path(path)
    return ETPolicy.load(file, data, check_dataset=check_dataset, class_topk=class_topk)


def build_samples(items: Iterable[Mapping[str, Any]], config: ETConfig) -> list[dict[str, Any]]:
    """Every training window of `items` (see :func:`windows`)."""
    return [w for item in items for w in windows(item, config)]


__all__ = [
    "DEFAULT_WEIGHTS",
    "NUM_ACTIONS",
    "ETConfig",
    "ETModel",
    "ETPolicy",
    "FrameEncoder",
    "build_samples",
    "collate",
    "cut_dialog",
    "largest_region_point",
    "load_policy",
    "losses",
    "num_classes",
    "offline_metrics",
    "windows",
]
