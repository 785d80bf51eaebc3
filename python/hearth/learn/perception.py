"""JARVIS's learned perception: the RGB frame in, per-pixel semantic class and depth out.

One small U-Net, trained from scratch on Hearth's own renders (no pretrained vision model
can be installed offline), predicts at ``size`` x ``size`` pixels:

- the class of each pixel: every catalog object type (``object type id + 1``) or 0 for
  background (walls, floor, ceiling);
- the depth of each pixel as a distribution over 50 bins of 0.1 m (0-5 m; farther reads as
  the last bin), whose expectation over the bin centres is the predicted depth.

The frame is shrunk to ``size`` by area averaging in the Rust core
(``hearth._core.perception_shrink``), here for training and inside the evaluator for
inference, so the two read the same pixels; labels are sampled at the cell centres
(``perception_sample_index``). The evaluator brings predictions back to the frame's size by
nearest-neighbour sampling, cuts the classes into 4-connected regions (one object each)
and tracks them from frame to frame by where they are in the room.

Training frames come from train-split games only (:func:`build_frames`): the view before
every ``every``-th recorded action of the expert, and as many views a few random motions
away from it (turning, looking up and down, stepping), so that the network also sees the
walls, corners and close-ups that an exploring agent sees and an expert does not.
Validation frames come from the valid_unseen floorplans, which no train game uses.

A trained model is a folder (:func:`write_perception`): ``manifest.json``, ``model.onnx``
(``rgb`` [1, 3, S, S] floats 0-1 -> ``classes`` [1, S, S] int64 and ``depth`` [1, S, S]
metres) and ``model.pt``. :func:`resolve` turns the user-facing spellings into a folder and
a mode: ``"oracle"`` (ground truth, no folder), ``"learned"`` (the shipped model),
``"learned:DIR"``, and the paper's half-learned rows ``"gt_depth"`` (learned segmentation
with ground-truth depth) and ``"gt_seg"`` (ground-truth segmentation with learned depth),
each also as ``"gt_depth:DIR"`` / ``"gt_seg:DIR"``.
"""

from __future__ import annotations

import hashlib
import io
import json
import multiprocessing as mp
import os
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
#: The perception spellings JARVIS takes.
PERCEPTIONS = ("oracle", "learned", "learned:DIR", "gt_depth", "gt_seg")
#: Rust's names of what a mode learns.
MODES = {"learned": "both", "gt_depth": "segmentation", "gt_seg": "depth"}
DEPTH_BINS = int(_core.PERCEPTION_DEPTH_BINS)
MAX_DEPTH = float(_core.PERCEPTION_MAX_DEPTH)
#: Classes: background + every catalog type.
NUM_CLASSES = len(_core.object_types()) + 1
#: The frame side the evaluator renders and training renders at.
FRAME = 300
#: Motions a random view is made of (Forward .. Pan Right).
MOTIONS = (1, 2, 3, 4, 5, 6, 7, 8)


def default_cache() -> Path:
    """Where training keeps rendered frames: ``$XDG_CACHE_HOME/hearth/perception``."""
    return (
        Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "hearth" / "perception"
    )


def class_names() -> list[str]:
    """Class names by id (0 is ``background``)."""
    return ["background"] + [o["name"] for o in _core.object_types()]


# --------------------------------------------------------------------------- frames


def _labels(sim: Any, frame: dict[str, np.ndarray]) -> np.ndarray:
    """The semantic image (type id + 1, 0 background) of a rendered frame."""
    inst = frame["instance"].astype(np.int64)
    types = np.array([o["type_id"] for o in sim.state()["objects"]], dtype=np.int64)
    lut = np.concatenate([[0], types + 1])
    return lut[np.minimum(inst, len(lut) - 1)]


