"""JARVIS's Goal Transformer: the learned exploration policy.

When the subgoal's target is not yet in JARVIS's map, the Goal Transformer picks the next
motion (Forward, Backward, Turn Left, Turn Right, Pan Left, Pan Right) from

- the interaction subgoals ahead (the first ``subgoals`` of them, Navigate left out), each a
  (verb, object class) token pair;
- the last ``history`` frames, each encoded by a frozen image encoder: the downsampling
  half of the perception U-Net (:mod:`hearth.learn.perception`), its bottleneck averaged
  over a 2 x 2 grid (features computed once per frame);
- the action that led to each of those frames.

It is a small Transformer encoder over the subgoal tokens and the frame tokens (frame
feature, previous action and position embeddings), read out at the newest frame, trained
from scratch with cross-entropy to imitate the expert's motions on the train split's games
(the expert knows where things are; the network learns where to look from the views).
Validation is motion accuracy on valid_unseen games.

Inside the evaluator JARVIS runs it in Rust (``agents::explore::goal_transformer``) through
ONNX Runtime, takes its best motion, replaces a repeat of a move that just failed with a
random free one (Algorithm 3); after 150 chosen motions for one subgoal it turns to
searching the containers it has seen, as it does when the frontier explorer runs out of
frontiers.

A trained model is a folder (:func:`write_goal_transformer`): ``manifest.json``,
``encoder.onnx`` (``rgb`` [1, 3, S, S] floats 0-1 -> ``feature`` [1, F]), ``model.onnx``
(``features`` [1, K, F], ``actions`` [1, K], ``valid`` [1, K], ``subgoals`` [1, G, 2] ->
``logits`` [1, 6]) and ``model.pt``. :func:`resolve` turns the spellings ``frontier``,
``random``, ``goal_transformer`` (the shipped one) and ``goal_transformer:DIR`` into a
folder (``None`` for the two symbolic explorers).
"""

from __future__ import annotations

import io
import multiprocessing as mp
import random
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from hearth import _core
from hearth import data as hdata
from hearth._core import InvalidOptionError
from hearth.learn.checkpoint import (
    locate_module,
    module_digest,
    read_module_manifest,
    write_module_manifest,
)

#: Where the shipped model lives.
WEIGHTS = Path(__file__).parent / "weights"
#: The explorer spellings JARVIS takes.
EXPLORERS = ("frontier", "random", "goal_transformer", "goal_transformer:DIR")
#: Action ids of the motions, in output order.
MOTIONS = tuple(int(a) for a in _core.GOAL_MOTIONS)
NO_ACTION = int(_core.GOAL_NO_ACTION)
PAD_VERB = int(_core.GOAL_PAD_VERB)
PAD_CLASS = int(_core.GOAL_PAD_CLASS)
#: Subgoal verbs by action id (the interactions).
VERBS = {
    9: "Pickup",
    10: "Place",
    11: "Open",
    12: "Close",
    13: "ToggleOn",
    14: "ToggleOff",
    15: "Slice",
    16: "Pour",
}
FRAME = 300


def _torch():
    try:
        import torch
        from torch import nn
    except ImportError:  # pragma: no cover - torch is optional
        raise InvalidOptionError(
            "the Goal Transformer needs torch: pip install 'hearth[learn]'"
        ) from None
    return torch, nn


# --------------------------------------------------------------------------- data


def game_steps(game: hdata.Game, size: int) -> dict[str, np.ndarray]:
    """One game replayed: per action the frame before it (shrunk to ``size``), the action
    id, the action before it, and the subgoal tokens ahead (the successful interactions
    from this action on)."""
    sim = _core.Sim(game.floorplan, game.seed)
    types = [o["type_id"] for o in sim.state()["objects"]]
    frames, acts, targets = [], [], []
    for a in game.actions:
        frames.append(_core.perception_shrink(sim.render(FRAME, FRAME)["rgb"], size))
        r = sim.step(a.action, a.x, a.y)
        t = r["target"]
        if t is not None and t >= len(types):
            types = [o["type_id"] for o in sim.state()["objects"]]
        cls = types[t] if (t is not None and r["success"] and a.action in VERBS) else None
        if r["success"] and a.action in VERBS:
            types = [o["type_id"] for o in sim.state()["objects"]]  # slicing adds objects
        acts.append(a.action)
        targets.append(cls)
    names = [o["name"] for o in _core.object_types()]
    # Subgoals ahead of each step: the interactions at or after it.
    ahead: list[tuple[str, str]] = []
    tokens = [None] * len(acts)
    for i in range(len(acts) - 1, -1, -1):
        if targets[i] is not None:
            ahead.insert(0, (VERBS[acts[i]], names[targets[i]]))
        tokens[i] = ahead[:8]
    n = len(acts)
    return {
        "frames": np.stack(frames) if frames else np.zeros((0, size, size, 3), np.uint8),
        "actions": np.array(acts, np.int64),
        "prev": np.array([NO_ACTION, *acts[:-1]], np.int64)[:n],
        "upcoming": np.array(
            [_core.goal_subgoal_tokens(t or [], 3) for t in tokens], np.int64
        ).reshape(n, 3, 2),
    }


