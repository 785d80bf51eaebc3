"""``hearth train jarvis-modules``: trains JARVIS's learned modules as shipped.

These are the two language planners (EDH and TfD, :mod:`hearth.train.planner`), the
perception network (:mod:`hearth.train.perception`) and the Goal Transformer
(:mod:`hearth.train.goal_transformer`, over the encoder of the perception network trained
in the same run, else the shipped one), each with the settings of the shipped ones
(:data:`SHIPPED`), into ``OUT/planner_edh``, ``OUT/planner_tfd``, ``OUT/perception`` and
``OUT/goal_transformer``. Use them with ``--planner learned:OUT``, ``--perception
learned:OUT`` and ``--explorer goal_transformer:OUT``; ``--install`` also copies them over
the shipped ones in ``hearth/learn/weights`` (a source checkout). Same command, same
machine: same weights (fixed seeds and thread counts, deterministic algorithms, a fixed
number of epochs).
"""

from __future__ import annotations

import argparse
import shutil
import time
from typing import Any

#: The modules, in training order.
MODULES = ("planner_edh", "planner_tfd", "perception", "goal_transformer")
#: The training arguments of the shipped modules.
SHIPPED: dict[str, tuple[str, ...]] = {
    "planner_edh": ("--benchmark", "edh", "--epochs", "25", "--seed", "0"),
    "planner_tfd": ("--benchmark", "tfd", "--epochs", "40", "--seed", "0"),
    "perception": ("--epochs", "2", "--seed", "0"),
    "goal_transformer": ("--epochs", "6", "--seed", "0"),
}


def cmd_train(args: argparse.Namespace) -> int:
    """Runs ``hearth train jarvis-modules``."""
    from pathlib import Path

    from hearth.learn import planner as lp
    from hearth.train import goal_transformer as train_goal
    from hearth.train import perception as train_perception
    from hearth.train import planner as train_planner

    mains = {"perception": train_perception.main, "goal_transformer": train_goal.main}

    out = Path(args.out)
    for name in args.modules:
        t = time.monotonic()
        argv = ["--out", str(out), *SHIPPED[name]]
        if args.data:
            argv += ["--data", args.data]
        if args.quiet:
            argv.append("--quiet")
        if name == "goal_transformer" and "perception" in args.modules:
            argv += ["--perception", str(out / "perception")]
        code = mains.get(name, train_planner.main)(argv)
        if code != 0:
            return code
        print(f"{name}: {(time.monotonic() - t) / 60:.1f} min")
        if args.install:
            dest = lp.WEIGHTS / name
            tmp = dest.with_name(dest.name + ".new")
            shutil.rmtree(tmp, ignore_errors=True)
            shutil.copytree(out / name, tmp)
            shutil.rmtree(dest, ignore_errors=True)
            tmp.rename(dest)
            print(f"installed {dest}")
    return 0


def add_parser(sub: Any) -> None:
    """Adds ``train`` to the subcommands."""
    t = sub.add_parser("train", help="train JARVIS's learned modules as shipped")
    what = t.add_subparsers(dest="what", required=True, metavar="WHAT")
    j = what.add_parser(
        "jarvis-modules",
        help="the EDH and TfD language planners, the perception network, the Goal Transformer",
    )
    j.add_argument("--out", required=True, help="output folder (one subfolder per module)")
    j.add_argument(
        "--modules",
        nargs="+",
        choices=MODULES,
        default=list(MODULES),
        help="which modules (default: all)",
    )
    j.add_argument("--install", action="store_true", help="replace the shipped modules")
    j.add_argument("--data", help="dataset folder (default: the cache; generated if missing)")
    j.add_argument("--quiet", action="store_true")
    j.set_defaults(func=cmd_train)
