"""Trains JARVIS's Goal Transformer (:mod:`hearth.learn.goal_transformer`).

Run ``python -m hearth.train.goal_transformer --out runs/gt``. It replays train-split games
(the first ``--games``, or a few-shot subset with ``--per-family``), encodes every frame
with the perception network's frozen encoder (``--perception``, default the shipped
network), trains the Transformer with cross-entropy on the expert's motions, keeps the
epoch with the best motion accuracy on valid_unseen games, and writes
``OUT/goal_transformer/`` and ``OUT/curve_goal_transformer.json``. Reproducible: fixed
seeds, deterministic algorithms and a fixed thread count.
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
        prog="python -m hearth.train.goal_transformer", description=__doc__.split("\n")[0]
    )
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument(
        "--perception",
        default=None,
        help="perception folder whose encoder reads the frames (default: the shipped one)",
    )
    p.add_argument("--games", type=int, default=600, help="first N train games")
    p.add_argument("--per-family", type=int, default=None, help="few-shot: games per family")
    p.add_argument("--subset-seed", type=int, default=None, help="few-shot draw seed (--seed)")
    p.add_argument("--valid-games", type=int, default=60, help="valid_unseen games to score")
    p.add_argument("--history", type=int, default=8, help="frames of history")
    p.add_argument("--d-model", type=int, default=64)
    p.add_argument("--layers", type=int, default=2)
    p.add_argument("--heads", type=int, default=4)
    p.add_argument("--ff", type=int, default=128)
    p.add_argument("--dropout", type=float, default=0.1)
    p.add_argument("--epochs", type=int, default=6)
    p.add_argument("--batch-size", type=int, default=64)
    p.add_argument("--lr", type=float, default=1e-3)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--workers", type=int, default=2, help="processes replaying games")
    p.add_argument("--data", default=None, help="dataset folder (default: the default one)")
    p.add_argument("--quiet", action="store_true")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Trains and writes the model (see the module's docs); returns the exit status."""
    args = _parser().parse_args(argv)
    import numpy as np
    import torch
    from torch.nn import functional

    from hearth.learn import goal_transformer as lg
    from hearth.learn import perception as lperc
    from hearth.learn.checkpoint import dataset_info
    from hearth.learn.demos import fewshot_subset

    torch.manual_seed(args.seed)
    torch.set_num_threads(args.threads)
    torch.use_deterministic_algorithms(True)
    say = (lambda *a: None) if args.quiet else (lambda *a: print(*a, flush=True))
    t0 = time.perf_counter()
    pfolder = Path(args.perception) if args.perception else lperc.WEIGHTS / "perception"
    pmodel, pman = lperc.load_model(pfolder)
    encoder = lg.build_encoder(pmodel)
    size = pman["size"]
    ids = None
    if args.per_family:
        seed = args.seed if args.subset_seed is None else args.subset_seed
        ids = fewshot_subset("train", args.per_family, seed, args.data)
    kw = {"workers": args.workers, "data": args.data}
    train = lg.build_steps("train", size, games=None if ids else args.games, game_ids=ids, **kw)
    valid = lg.build_steps("valid_unseen", size, games=args.valid_games, **kw)
    t_replay = time.perf_counter() - t0
    tf, vf = lg.encode_games(encoder, train), lg.encode_games(encoder, valid)
    for g in (*train, *valid):
        del g["frames"]
    t_encode = time.perf_counter() - t0 - t_replay
    items = lg.windows(train, args.history)
    vitems = lg.windows(valid, args.history)
    say(
        f"{len(train)} train games, {len(items)} motions; {len(valid)} valid_unseen games, "
        f"{len(vitems)} motions (replay {t_replay:.0f} s, encode {t_encode:.0f} s)"
    )
    cfg = lg.GoalConfig(
        feature_dim=int(tf[0].shape[1]),
        history=args.history,
        d_model=args.d_model,
        layers=args.layers,
        heads=args.heads,
        ff=args.ff,
        dropout=args.dropout,
        size=size,
    )
    model = lg.build_model(cfg)
    opt = torch.optim.AdamW(model.parameters(), lr=args.lr, weight_decay=0.01)
    steps = max(1, args.epochs * max(1, len(items) // args.batch_size))
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=args.lr, total_steps=steps)

    def accuracy(games, feats, its) -> float:
        model.eval()
        right = 0
        with torch.no_grad():
            for k in range(0, len(its), 512):
                x, a, v, s, y = lg.batch(games, feats, its[k : k + 512], args.history)
                right += int((model(x, a, v, s).argmax(1) == y).sum())
        return right / max(len(its), 1)

    curve, best, best_state, done = [], -1.0, None, 0
    t_train = time.perf_counter()
    for epoch in range(args.epochs):
        model.train()
        order = lg.shuffled(items, args.seed * 1000 + epoch)
        total = 0.0
        nb = max(1, len(order) // args.batch_size)
        for b in range(nb):
            x, a, v, s, y = lg.batch(
                train, tf, order[b * args.batch_size : (b + 1) * args.batch_size], args.history
            )
            loss = functional.cross_entropy(model(x, a, v, s), y)
            opt.zero_grad()
            loss.backward()
            opt.step()
            if done < steps - 1:
                sched.step()
            done += 1
            total += float(loss.detach())
        acc = accuracy(valid, vf, vitems)
        row = {
            "epoch": epoch,
            "loss": total / nb,
            "valid_unseen_accuracy": acc,
            "minutes": (time.perf_counter() - t_train) / 60,
        }
        curve.append(row)
        say(json.dumps(row))
        if acc > best:
            best = acc
            best_state = {k: v.detach().clone() for k, v in model.state_dict().items()}
    if best_state is not None:
        model.load_state_dict(best_state)
    model.eval()
    ys = (
        np.concatenate(
            [
                lg.batch(valid, vf, vitems[k : k + 512], args.history)[4].numpy()
                for k in range(0, len(vitems), 512)
            ]
        )
        if vitems
        else np.zeros(0)
    )
    majority = float(np.bincount(ys, minlength=6).max() / max(len(ys), 1)) if len(ys) else 0.0
    metrics = {
        "valid_unseen": {
            "accuracy": accuracy(valid, vf, vitems),
            "majority": majority,
            "motions": len(vitems),
        },
    }
    folder = lg.write_goal_transformer(
        Path(args.out) / "goal_transformer",
        model,
        encoder,
        dataset=dataset_info(args.data, split="train", game_ids=ids, instances=len(train)),
        perception={"folder": pfolder.name, "sha256": lperc.digest(pfolder)},
        seed=args.seed,
        metrics=metrics,
        training={
            "games": len(train),
            "motions": len(items),
            "epochs": len(curve),
            "replay_seconds": round(t_replay, 1),
            "encode_seconds": round(t_encode, 1),
            "train_seconds": round(time.perf_counter() - t_train, 1),
            "threads": args.threads,
            "args": {k: v for k, v in vars(args).items() if k not in ("out", "data", "quiet")},
        },
    )
    atomic_write(
        Path(args.out) / "curve_goal_transformer.json", json.dumps(curve, indent=1).encode()
    )
    say(f"wrote {folder} in {(time.perf_counter() - t0) / 60:.1f} min: {json.dumps(metrics)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
