"""Trains JARVIS's learned language planner (:mod:`hearth.learn.planner`).

Run ``python -m hearth.train.planner --benchmark edh --out runs/planner``. It reads the
train split's EDH or TfD instances (dialog, history subgoals, future subgoals), rewrites
every dialog afresh each epoch with :func:`hearth.learn.planner.augment` (``--augment 0``
turns that off), trains with teacher forcing (AdamW, label-smoothed cross-entropy), keeps
the epoch with the best greedy exact match on valid_seen, and writes
``OUT/planner_<benchmark>/`` (ONNX files, ``model.pt``, ``manifest.json``) and
``OUT/curve_<benchmark>.json``. The kept planner is then measured by the Rust evaluator's
beam search on valid_unseen and on the hand-written dialogs (TfD), and those numbers go
into the manifest too.

``--per-family N`` trains few-shot on :func:`hearth.learn.fewshot_subset` (N games per
family). Reproducible: fixed seeds, one thread by default and deterministic algorithms,
so the same command on the same machine writes the same weights (unless
``--max-minutes`` cuts training at a point that depends on speed).
"""

from __future__ import annotations

import argparse
import json
import random
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from hearth.data import atomic_write


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m hearth.train.planner", description=__doc__.split("\n")[0]
    )
    p.add_argument("--benchmark", choices=("edh", "tfd"), default="edh")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--per-family", type=int, default=None, help="few-shot: games per family")
    p.add_argument("--subset-seed", type=int, default=None, help="few-shot draw seed (--seed)")
    p.add_argument("--train-limit", type=int, default=None, help="first N train instances")
    p.add_argument("--valid-limit", type=int, default=None, help="first N valid_seen ones")
    p.add_argument("--unseen-limit", type=int, default=None, help="first N valid_unseen ones")
    p.add_argument("--no-measure", action="store_true", help="skip the beam-search numbers")
    p.add_argument(
        "--measure-only",
        action="store_true",
        help="only (re)measure the planner already in OUT/planner_<benchmark>",
    )
    p.add_argument("--epochs", type=int, default=30)
    p.add_argument("--max-minutes", type=float, default=None, help="stop training after this")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--batch-size", type=int, default=32)
    p.add_argument("--lr", type=float, default=1e-3)
    p.add_argument("--weight-decay", type=float, default=0.01)
    p.add_argument("--label-smoothing", type=float, default=0.1)
    p.add_argument("--augment", type=float, default=0.8, help="share of dialogs rewritten")
    p.add_argument("--d-model", type=int, default=128)
    p.add_argument("--layers", type=int, default=2)
    p.add_argument("--heads", type=int, default=4)
    p.add_argument("--ff", type=int, default=256)
    p.add_argument("--hidden", type=int, default=128)
    p.add_argument("--dropout", type=float, default=0.1)
    p.add_argument("--max-source", type=int, default=384)
    p.add_argument("--beam", type=int, default=4)
    p.add_argument(
        "--output",
        choices=("subgoals", "task"),
        default="subgoals",
        help="emit the future subgoals, or the TEACh task (expanded by the recipes)",
    )
    p.add_argument(
        "--no-canonical",
        action="store_true",
        help="read object mentions as plain words (no #Type tokens)",
    )
    p.add_argument("--data", default=None, help="dataset folder (default: the default one)")
    p.add_argument("--quiet", action="store_true")
    return p


def _batches(lengths: Sequence[int], size: int, rng: random.Random) -> list[list[int]]:
    """Shuffled batches of similar lengths."""
    perm = list(range(len(lengths)))
    rng.shuffle(perm)
    pool = 32 * size
    out: list[list[int]] = []
    for k in range(0, len(perm), pool):
        part = sorted(perm[k : k + pool], key=lambda i: lengths[i])
        out.extend(part[j : j + size] for j in range(0, len(part), size))
    rng.shuffle(out)
    return out


def _pad(rows: Sequence[Sequence[int]]):
    import torch

    n = max(1, max(len(r) for r in rows))
    t = torch.zeros(len(rows), n, dtype=torch.long)
    for i, r in enumerate(rows):
        t[i, : len(r)] = torch.tensor(list(r), dtype=torch.long)
    return t


