"""``hearth generate``: write a TEACh-style dataset to the cache directory.

Prints the counts per split, per task family (games, EDH instances, mean
reference length L*, expert rejection rate) and per room type, and the time it
took. Same arguments, same bytes.
"""

from __future__ import annotations

import argparse
import time
from typing import Any

from hearth import data, ray_backend


def _size(text: str) -> tuple[str, int]:
    name, sep, n = text.partition("=")
    if not sep or not n.isdigit() or int(n) < 1:
        raise argparse.ArgumentTypeError(f"expected SPLIT=N with N >= 1, got {text!r}")
    if name not in data.SPLITS:
        raise argparse.ArgumentTypeError(
            f"unknown split {name!r}: expected one of {', '.join(data.SPLITS)}"
        )
    return name, int(n)


def summary(manifest: dict[str, Any]) -> str:
    """The Markdown tables of a dataset manifest."""
    out = ["| split | games | EDH | TfD | TATC | floorplans |", "|---|---:|---:|---:|---:|---:|"]
    for name, s in manifest["splits"].items():
        c = s["counts"]
        out.append(
            f"| {name} | {c['games']} | {c['edh']} | {c['tfd']} | {c['tatc']} "
            f"| {len(s['floorplans'])} |"
        )
    for name, s in manifest["splits"].items():
        out += [
            "",
            f"**{name}** by family",
            "",
            "| family | games | EDH | mean L* | expert attempts | rejected |",
            "|---|---:|---:|---:|---:|---:|",
        ]
        for fam, f in s["by_family"].items():
            rate = f["rejection_rate"]
            rej = "-" if rate is None else f"{100 * rate:.1f} %"
            out.append(
                f"| {fam} | {f['games']} | {f['edh']} | {f['mean_ref_len']} "
                f"| {f['attempts']} | {rej} |"
            )
        out += ["", f"**{name}** by room type", "", "| room | games | EDH |", "|---|---:|---:|"]
        out += [f"| {r} | {v['games']} | {v['edh']} |" for r, v in s["by_room"].items()]
    return "\n".join(out)


def cmd_generate(args: argparse.Namespace) -> int:
    """Runs ``hearth generate``."""
    sizes = dict(data.DEFAULT_SIZES)
    if args.test:
        sizes.update(data.TEST_SIZES)
    if args.splits:
        wanted = [s.strip() for s in args.splits.split(",") if s.strip()]
        for s in wanted:
            _size(f"{s}=1")
        sizes = {s: sizes.get(s, data.TEST_SIZES.get(s, 1)) for s in wanted}
    sizes.update(dict(args.size or []))
    families = None
    if args.families:
        families = [f.strip() for f in args.families.split(",") if f.strip()]
    out = args.out or data.data_dir()
    t0 = time.monotonic()
    manifest = data.generate(
        out,
        sizes=sizes,
        seed=args.seed,
        families=families,
        expert=args.expert,
        dialogs=args.dialogs,
        workers=args.workers,
        force=args.force,
        progress=not args.quiet,
        backend=args.backend,
        address=args.address,
    )
    elapsed = time.monotonic() - t0
    print(summary(manifest))
    print()
    print(f"dataset {data.DATASET_VERSION} at {out} ({elapsed:.1f} s)")
    return 0


def add_parser(sub: Any) -> None:
    """Adds ``generate`` to the subcommands."""
    g = sub.add_parser(
        "generate",
        help="generate the TEACh-style dataset (games, EDH, TfD, TATC)",
        description=__doc__.splitlines()[0],
    )
    g.add_argument("--out", help="dataset folder (default: $HEARTH_DATA or ~/.cache/hearth/...)")
    g.add_argument("--seed", type=int, default=0, help="base seed (default: 0)")
    g.add_argument(
        "--size",
        type=_size,
        action="append",
        metavar="SPLIT=N",
        help="games in a split (repeatable; default train=1500 valid_seen=180 valid_unseen=600)",
    )
    g.add_argument("--splits", help="comma-separated splits to generate (default: the three)")
    g.add_argument("--test", action="store_true", help="also test_seen=180 and test_unseen=600")
    g.add_argument("--families", help="comma-separated TEACh families (default: all 12)")
    g.add_argument(
        "--expert",
        choices=["human", "shortest"],
        default="human",
        help="demonstrations: human-like (default) or shortest",
    )
    g.add_argument(
        "--dialogs",
        choices=list(data.DIALOG_STYLES),
        default="standard",
        help="dialog wording: standard (default) or varied (indirect requests, several "
        "steps per message, slips, folk object names, unsure hints, late answers)",
    )
    g.add_argument("--workers", type=int, default=0, help="threads (default: one per core)")
    g.add_argument("--force", action="store_true", help="replace an existing dataset")
    g.add_argument("--quiet", action="store_true", help="no progress bar")
    ray_backend.add_arguments(g)
    g.set_defaults(func=cmd_generate)
