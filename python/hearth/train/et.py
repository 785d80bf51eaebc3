"""Trains E.T. (:mod:`hearth.learn.et`) by imitation on replayed demonstrations.

Run ``python -m hearth.train.et --benchmark edh --out runs/et``. It replays the train
split's recorded games (:class:`hearth.learn.Demonstrations`), trains with teacher
forcing (AdamW, cross-entropy on the next action and, for interactions, the target
class), measures teacher-forced accuracy on valid_seen after every epoch, keeps the
epoch with the best valid_seen next-action accuracy, measures it on valid_unseen, and
writes ``OUT/et.pt`` (a :func:`hearth.learn.save_checkpoint` file) and ``OUT/curve.json``
(the training curve, timings and arguments).

``--per-family N`` trains few-shot on :func:`hearth.learn.fewshot_subset` (N games per
family); ``--train-limit N`` keeps the first N train instances; ``--max-minutes`` stops
training (not the final measurements) once that much time has passed.

Reproducible: fixed seeds, a fixed thread count (``--threads``, default 1) and
``torch.use_deterministic_algorithms(True)``, so the same command on the same machine
gives the same weights (and the same ``et.pt``), unless ``--max-minutes`` cuts the run
short at a point that depends on speed.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from hearth.data import atomic_write


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m hearth.train.et", description=__doc__.split("\n")[0]
    )
    p.add_argument("--benchmark", choices=("edh", "tfd"), default="edh")
    p.add_argument("--out", required=True, help="output folder (et.pt, curve.json)")
    p.add_argument("--per-family", type=int, default=None, help="few-shot: games per family")
    p.add_argument("--subset-seed", type=int, default=None, help="few-shot draw seed (--seed)")
    p.add_argument("--train-limit", type=int, default=None, help="first N train instances")
    p.add_argument("--valid-limit", type=int, default=None, help="first N valid_seen instances")
    p.add_argument("--unseen-limit", type=int, default=None, help="first N valid_unseen ones")
    p.add_argument("--no-unseen", action="store_true", help="skip the valid_unseen numbers")
    p.add_argument("--epochs", type=int, default=10)
    p.add_argument("--max-minutes", type=float, default=None, help="stop training after this")
    p.add_argument("--size", type=int, default=64, help="frame side in pixels")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--batch-size", type=int, default=8, help="episodes per batch")
    p.add_argument("--lr", type=float, default=1e-4)
    p.add_argument("--weight-decay", type=float, default=0.01)
    p.add_argument("--clip", type=float, default=1.0, help="gradient norm clip (0: none)")
    p.add_argument("--d-model", type=int, default=128)
    p.add_argument("--layers", type=int, default=2)
    p.add_argument("--heads", type=int, default=4)
    p.add_argument("--ff", type=int, default=256)
    p.add_argument("--dropout", type=float, default=0.1)
    p.add_argument("--max-dialog", type=int, default=192)
    p.add_argument("--max-history", type=int, default=64)
    p.add_argument("--max-steps", type=int, default=128)
    p.add_argument("--data", default=None, help="dataset folder (default: the default one)")
    p.add_argument("--cache-dir", default=None, help="keep replayed frames here")
    p.add_argument("--quiet", action="store_true")
    return p


def _batches(lengths: Sequence[int], batch_size: int, generator: Any) -> list[list[int]]:
    """Shuffled batches of similar lengths: a seeded permutation cut into pools of 32
    batches, each pool sorted by length and cut into batches, then the batches shuffled."""
    import torch

    perm = torch.randperm(len(lengths), generator=generator).tolist()
    pool = 32 * batch_size
    batches: list[list[int]] = []
    for k in range(0, len(perm), pool):
        part = sorted(perm[k : k + pool], key=lambda i: lengths[i])
        batches.extend(part[j : j + batch_size] for j in range(0, len(part), batch_size))
    order = torch.randperm(len(batches), generator=generator).tolist()
    return [batches[i] for i in order]


def _load(
    split: str, args: argparse.Namespace, config: Any, vocab: Any, limit: int | None, **kw: Any
) -> tuple[Any, list[dict[str, Any]]]:
    from hearth.learn.demos import Demonstrations
    from hearth.learn.et import windows

    demos = Demonstrations(
        split,
        benchmark=args.benchmark,
        size=args.size,
        data=args.data,
        cache_dir=args.cache_dir,
        vocabulary=vocab,
        limit=limit,
        **kw,
    )
    samples = [w for item in demos.episodes() for w in windows(item, config)]
    return demos, samples


def main(argv: Sequence[str] | None = None) -> int:
    """Trains, measures and writes the checkpoint and the curve."""
    args = _parser().parse_args(argv)
    import torch

    from hearth.learn import checkpoint as ckpt
    from hearth.learn.et import ETConfig, ETModel, collate, losses, num_classes, offline_metrics
    from hearth.learn.vocab import Vocabulary

    say = (lambda *a: None) if args.quiet else (lambda *a: print(*a, flush=True))
    torch.set_num_threads(args.threads)
    with contextlib.suppress(RuntimeError):  # already set in this process
        torch.set_num_interop_threads(args.threads)
    torch.use_deterministic_algorithms(True)
    torch.manual_seed(args.seed)
    np.random.seed(args.seed)

    t0 = time.perf_counter()
    vocab = Vocabulary.from_split("train", args.data)
    config = ETConfig(
        vocab_size=len(vocab),
        size=args.size,
        d_model=args.d_model,
        layers=args.layers,
        heads=args.heads,
        ff=args.ff,
        dropout=args.dropout,
        max_dialog=args.max_dialog,
        max_history=args.max_history,
        max_steps=args.max_steps,
        n_classes=num_classes(),
    )
    subset_seed = args.seed if args.subset_seed is None else args.subset_seed
    train, train_samples = _load(
        "train", args, config, vocab, args.train_limit, per_family=args.per_family, seed=subset_seed
    )
    _, valid_samples = _load("valid_seen", args, config, vocab, args.valid_limit)
    if not train_samples or not valid_samples:
        from hearth._core import DatasetError

        raise DatasetError("no training or validation instances (check --per-family / limits)")
    replay_s = time.perf_counter() - t0
    n_frames = sum(len(s["target_actions"]) for s in train_samples)
    say(
        f"{len(train)} train instances ({len(train.game_ids)} games, {n_frames} steps), "
        f"{len(valid_samples)} valid_seen windows; replayed in {replay_s:.0f} s"
    )

    model = ETModel(config)
    opt = torch.optim.AdamW(model.parameters(), lr=args.lr, weight_decay=args.weight_decay)
    gen = torch.Generator().manual_seed(args.seed)
    lengths = [
        len(s["dialog"]) + len(s["history_actions"]) + 2 * len(s["target_actions"])
        for s in train_samples
    ]
    curve: list[dict[str, Any]] = []
    best: tuple[float, int, dict[str, Any], dict[str, Any]] | None = None
    start = time.perf_counter()
    budget = None if args.max_minutes is None else 60.0 * args.max_minutes
    stopped = False
    for epoch in range(1, args.epochs + 1):
        model.train()
        tot = {"loss": 0.0, "steps": 0, "action_correct": 0, "class_correct": 0, "inter": 0}
        for idx in _batches(lengths, args.batch_size, gen):
            if budget is not None and time.perf_counter() - start > budget:
                stopped = True
                break
            loss, st = losses(model, collate([train_samples[i] for i in idx]))
            opt.zero_grad(set_to_none=True)
            loss.backward()
            if args.clip > 0:
                torch.nn.utils.clip_grad_norm_(model.parameters(), args.clip)
            opt.step()
            tot["loss"] += st["loss"] * st["steps"]
            tot["steps"] += st["steps"]
            tot["action_correct"] += st["action_correct"]
            tot["class_correct"] += st["class_correct"]
            tot["inter"] += st["interactions"]
        if tot["steps"] == 0:
            break
        valid = offline_metrics(model, valid_samples)
        row = {
            "epoch": epoch,
            "train_loss": tot["loss"] / tot["steps"],
            "train_action_acc": tot["action_correct"] / tot["steps"],
            "train_class_acc": tot["class_correct"] / max(1, tot["inter"]),
            "valid_seen": valid,
            "seconds": time.perf_counter() - start,
            "complete": not stopped,
        }
        curve.append(row)
        say(
            f"epoch {epoch:>3}  loss {row['train_loss']:.3f}  train acc "
            f"{row['train_action_acc']:.3f}  valid_seen action {valid['action_acc']:.3f} "
            f"class {valid['class_acc']:.3f} stop {valid['stop_acc']:.3f}  "
            f"[{row['seconds'] / 60:.1f} min]"
        )
        if best is None or valid["action_acc"] > best[0]:
            state = {k: v.detach().clone() for k, v in model.state_dict().items()}
            best = (valid["action_acc"], epoch, state, valid)
        if stopped:
            break
    train_s = time.perf_counter() - start
    if best is None:
        from hearth._core import InvalidOptionError

        raise InvalidOptionError("no training step ran: raise --max-minutes or --epochs")
    _, best_epoch, state, best_valid = best
    model.load_state_dict(state)
    metrics: dict[str, Any] = {"best_epoch": best_epoch, "valid_seen": best_valid}
    if not args.no_unseen:
        _, unseen = _load("valid_unseen", args, config, vocab, args.unseen_limit)
        metrics["valid_unseen"] = offline_metrics(model, unseen)
        say(
            f"valid_unseen (epoch {best_epoch}): action {metrics['valid_unseen']['action_acc']:.3f}"
            f" class {metrics['valid_unseen']['class_acc']:.3f}"
        )
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    recorded = {k: v for k, v in vars(args).items() if k not in ("out", "quiet")}
    dataset = ckpt.dataset_info(
        args.data,
        benchmark=args.benchmark,
        split="train",
        game_ids=train.game_ids if args.per_family is not None else None,
        instances=len(train),
    )
    path = ckpt.save_checkpoint(
        out / "et.pt",
        model.state_dict(),
        kind="et",
        config=config.to_dict(),
        vocabularies={"dialog": vocab},
        dataset=dataset,
        seed=args.seed,
        metrics=metrics,
        extra={"args": recorded, "train_instances": len(train), "train_steps": n_frames},
    )
    report = {
        "args": recorded,
        "train_instances": len(train),
        "train_games": len(train.game_ids),
        "train_steps": n_frames,
        "replay_seconds": replay_s,
        "train_seconds": train_s,
        "stopped_by_time": stopped,
        "curve": curve,
        "metrics": metrics,
        "checkpoint": str(path),
        "checkpoint_bytes": path.stat().st_size,
    }
    files = {"curve.json": report}
    if args.per_family is not None:  # the few-shot games, next to the checkpoint too
        files["fewshot_games.json"] = {
            "per_family": args.per_family,
            "seed": subset_seed,
            "games": train.game_ids,
        }
    for name, obj in files.items():
        atomic_write(out / name, json.dumps(obj, indent=1) + "\n")
    say(
        f"wrote {path} ({path.stat().st_size / 1e6:.1f} MB); trained {train_s / 60:.1f} min, "
        f"best epoch {best_epoch}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