def exact_match(model, sources, targets, batch_size: int, max_len: int) -> dict[str, float]:
    """Greedy exact match and mean edit accuracy (token level) on id lists."""
    from hearth.learn.planner import PAD, greedy_decode

    exact, edit = 0, 0.0
    order = sorted(range(len(sources)), key=lambda i: len(sources[i]))
    for k in range(0, len(order), batch_size):
        idx = order[k : k + batch_size]
        src = _pad([sources[i] for i in idx])
        preds = greedy_decode(model, src, src == PAD, max_len)
        for i, p in zip(idx, preds, strict=True):
            t = targets[i]
            exact += int(p == t)
            edit += 1 - _lev(p, t) / max(1, len(p), len(t))
    n = max(1, len(sources))
    return {"exact": exact / n, "edit": edit / n}


def _lev(a: Sequence[int], b: Sequence[int]) -> int:
    prev = list(range(len(b) + 1))
    for i, x in enumerate(a):
        cur = [i + 1]
        for j, y in enumerate(b):
            cur.append(min(prev[j] + (x != y), prev[j + 1] + 1, cur[j] + 1))
        prev = cur
    return prev[-1]


def measure(folder: Path, benchmark: str, data: Any, unseen_limit: int | None) -> dict[str, Any]:
    """Beam-search numbers of a written planner (the Rust evaluator's) on valid_unseen
    and, for TfD, the hand-written dialogs."""
    from hearth import _core
    from hearth.learn import planner as lp
    from hearth.learn.demos import manifest_sha256, open_split

    lp.ensure_runtime()
    sha = manifest_sha256(data)
    raws = [i.raw for i in open_split("valid_unseen", data).instances(benchmark)]
    raws = raws[:unseen_limit] if unseen_limit else raws
    out: dict[str, Any] = {
        "valid_unseen": _core.planner_quality(benchmark, raws, str(folder), sha)["all"]
    }
    if benchmark == "tfd":
        human = _core.human_tfd_instances()
        held = _core.human_dialogs_heldout()
        out["human"] = _core.planner_quality("tfd", human, str(folder), sha)["all"]
        out["human_heldout"] = _core.planner_quality(
            "tfd", [h for h, x in zip(human, held, strict=True) if x], str(folder), sha
        )["all"]
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """Trains (or, with ``--measure-only``, re-measures) a planner; returns the exit code."""
    args = _parser().parse_args(argv)
    import torch

    from hearth import _core
    from hearth.learn import planner as lp
    from hearth.learn.checkpoint import dataset_info
    from hearth.learn.demos import fewshot_subset

    torch.manual_seed(args.seed)
    torch.set_num_threads(args.threads)
    torch.use_deterministic_algorithms(True)
    say = (lambda *a: None) if args.quiet else (lambda *a: print(*a, flush=True))
    t0 = time.perf_counter()
    if args.measure_only:
        folder = Path(args.out) / f"planner_{args.benchmark}"
        manifest = lp.read_manifest(folder)
        manifest["metrics"]["beam"] = measure(folder, args.benchmark, args.data, args.unseen_limit)
        atomic_write(folder / "manifest.json", json.dumps(manifest, indent=1).encode())
        say(json.dumps(manifest["metrics"]["beam"]))
        return 0

    games = None
    if args.per_family:
        seed = args.seed if args.subset_seed is None else args.subset_seed
        games = set(fewshot_subset("train", args.per_family, seed, args.data))
    train = lp.split_examples("train", args.benchmark, args.data, games)
    if args.train_limit:
        train = train[: args.train_limit]
    valid = lp.split_examples("valid_seen", args.benchmark, args.data)
    if args.valid_limit:
        valid = valid[: args.valid_limit]
    extra = [
        w
        for phrase in [*lp._PHRASE_FORMS, *lp.CHATTER, *lp.OPENINGS]
        for w in _core.planner_words(phrase)
    ]
    canonical = not args.no_canonical
    src_vocab, tgt_vocab = lp.build_vocabularies(
        train, extra_words=extra, canonical=canonical, output=args.output
    )
    vocab = _core.PlannerVocab(src_vocab)
    tindex = {t: k for k, t in enumerate(tgt_vocab)}
    say(
        f"{len(train)} train / {len(valid)} valid_seen examples; vocab {len(src_vocab)} words, "
        f"{len(tgt_vocab)} subgoal tokens"
    )

    def targets(exs):
        return [[tindex[t] for t in e.targets(args.output) if t in tindex] for e in exs]

    train_tgt = targets(train)
    valid_src = vocab.ids_many([(e.dialog, e.history) for e in valid], args.max_source, canonical)
    valid_tgt = targets(valid)
    cfg = lp.PlannerConfig(
        source_vocab=len(src_vocab),
        target_vocab=len(tgt_vocab),
        d_model=args.d_model,
        layers=args.layers,
        heads=args.heads,
        ff=args.ff,
        hidden=args.hidden,
        dropout=args.dropout,
        max_source=args.max_source,
        max_output=300,
        beam=args.beam,
        canonical_objects=canonical,
        output=args.output,
    )
    model = lp.build_model(cfg)
    opt = torch.optim.AdamW(model.parameters(), lr=args.lr, weight_decay=args.weight_decay)
    steps_per_epoch = max(1, (len(train) + args.batch_size - 1) // args.batch_size)
    total = steps_per_epoch * args.epochs
    sched = torch.optim.lr_scheduler.OneCycleLR(
        opt, max_lr=args.lr, total_steps=total, pct_start=0.1
    )
    loss_fn = torch.nn.CrossEntropyLoss(ignore_index=lp.PAD, label_smoothing=args.label_smoothing)
    aug = lp.Augment()
    max_len = max((len(t) for t in valid_tgt + train_tgt), default=1) + 10
    curve: list[dict[str, Any]] = []
    best: tuple[float, float, int] | None = None
    best_state = None
    stopped = False
    for epoch in range(args.epochs):
        rng = random.Random(args.seed * 100_003 + epoch)
        dialogs = [
            lp.augment(e.dialog, rng, aug) if rng.random() < args.augment else e.dialog
            for e in train
        ]
        pairs = [(d, e.history) for d, e in zip(dialogs, train, strict=True)]
        srcs = vocab.ids_many(pairs, args.max_source, canonical)
        model.train()
        total_loss, n_tok = 0.0, 0
        te = time.perf_counter()
        for idx in _batches([len(s) for s in srcs], args.batch_size, rng):
            src = _pad([srcs[i] for i in idx])
            tgt = _pad([[lp.BOS, *train_tgt[i], lp.EOS] for i in idx])
            logits = model(src, src == lp.PAD, tgt[:, :-1])
            loss = loss_fn(logits.reshape(-1, logits.shape[-1]), tgt[:, 1:].reshape(-1))
            opt.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(model.parameters(), 1.0)
            opt.step()
            sched.step()
            k = int((tgt[:, 1:] != lp.PAD).sum())
            total_loss += float(loss.detach()) * k
            n_tok += k
        model.eval()
        v = exact_match(model, valid_src, valid_tgt, 64, max_len)
        row = {
            "epoch": epoch + 1,
            "train_loss": total_loss / max(1, n_tok),
            "valid_seen_exact": v["exact"],
            "valid_seen_edit": v["edit"],
            "epoch_s": time.perf_counter() - te,
        }
        curve.append(row)
        say(json.dumps(row))
        key = (v["exact"], v["edit"], -epoch)
        if best is None or key > best:
            best = key
            best_state = {k: t.detach().clone() for k, t in model.state_dict().items()}
        if args.max_minutes and time.perf_counter() - t0 > 60 * args.max_minutes:
            stopped = True
            break
    train_s = time.perf_counter() - t0
    assert best_state is not None and best is not None
    model.load_state_dict(best_state)
    out = Path(args.out)
    folder = out / f"planner_{args.benchmark}"
    dataset = dataset_info(
        args.data,
        benchmark=args.benchmark,
        split="train",
        game_ids=sorted(games) if games else None,
        instances=len(train),
    )
    metrics: dict[str, Any] = {
        "valid_seen_greedy_exact": best[0],
        "valid_seen_greedy_edit": best[1],
        "best_epoch": -best[2] + 1,
    }
    training = {
        "args": vars(args),
        "train_seconds": round(train_s, 1),
        "epochs_run": len(curve),
        "stopped_by_time": stopped,
    }
    info = dict(
        benchmark=args.benchmark,
        source_vocab=src_vocab,
        target_vocab=tgt_vocab,
        dataset=dataset,
        seed=args.seed,
        training=training,
    )
    lp.write_planner(folder, model, metrics=metrics, **info)
    if not args.no_measure:
        metrics["beam"] = measure(folder, args.benchmark, args.data, args.unseen_limit)
        lp.write_planner(folder, model, metrics=metrics, **info)
        say(json.dumps(metrics["beam"]))
    atomic_write(
        out / f"curve_{args.benchmark}.json",
        json.dumps({"curve": curve, "metrics": metrics, "training": training}, indent=1).encode(),
    )
    say(f"wrote {folder} ({train_s / 60:.1f} min of training)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
