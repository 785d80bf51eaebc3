"""``hearth train jarvis-modules``: trains JARVIS's learned modules as shipped.

Today these are the two language planners (EDH and TfD, :mod:`hearth.train.planner`),
each with the settings of the shipped ones (:data:`SHIPPED`), into ``OUT/planner_edh``
and ``OUT/planner_tfd``. Use them with ``--planner learned:OUT``; ``--install`` also
copies them over the shipped ones in ``hearth/learn/weights`` (a source checkout).
Same command, same machine: same weights (one thread, fixed seeds, deterministic
algorithms, a fixed number of epochs).
"""

from __future__ import annotations

import argparse
import shutil
import time
from typing import Any

#: The training arguments of the shipped planners.
SHIPPED: dict[str, tuple[str, ...]] = {
    "edh": ("--epochs", "25", "--seed", "0"),
    "tfd": ("--epochs", "40", "--seed", "0"),
}


def cmd_train(args: argparse.Namespace) -> int:
    """Runs ``hearth train jarvis-modules``."""
    from pathlib import Path

    from hearth.learn import planner as lp
    from hearth.train import planner as train_planner

    out = Path(args.out)
    for bench in args.benchmarks:
        t = time.monotonic()
        argv = ["--benchmark", bench, "--out", str(out), *SHIPPED[bench]]
        if args.data:
            argv += ["--data", args.data]
        if args.quiet:
            argv.append("--quiet")
        code = train_planner.main(argv)
        if code != 0:
            return code
        print(f"planner_{bench}: {(time.monotonic() - t) / 60:.1f} min")
        if args.install:
            dest = lp.WEIGHTS / f"planner_{bench}"
            tmp = dest.with_name(dest.name + ".new")
            shutil.rmtree(tmp, ignore_errors=True)
            shutil.copytree(out / f"planner_{bench}", tmp)
            shutil.rmtree(dest, ignore_errors=True)
            tmp.rename(dest)
            print(f"installed {dest}")
    return 0


def add_parser(sub: Any) -> None:
    """Adds ``train`` to the subcommands."""
    t = sub.add_parser("train", help="train JARVIS's learned modules as shipped")
    what = t.add_subparsers(dest="what", required=True, metavar="WHAT")
    j = what.add_parser("jarvis-modules", help="the EDH and TfD language planners")
    j.add_argument("--out", required=True, help="output folder (planner_edh, planner_tfd)")
    j.add_argument(
        "--benchmarks",
        nargs="+",
        choices=("edh", "tfd"),
        default=["edh", "tfd"],
        help="which planners (default: both)",
    )
    j.add_argument("--install", action="store_true", help="replace the shipped planners")
    j.add_argument("--data", help="dataset folder (default: the cache; generated if missing)")
    j.add_argument("--quiet", action="store_true")
    j.set_defaults(func=cmd_train)