def frame_sample(
    sim: Any, size: int, index: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The network's view of the simulator's current frame: (rgb [S, S, 3] uint8, classes
    [S, S] uint8, depth [S, S] float32 metres)."""
    f = sim.render(FRAME, FRAME)
    rgb = _core.perception_shrink(f["rgb"], size)
    sem = _labels(sim, f)[np.ix_(index, index)].astype(np.uint8)
    depth = np.ascontiguousarray(f["depth"][np.ix_(index, index)], dtype=np.float32)
    return rgb, sem, depth


def frames_of_game(
    game: hdata.Game, size: int, every: int, views: int, seed: int
) -> dict[str, np.ndarray]:
    """A game's training frames: the view before every ``every``-th recorded action (from
    a seeded offset) and ``views`` random views from each of them."""
    rng = random.Random(seed)
    index = np.array(_core.perception_sample_index(FRAME, size))
    sim = _core.Sim(game.floorplan, game.seed)
    start = rng.randrange(every)
    out: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
    for i, a in enumerate(game.actions):
        if i % every == start:
            out.append(frame_sample(sim, size, index))
            for _ in range(views):
                snap = sim.snapshot()
                for _ in range(rng.randint(1, 4)):
                    sim.step(rng.choice(MOTIONS), 0.5, 0.5)
                out.append(frame_sample(sim, size, index))
                sim.restore(snap)
        sim.step(a.action, a.x, a.y)
    if not out:
        return {
            "rgb": np.zeros((0, size, size, 3), np.uint8),
            "classes": np.zeros((0, size, size), np.uint8),
            "depth": np.zeros((0, size, size), np.float16),
        }
    return {
        "rgb": np.stack([o[0] for o in out]),
        "classes": np.stack([o[1] for o in out]),
        "depth": np.stack([o[2] for o in out]).astype(np.float16),
    }


def build_frames(
    split: str,
    size: int,
    *,
    every: int = 12,
    views: int = 1,
    games: int | None = None,
    game_ids: Sequence[str] | None = None,
    seed: int = 0,
    workers: int = 2,
    data: Any = None,
    cache: str | os.PathLike[str] | None = None,
) -> dict[str, np.ndarray]:
    """Frames of a split's games (those of ``game_ids``, else the first ``games``, else all),
    rendered in ``workers`` processes, in game order, with ``game`` (the game's index) per
    frame. With ``cache`` (a folder), kept there in one ``.npz`` named by the dataset's
    manifest sha256 and the arguments."""
    from hearth.learn.demos import manifest_sha256, open_split

    sha = manifest_sha256(data)
    key = hashlib.sha256(
        json.dumps(
            [sha, split, size, every, views, games, sorted(game_ids or []), seed, 1]
        ).encode()
    ).hexdigest()[:16]
    path = Path(cache) / f"{split}-{size}px-{key}.npz" if cache is not None else None
    if path is not None and path.exists():
        with np.load(path) as z:
            return {k: z[k] for k in z.files}
    sd = open_split(split, data)
    gs = list(sd.games())
    if game_ids is not None:
        keep = set(game_ids)
        gs = [g for g in gs if g.id in keep]
    gs = gs[:games] if games is not None else gs
    jobs = [(g, size, every, views, seed * 1_000_003 + k) for k, g in enumerate(gs)]
    if workers > 1 and len(jobs) > 1:
        ctx = mp.get_context("fork")
        with ctx.Pool(workers) as pool:
            parts = pool.starmap(frames_of_game, jobs, chunksize=4)
    else:
        parts = [frames_of_game(*j) for j in jobs]
    out = {k: np.concatenate([p[k] for p in parts]) for k in ("rgb", "classes", "depth")}
    out["game"] = np.concatenate(
        [np.full(len(p["rgb"]), k, dtype=np.int32) for k, p in enumerate(parts)]
    )
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        buf = io.BytesIO()
        np.savez(buf, **out)
        hdata.atomic_write(path, buf.getvalue())
    return out


# --------------------------------------------------------------------------- model


@dataclass
class PerceptionConfig:
    """The network's shape."""

    size: int = 80
    widths: tuple[int, ...] = (16, 32, 64, 96)

    def __post_init__(self) -> None:
        self.widths = tuple(int(w) for w in self.widths)
        step = 2 ** (len(self.widths) - 1)
        if self.size < step or self.size % step:
            raise InvalidOptionError(
                f"size {self.size} must be a multiple of {step} for {len(self.widths)} levels"
            )


def _torch():
    try:
        import torch
        from torch import nn
    except ImportError:  # pragma: no cover - torch is optional
        raise InvalidOptionError(
            "training perception needs torch: pip install 'hearth[learn]'"
        ) from None
    return torch, nn


def build_model(cfg: PerceptionConfig):
    """The U-Net: ``forward(x)`` with ``x`` [B, 3, S, S] floats 0-1 gives class logits
    [B, NUM_CLASSES, S, S] and depth-bin logits [B, DEPTH_BINS, S, S]."""
    torch, nn = _torch()

    def block(cin: int, cout: int) -> nn.Module:
        return nn.Sequential(
            nn.Conv2d(cin, cout, 3, padding=1, bias=False),
            nn.BatchNorm2d(cout),
            nn.ReLU(inplace=True),
            nn.Conv2d(cout, cout, 3, padding=1, bias=False),
            nn.BatchNorm2d(cout),
            nn.ReLU(inplace=True),
        )

    class UNet(nn.Module):
        def __init__(self) -> None:
            super().__init__()
            self.cfg = cfg
            w = cfg.widths
            self.register_buffer("mean", torch.tensor([0.5, 0.5, 0.5]).view(1, 3, 1, 1))
            self.register_buffer("std", torch.tensor([0.25, 0.25, 0.25]).view(1, 3, 1, 1))
            self.down = nn.ModuleList(
                [block(3, w[0])] + [block(w[i - 1], w[i]) for i in range(1, len(w))]
            )
            self.pool = nn.MaxPool2d(2)
            self.up = nn.ModuleList(
                [nn.ConvTranspose2d(w[i], w[i - 1], 2, stride=2) for i in range(len(w) - 1, 0, -1)]
            )
            self.merge = nn.ModuleList(
                [block(2 * w[i - 1], w[i - 1]) for i in range(len(w) - 1, 0, -1)]
            )
            self.seg = nn.Conv2d(w[0], NUM_CLASSES, 1)
            self.depth = nn.Conv2d(w[0], DEPTH_BINS, 1)

        def forward(self, x):
            x = (x - self.mean) / self.std
            skips = []
            for i, d in enumerate(self.down):
                x = d(x if i == 0 else self.pool(x))
                skips.append(x)
            for up, merge, skip in zip(self.up, self.merge, reversed(skips[:-1]), strict=True):
                x = merge(torch.cat([up(x), skip], dim=1))
            return self.seg(x), self.depth(x)

    return UNet()


def bin_centres():
    """The depth bins' centres (metres), as a tensor."""
    torch, _ = _torch()
    w = MAX_DEPTH / DEPTH_BINS
    return (torch.arange(DEPTH_BINS, dtype=torch.float32) + 0.5) * w


def decode(seg_logits, depth_logits):
    """(classes [B, S, S] int64, depth [B, S, S] metres) from the network's logits."""
    torch, _ = _torch()
    classes = seg_logits.argmax(dim=1)
    p = torch.softmax(depth_logits.float(), dim=1)
    depth = (p * bin_centres().view(1, -1, 1, 1)).sum(dim=1)
    return classes, depth


def to_input(rgb: np.ndarray):
    """[B, S, S, 3] uint8 -> [B, 3, S, S] floats 0-1."""
    torch, _ = _torch()
    return torch.from_numpy(np.ascontiguousarray(rgb)).permute(0, 3, 1, 2).float() / 255.0


def predict(model, rgb: np.ndarray, batch: int = 64) -> tuple[np.ndarray, np.ndarray]:
    """PyTorch predictions (classes, depth) on shrunk frames [N, S, S, 3]."""
    torch, _ = _torch()
    model = model.eval()
    cs, ds = [], []
    with torch.no_grad():
        for i in range(0, len(rgb), batch):
            c, d = decode(*model(to_input(rgb[i : i + batch])))
            cs.append(c.numpy().astype(np.int32))
            ds.append(d.numpy())
    if not cs:
        s = model.cfg.size
        return np.zeros((0, s, s), np.int32), np.zeros((0, s, s), np.float32)
    return np.concatenate(cs), np.concatenate(ds)


# --------------------------------------------------------------------------- metrics


def metrics(
    pred_classes: np.ndarray,
    true_classes: np.ndarray,
    pred_depth: np.ndarray,
    true_depth: np.ndarray,
    top: int = 20,
) -> dict[str, Any]:
    """Segmentation and depth quality over a set of frames.

    - ``miou``: mean IoU over the object classes present in the truth (background left
      out); ``miou_all`` with background; ``pixel_accuracy``.
    - ``per_class``: IoU and pixel share of the ``top`` most frequent object classes.
    - ``abs_rel``: mean |d - d*| / d* and ``delta1``: the share with max(d/d*, d*/d) <
      1.25, over pixels with a true depth inside the bins' range (0.05-5 m).
    """
    pc = pred_classes.reshape(-1).astype(np.int64)
    tc = true_classes.reshape(-1).astype(np.int64)
    conf = np.bincount(tc * NUM_CLASSES + pc, minlength=NUM_CLASSES**2).reshape(
        NUM_CLASSES, NUM_CLASSES
    )
    inter = np.diag(conf).astype(np.float64)
    union = conf.sum(0) + conf.sum(1) - np.diag(conf)
    present = conf.sum(1) > 0
    iou = np.where(union > 0, inter / np.maximum(union, 1), np.nan)
    names = class_names()
    objects = [c for c in range(1, NUM_CLASSES) if present[c]]
    freq = conf.sum(1) / max(conf.sum(), 1)
    ranked = sorted(objects, key=lambda c: -freq[c])[:top]
    td = true_depth.reshape(-1).astype(np.float64)
    pdp = pred_depth.reshape(-1).astype(np.float64)
    ok = np.isfinite(td) & (td > 0.05) & (td < MAX_DEPTH)
    ratio = np.maximum(pdp[ok] / td[ok], td[ok] / np.maximum(pdp[ok], 1e-6))
    return {
        "frames": len(pred_classes),
        "miou": float(np.nanmean(iou[objects])) if objects else float("nan"),
        "miou_all": float(np.nanmean(iou[present])),
        "pixel_accuracy": float(inter.sum() / max(conf.sum(), 1)),
        "background_iou": float(iou[0]),
        "per_class": {
            names[c]: {"iou": round(float(iou[c]), 4), "share": round(float(freq[c]), 5)}
            for c in ranked
        },
        "abs_rel": float(np.mean(np.abs(pdp[ok] - td[ok]) / td[ok])) if ok.any() else 0.0,
        "delta1": float(np.mean(ratio < 1.25)) if ok.any() else 0.0,
    }


# --------------------------------------------------------------------------- files


def export_onnx(model, path: Path) -> None:
    """Writes the network as one ONNX file: ``rgb`` -> ``seg_logits`` [1, C, S, S] and
    ``depth_logits`` [1, B, S, S]. The Rust side decodes them (arg-max class, expected
    depth), many times faster than ONNX Runtime's reductions over the channel axis."""
    torch, _ = _torch()
    model = model.eval()
    s = model.cfg.size
    x = torch.zeros(1, 3, s, s)
    import warnings

    tmp = path.with_name(path.name + ".tmp")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        torch.onnx.export(
            model,
            (x,),
            str(tmp),
            input_names=["rgb"],
            output_names=["seg_logits", "depth_logits"],
            opset_version=17,
            dynamo=False,
        )
    tmp.replace(path)


def write_perception(
    folder: str | Path,
    model,
    *,
    dataset: dict[str, Any],
    seed: int,
    metrics: dict[str, Any],
    training: dict[str, Any],
) -> Path:
    """Writes a perception folder: ``model.onnx``, ``model.pt`` and ``manifest.json``
    (last, so that a folder with a manifest is complete)."""
    torch, _ = _torch()
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    export_onnx(model, folder / "model.onnx")
    buf = io.BytesIO()
    torch.save({k: v.detach().cpu() for k, v in model.state_dict().items()}, buf)
    hdata.atomic_write(folder / "model.pt", buf.getvalue())
    write_module_manifest(
        folder,
        {
            "kind": "perception",
            "config": asdict(model.cfg),
            "size": model.cfg.size,
            "classes": NUM_CLASSES,
            "class_names": class_names(),
            "depth_bins": DEPTH_BINS,
            "max_depth": MAX_DEPTH,
        },
        dataset=dataset,
        seed=seed,
        metrics=metrics,
        training=training,
    )
    return folder


def read_manifest(folder: str | Path) -> dict[str, Any]:
    """A perception folder's manifest."""
    return read_module_manifest(folder, "perception", "perception model")


def load_model(folder: str | Path):
    """The PyTorch network of a perception folder."""
    torch, _ = _torch()
    m = read_manifest(folder)
    model = build_model(PerceptionConfig(**m["config"]))
    model.load_state_dict(torch.load(Path(folder) / "model.pt", weights_only=True))
    return model.eval(), m


def resolve(spec: str | None) -> tuple[Path, str] | None:
    """(folder, mode) of a perception spelling, ``None`` for the oracle; see the module
    docs. Modes are ``both``, ``segmentation`` and ``depth`` (what the network gives)."""
    if spec is None or spec == "oracle":
        return None
    name, _, path = spec.partition(":")
    if name not in MODES:
        raise InvalidOptionError(
            f"unknown perception {spec!r}: expected one of {', '.join(PERCEPTIONS)} "
            "(gt_depth and gt_seg also as gt_depth:DIR, gt_seg:DIR)"
        )
    folder = locate_module(
        Path(path) if path else WEIGHTS / "perception", "perception", spec, "perception"
    )
    return folder, MODES[name]


def digest(folder: Path) -> str:
    """The sha256 of a perception folder's manifest and ONNX file."""
    return module_digest(folder, ["model.onnx"])


def load(spec: str = "learned", data: Any = None):
    """A loaded model (``hearth._core.PerceptionCore``), checked against the dataset."""
    from hearth.learn.demos import manifest_sha256

    r = resolve(spec)
    if r is None:
        raise InvalidOptionError("the oracle is not a learned perception model")
    return _core.PerceptionCore(str(r[0]), manifest_sha256(data))


def grid_png(
    path: str | Path,
    rgb: np.ndarray,
    true_classes: np.ndarray,
    pred_classes: np.ndarray,
    true_depth: np.ndarray,
    pred_depth: np.ndarray,
) -> Path:
    """A PNG grid, one row per view: RGB, true and predicted segmentation, true and
    predicted depth."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(rgb)
    palette = np.random.default_rng(7).integers(40, 255, size=(NUM_CLASSES, 3)).astype(np.uint8)
    palette[0] = (0, 0, 0)
    fig, axes = plt.subplots(n, 5, figsize=(10, 2.1 * n), squeeze=False)
    titles = ["RGB", "true classes", "predicted classes", "true depth", "predicted depth"]
    for i in range(n):
        imgs = [
            rgb[i],
            palette[true_classes[i]],
            palette[pred_classes[i]],
            np.clip(np.nan_to_num(true_depth[i].astype(np.float32), posinf=MAX_DEPTH), 0, 5),
            pred_depth[i],
        ]
        for j, img in enumerate(imgs):
            ax = axes[i][j]
            if j >= 3:
                ax.imshow(img, cmap="viridis", vmin=0, vmax=MAX_DEPTH)
            else:
                ax.imshow(img)
            ax.set_xticks([])
            ax.set_yticks([])
            if i == 0:
                ax.set_title(titles[j], fontsize=9)
    fig.tight_layout()
    path = Path(path)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=80)
    plt.close(fig)
    hdata.atomic_write(path, buf.getvalue())
    return path


def count_parameters(model) -> int:
    """Trainable parameters of a network."""
    return int(sum(p.numel() for p in model.parameters()))