def _game_steps_job(args: tuple[hdata.Game, int]) -> dict[str, np.ndarray]:
    return game_steps(*args)


def build_steps(
    split: str,
    size: int,
    *,
    games: int | None = None,
    game_ids: Sequence[str] | None = None,
    workers: int = 2,
    data: Any = None,
) -> list[dict[str, np.ndarray]]:
    """:func:`game_steps` of a split's games (those of ``game_ids``, else the first
    ``games``, else all), in game order."""
    from hearth.learn.demos import open_split

    gs = list(open_split(split, data).games())
    if game_ids is not None:
        keep = set(game_ids)
        gs = [g for g in gs if g.id in keep]
    gs = gs[:games] if games is not None else gs
    jobs = [(g, size) for g in gs]
    if workers > 1 and len(jobs) > 1:
        with mp.get_context("fork").Pool(workers) as pool:
            return pool.map(_game_steps_job, jobs, chunksize=2)
    return [game_steps(*j) for j in jobs]


# --------------------------------------------------------------------------- model


@dataclass
class GoalConfig:
    """The network's shape."""

    feature_dim: int = 384
    history: int = 8
    subgoals: int = 3
    d_model: int = 64
    layers: int = 2
    heads: int = 4
    ff: int = 128
    dropout: float = 0.1
    size: int = 64


def build_encoder(perception_model):
    """The frozen image encoder: the perception U-Net's downsampling half, its bottleneck
    averaged over a 2 x 2 grid and flattened (``rgb`` [B, 3, S, S] -> [B, 4 C])."""
    _, nn = _torch()

    class Encoder(nn.Module):
        def __init__(self) -> None:
            super().__init__()
            self.m = perception_model
            for p in self.m.parameters():
                p.requires_grad_(False)

        def forward(self, rgb):
            x = (rgb - self.m.mean) / self.m.std
            for i, d in enumerate(self.m.down):
                x = d(x if i == 0 else self.m.pool(x))
            return nn.functional.adaptive_avg_pool2d(x, 2).flatten(1)

    return Encoder().eval()


def build_model(cfg: GoalConfig):
    """The Goal Transformer: ``forward(features [B, K, F], actions [B, K], valid [B, K],
    subgoals [B, G, 2])`` gives motion logits [B, 6]."""
    torch, nn = _torch()

    class GoalNet(nn.Module):
        def __init__(self) -> None:
            super().__init__()
            self.cfg = cfg
            d = cfg.d_model
            self.frame = nn.Sequential(nn.LayerNorm(cfg.feature_dim), nn.Linear(cfg.feature_dim, d))
            self.action = nn.Embedding(NO_ACTION + 1, d)
            self.pos = nn.Embedding(cfg.history, d)
            self.verb = nn.Embedding(PAD_VERB + 1, d)
            self.cls = nn.Embedding(PAD_CLASS + 1, d)
            self.kind = nn.Embedding(2, d)
            layer = nn.TransformerEncoderLayer(
                d, cfg.heads, cfg.ff, cfg.dropout, batch_first=True, norm_first=True
            )
            self.encoder = nn.TransformerEncoder(layer, cfg.layers, enable_nested_tensor=False)
            self.norm = nn.LayerNorm(d)
            self.head = nn.Linear(d, len(MOTIONS))

        def forward(self, features, actions, valid, subgoals):
            k = actions.shape[1]
            pos = torch.arange(k, device=actions.device)
            f = self.frame(features) + self.action(actions) + self.pos(pos) + self.kind.weight[0]
            s = self.verb(subgoals[..., 0]) + self.cls(subgoals[..., 1]) + self.kind.weight[1]
            x = torch.cat([s, f], dim=1)
            # Padding frames are never attended to (an additive mask, the same in ONNX).
            pad = torch.cat([torch.ones_like(subgoals[..., 0], dtype=valid.dtype), valid], 1)
            mask = (1.0 - pad)[:, None, :] * -1e4
            mask = mask.repeat_interleave(self.cfg.heads, 0).expand(-1, x.shape[1], -1)
            x = self.encoder(x, mask=mask)
            return self.head(self.norm(x[:, -1]))

    return GoalNet()


# --------------------------------------------------------------------------- files


def export_onnx(model, encoder, folder: Path) -> None:
    """Writes ``encoder.onnx`` and ``model.onnx`` (inputs and outputs as Rust reads them)."""
    torch, _ = _torch()
    import warnings

    cfg = model.cfg
    model = model.eval()
    s = cfg.size
    args = (
        torch.zeros(1, cfg.history, cfg.feature_dim),
        torch.full((1, cfg.history), NO_ACTION, dtype=torch.long),
        torch.ones(1, cfg.history),
        torch.full((1, cfg.subgoals, 2), 0, dtype=torch.long),
    )
    folder.mkdir(parents=True, exist_ok=True)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        torch.onnx.export(
            encoder,
            (torch.zeros(1, 3, s, s),),
            str(folder / "encoder.onnx.tmp"),
            input_names=["rgb"],
            output_names=["feature"],
            opset_version=17,
            dynamo=False,
        )
        torch.onnx.export(
            model,
            args,
            str(folder / "model.onnx.tmp"),
            input_names=["features", "actions", "valid", "subgoals"],
            output_names=["logits"],
            opset_version=17,
            dynamo=False,
        )
    for name in ("encoder.onnx", "model.onnx"):
        (folder / f"{name}.tmp").replace(folder / name)


