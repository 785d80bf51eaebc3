"""Trains JARVIS's learned perception (:mod:`hearth.learn.perception`).

Run ``python -m hearth.train.perception --out runs/perception``. It renders training frames
from the train split's games (the expert's views and random views near them, see
:func:`hearth.learn.perception.build_frames`) and validation frames from valid_unseen
games (floorplans no train game uses), trains the U-Net with cross-entropy on the classes
(weighted towards rare classes by the square root of their inverse frequency) and on the
depth bins, with horizontal flips, keeps the epoch with the best valid_unseen mIoU, and
writes ``OUT/perception/`` (``model.onnx``, ``model.pt``, ``manifest.json`` with the
metrics) and ``OUT/curve_perception.json``.

``--per-family N`` trains few-shot on :func:`hearth.learn.fewshot_subset`. Reproducible:
fixed seeds, deterministic algorithms and a fixed thread count, so the same command on the
same machine writes the same weights (unless ``--max-minutes`` cuts training short).
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Sequence
from pathlib import Path

from hearth.data import atomic_write


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m hearth.train.perception", description=__doc__.split("\n")[0]
    )
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--size", type=int, default=64, help="network side in px (default 64)")
    p.add_argument("--widths", default="12,24,48,96", help="channels per U-Net level")
    p.add_argument("--every", type=int, default=12, help="a frame every N expert actions")
    p.add_argument("--views", type=int, default=1, help="random views per expert frame")
    p.add_argument("--games", type=int, default=None, help="first N train games")
    p.add_argument("--per-family", type=int, default=None, help="few-shot: games per family")
    p.add_argument("--subset-seed", type=int, default=None, help="few-shot draw seed (--seed)")
    p.add_argument("--valid-games", type=int, default=120, help="valid_unseen games to score")
    p.add_argument("--valid-every", type=int, default=15)
    p.add_argument("--epochs", type=int, default=4)
    p.add_argument("--max-minutes", type=float, default=None, help="stop training after this")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--workers", type=int, default=2, help="processes rendering frames")
    p.add_argument("--batch-size", type=int, default=32)
    p.add_argument("--lr", type=float, default=3e-3)
    p.add_argument("--weight-decay", type=float, default=1e-4)
    p.add_argument("--depth-weight", type=float, default=0.5)
    p.add_argument("--grid", type=int, default=8, help="views in the PNG grid (0: none)")
    p.add_argument("--data", default=None, help="dataset folder (default: the default one)")
    p.add_argument(
        "--cache",
        default=None,
        help="folder for rendered frames (default: ~/.cache/hearth/perception; 'none': no cache)",
    )
    p.add_argument("--quiet", action="store_true")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Trains and writes the model (see the module's docs); returns the exit status."""
    args = _parser().parse_args(argv)
    import numpy as np
    import torch
    from torch.nn import functional

    from hearth.learn import perception as lp
    from hearth.learn.checkpoint import dataset_info
    from hearth.learn.demos import fewshot_subset

    torch.manual_seed(args.seed)
    torch.set_num_threads(args.threads)
    torch.use_deterministic_algorithms(True)
    say = (lambda *a: None) if args.quiet else (lambda *a: print(*a, flush=True))
    t0 = time.perf_counter()
    ids = None
    if args.per_family:
        seed = args.seed if args.subset_seed is None else args.subset_seed
        ids = fewshot_subset("train", args.per_family, seed, args.data)
    cache = None if args.cache == "none" else (args.cache or lp.default_cache())
    kw = {
        "every": args.every,
        "views": args.views,
        "workers": args.workers,
        "data": args.data,
        "cache": cache,
    }
    train = lp.build_frames(
        "train", args.size, games=args.games, game_ids=ids, seed=args.seed, **kw
    )
    valid = lp.build_frames(
        "valid_unseen",
        args.size,
        games=args.valid_games,
        seed=args.seed + 1,
        **{**kw, "every": args.valid_every},
    )
    t_frames = time.perf_counter() - t0
    n = len(train["rgb"])
    say(f"frames: {n} train, {len(valid['rgb'])} valid_unseen ({t_frames:.0f} s)")
    cfg = lp.PerceptionConfig(args.size, tuple(int(w) for w in args.widths.split(",")))
    model = lp.build_model(cfg)
    say(f"model: {lp.count_parameters(model)} parameters")
    counts = np.bincount(train["classes"].reshape(-1), minlength=lp.NUM_CLASSES).astype(float)
    freq = counts / counts.sum()
    med = np.median(freq[freq > 0])
    weights = np.where(freq > 0, np.clip(np.sqrt(med / np.maximum(freq, 1e-12)), 0.1, 10), 0.0)
    weight = torch.tensor(weights, dtype=torch.float32)
    bins = (
        torch.from_numpy(np.stack([_core_bins(d) for d in train["depth"]]).astype(np.int64))
        if n
        else torch.zeros(0)
    )
    classes = torch.from_numpy(train["classes"].astype(np.int64))
    opt = torch.optim.AdamW(model.parameters(), lr=args.lr, weight_decay=args.weight_decay)
    steps = max(1, args.epochs * (n // args.batch_size))
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=args.lr, total_steps=steps)
    gen = torch.Generator().manual_seed(args.seed)
    curve, best, best_state = [], -1.0, None
    done_steps, t_train = 0, time.perf_counter()
    stop = False
    for epoch in range(args.epochs):
        model.train()
        order = torch.randperm(n, generator=gen)
        total, seen = 0.0, 0
        for b in range(n // args.batch_size):
            idx = order[b * args.batch_size : (b + 1) * args.batch_size]
            x = lp.to_input(train["rgb"][idx.numpy()])
            yc, yd = classes[idx], bins[idx]
            if torch.rand(1, generator=gen).item() < 0.5:
                x, yc, yd = x.flip(3), yc.flip(2), yd.flip(2)
            seg, dep = model(x)
            loss = functional.cross_entropy(
                seg, yc, weight=weight
            ) + args.depth_weight * functional.cross_entropy(dep, yd)
            opt.zero_grad()
            loss.backward()
            opt.step()
            if done_steps < steps - 1:
                sched.step()
            done_steps += 1
            total += float(loss.detach()) * len(idx)
            seen += len(idx)
            if b % 200 == 0:
                say(f"  epoch {epoch} batch {b}: loss {total / max(seen, 1):.3f}")
            if args.max_minutes and time.perf_counter() - t_train > args.max_minutes * 60:
                stop = True
                break
        pc, pd = lp.predict(model, valid["rgb"])
        m = lp.metrics(pc, valid["classes"], pd, valid["depth"])
        row = {
            "epoch": epoch,
            "loss": total / max(seen, 1),
            "miou": m["miou"],
            "pixel_accuracy": m["pixel_accuracy"],
            "abs_rel": m["abs_rel"],
            "delta1": m["delta1"],
            "minutes": (time.perf_counter() - t_train) / 60,
        }
        curve.append(row)
        say(json.dumps(row))
        if m["miou"] > best:
            best = m["miou"]
            best_state = {k: v.detach().clone() for k, v in model.state_dict().items()}
        if stop:
            break
    if best_state is not None:
        model.load_state_dict(best_state)
    t_train = time.perf_counter() - t_train
    pc, pd = lp.predict(model, valid["rgb"])
    final = lp.metrics(pc, valid["classes"], pd, valid["depth"])
    out = Path(args.out)
    folder = lp.write_perception(
        out / "perception",
        model,
        dataset=dataset_info(args.data, split="train", game_ids=ids, instances=n),
        seed=args.seed,
        metrics={"valid_unseen": final},
        training={
            "frames": n,
            "valid_frames": len(valid["rgb"]),
            "epochs_run": len(curve),
            "frame_seconds": round(t_frames, 1),
            "train_seconds": round(t_train, 1),
            "threads": args.threads,
            "args": {k: v for k, v in vars(args).items() if k not in ("out", "data", "quiet")},
        },
    )
    atomic_write(out / "curve_perception.json", json.dumps(curve, indent=1).encode())
    if args.grid:
        pick = np.linspace(0, len(valid["rgb"]) - 1, args.grid).astype(int)
        lp.grid_png(
            out / "perception_grid.png",
            valid["rgb"][pick],
            valid["classes"][pick],
            pc[pick],
            valid["depth"][pick],
            pd[pick],
        )
    say(f"wrote {folder} in {(time.perf_counter() - t0) / 60:.1f} min")
    say(json.dumps({k: v for k, v in final.items() if k != "per_class"}))
    return 0


def _core_bins(depth):
    import numpy as np

    from hearth import _core

    return _core.perception_depth_bins(np.asarray(depth, dtype=np.float32))


if __name__ == "__main__":
    raise SystemExit(main())