def write_goal_transformer(
    folder: str | Path,
    model,
    encoder,
    *,
    dataset: dict[str, Any],
    perception: dict[str, Any],
    seed: int,
    metrics: dict[str, Any],
    training: dict[str, Any],
) -> Path:
    """Writes a Goal Transformer folder (``manifest.json`` last, so that a folder with a
    manifest is complete)."""
    torch, _ = _torch()
    folder = Path(folder)
    export_onnx(model, encoder, folder)
    buf = io.BytesIO()
    torch.save({k: v.detach().cpu() for k, v in model.state_dict().items()}, buf)
    hdata.atomic_write(folder / "model.pt", buf.getvalue())
    cfg = model.cfg
    write_module_manifest(
        folder,
        {
            "kind": "goal_transformer",
            "config": asdict(cfg),
            "size": cfg.size,
            "history": cfg.history,
            "subgoals": cfg.subgoals,
            "feature_dim": cfg.feature_dim,
            "motions": list(MOTIONS),
            "perception": perception,
        },
        dataset=dataset,
        seed=seed,
        metrics=metrics,
        training=training,
    )
    return folder


def read_manifest(folder: str | Path) -> dict[str, Any]:
    """A Goal Transformer folder's manifest."""
    return read_module_manifest(folder, "goal_transformer", "Goal Transformer")


def load_model(folder: str | Path):
    """The PyTorch network of a Goal Transformer folder."""
    torch, _ = _torch()
    m = read_manifest(folder)
    model = build_model(GoalConfig(**m["config"]))
    model.load_state_dict(torch.load(Path(folder) / "model.pt", weights_only=True))
    return model.eval(), m


def resolve(spec: str | None) -> Path | None:
    """The folder of an explorer spelling (``None`` for frontier and random)."""
    if spec is None or spec in ("frontier", "random"):
        return None
    name, _, path = spec.partition(":")
    if name != "goal_transformer":
        raise InvalidOptionError(
            f"unknown explorer {spec!r}: expected one of {', '.join(EXPLORERS)}"
        )
    folder = Path(path) if path else WEIGHTS / "goal_transformer"
    return locate_module(folder, "goal_transformer", spec, "Goal Transformer")


def digest(folder: Path) -> str:
    """The sha256 of a Goal Transformer folder's manifest and ONNX files."""
    return module_digest(folder, ["encoder.onnx", "model.onnx"])


def windows(
    games: list[dict[str, np.ndarray]], history: int, motions_only: bool = True
) -> list[tuple[int, int]]:
    """(game index, step) of every training example: each motion step (every step with
    ``motions_only=False``)."""
    out = []
    for gi, g in enumerate(games):
        for i, a in enumerate(g["actions"]):
            if not motions_only or int(a) in MOTIONS:
                out.append((gi, i))
    return out


def batch(
    games: list[dict[str, np.ndarray]],
    feats: list[np.ndarray],
    items: Sequence[tuple[int, int]],
    history: int,
):
    """Tensors (features, actions, valid, subgoals, labels) for examples ``items``."""
    torch, _ = _torch()
    b = len(items)
    f = feats[0].shape[1]
    x = np.zeros((b, history, f), np.float32)
    acts = np.full((b, history), NO_ACTION, np.int64)
    valid = np.zeros((b, history), np.float32)
    sub = np.zeros((b, 3, 2), np.int64)
    y = np.zeros(b, np.int64)
    for j, (gi, i) in enumerate(items):
        lo = max(0, i - history + 1)
        n = i + 1 - lo
        x[j, history - n :] = feats[gi][lo : i + 1]
        acts[j, history - n :] = games[gi]["prev"][lo : i + 1]
        valid[j, history - n :] = 1
        sub[j] = games[gi]["upcoming"][i]
        a = int(games[gi]["actions"][i])
        y[j] = MOTIONS.index(a) if a in MOTIONS else -100
    t = torch.from_numpy
    return t(x), t(acts), t(valid), t(sub), t(y)


def encode_games(encoder, games: list[dict[str, np.ndarray]], chunk: int = 256) -> list[np.ndarray]:
    """The encoder's feature of every frame of every game."""
    torch, _ = _torch()
    from hearth.learn.perception import to_input

    out = []
    with torch.no_grad():
        for g in games:
            fs = [
                encoder(to_input(g["frames"][i : i + chunk])).numpy()
                for i in range(0, len(g["frames"]), chunk)
            ]
            out.append(np.concatenate(fs) if fs else np.zeros((0, 1), np.float32))
    return out


def shuffled(items: list[Any], seed: int) -> list[Any]:
    """A seeded shuffle (Python's, independent of numpy's version)."""
    items = list(items)
    random.Random(seed).shuffle(items)
    return items
