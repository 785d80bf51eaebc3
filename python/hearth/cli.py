"""The ``hearth`` command line: ``demo``, ``render`` and ``bench``.

Run ``python -m hearth --help`` (or the ``hearth`` console script) for usage.
Every subcommand returns a process exit code; hearth errors are printed as one
line and give exit code 2.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

import hearth
from hearth.png import write_png

#: One floorplan of each room type, shown by ``hearth demo``.
DEMO_FLOORPLANS: tuple[tuple[str, int], ...] = (
    ("kitchen", 1),
    ("living_room", 201),
    ("bedroom", 301),
    ("bathroom", 401),
)

ACTIONS: list[str] = hearth.action_names()
PICKUP = ACTIONS.index("Pickup")


def _action_id(name: str) -> int:
    return ACTIONS.index(name)


def _describe(sim: hearth.Sim, result: dict[str, Any]) -> str:
    name = ACTIONS[result["action"]]
    if result["success"]:
        text = f"{name}: ok"
    else:
        text = f"{name}: failed ({result['failure']}: {result['failure_message']})"
    if result["target"] is not None:
        obj = sim.state()["objects"][result["target"]]
        text += f", target {obj['type']} #{obj['id']}"
    if result["events"]:
        text += ", events " + ", ".join(str(e) for e in result["events"])
    return text


def _pickup_point(sim: hearth.Sim) -> tuple[float, float] | None:
    """The image point of the visible pickupable object with the most pixels, if any."""
    frame = sim.render(300, 300)
    inst = frame["instance"]
    pickupable = {t["name"] for t in hearth.object_types() if "pickupable" in t["affordances"]}
    objects = sim.state()["objects"]
    ids, counts = np.unique(inst[inst > 0], return_counts=True)
    best: tuple[int, int] | None = None
    for iid, n in zip(ids.tolist(), counts.tolist(), strict=True):
        obj = objects[iid - 1]
        if obj["type"] in pickupable and (best is None or n > best[1]):
            best = (iid, n)
    if best is None:
        return None
    rows, cols = np.nonzero(inst == best[0])
    # The pixel of the object nearest to its centroid, so the point lies on it.
    k = int(np.argmin((rows - rows.mean()) ** 2 + (cols - cols.mean()) ** 2))
    return ((cols[k] + 0.5) / inst.shape[1], (rows[k] + 0.5) / inst.shape[0])


def cmd_demo(args: argparse.Namespace) -> int:
    """Plays a few actions in one home of each room type and writes pictures."""
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    script = ["Look Down", "Turn Right", "Turn Right", "Turn Right", "Turn Right"]
    summary = []
    for room, floorplan in DEMO_FLOORPLANS:
        sim = hearth.Sim(floorplan, args.seed)
        state = sim.state()
        print(
            f"== {room} (floorplan {floorplan}, seed {args.seed}): "
            f"{state['room']['width']:.2f} x {state['room']['depth']:.2f} m, "
            f"{sum(o['alive'] for o in state['objects'])} objects"
        )
        # Look down at the counters, then turn until a pickupable object is in view.
        point = None
        for name in script:
            print(f"  step {sim.steps + 1:2d} {_describe(sim, sim.step(_action_id(name)))}")
            point = _pickup_point(sim)
            if point is not None:
                break
        if point is None:
            result = sim.step(PICKUP, 0.5, 0.5)
            where = "the image centre (no pickupable object in view)"
        else:
            result = sim.step(PICKUP, *point)
            where = f"({point[0]:.2f}, {point[1]:.2f})"
        print(f"  step {sim.steps:2d} {_describe(sim, result)} [at {where}]")
        # Too far: walk towards it (a few steps at most) and try again.
        for _ in range(4):
            if result["failure"] != "too_far" or sim.done:
                break
            print(f"  step {sim.steps + 1:2d} {_describe(sim, sim.step(_action_id('Forward')))}")
            point = _pickup_point(sim)
            if point is None:
                break
            result = sim.step(PICKUP, *point)
            where = f"({point[0]:.2f}, {point[1]:.2f})"
            print(f"  step {sim.steps:2d} {_describe(sim, result)} [at {where}]")
        ego = write_png(out / f"{room}_ego.png", sim.render(300, 300)["rgb"])
        top = write_png(out / f"{room}_topdown.png", sim.top_down(40.0))
        held = sim.state()["agent"]["held"]
        summary.append((room, floorplan, sim.steps, sim.failures, held))
        print(f"  wrote {ego} and {top}")
    print("\nsummary")
    print(f"  {'room':<12} {'floorplan':>9} {'steps':>5} {'failures':>8}  holding")
    for room, floorplan, steps, failures, held in summary:
        holding = "nothing" if held is None else f"object #{held}"
        print(f"  {room:<12} {floorplan:>9} {steps:>5} {failures:>8}  {holding}")
    return 0


def cmd_render(args: argparse.Namespace) -> int:
    """Writes one egocentric or top-down picture of a home."""
    sim = hearth.Sim(args.floorplan, args.seed)
    image = (
        sim.top_down(args.px_per_metre) if args.topdown else sim.render(args.size, args.size)["rgb"]
    )
    path = write_png(args.out, image)
    print(f"wrote {path} ({image.shape[1]}x{image.shape[0]})")
    return 0


def _random_player(
    floorplans: Sequence[int], seed: int, render: int | None
) -> Callable[[int], int]:
    """A closure that takes ``n`` random steps (optionally rendering each) and returns ``n``.

    Actions are uniform over the 16 non-Stop follower actions with uniform random points,
    so interactions are included. Finished episodes restart from a snapshot.
    """
    sims = [hearth.Sim(fp, seed) for fp in floorplans]
    starts = [s.snapshot() for s in sims]
    rng = np.random.default_rng(seed)
    state = {"i": 0}

    def play(n: int) -> int:
        actions = rng.integers(1, 17, size=n).tolist()
        points = rng.random((n, 2)).tolist()
        for a, (x, y) in zip(actions, points, strict=True):
            i = state["i"]
            sim = sims[i]
            if sim.done:
                sim.restore(starts[i])
                state["i"] = (i + 1) % len(sims)
            sim.step(a, x, y)
            if render is not None:
                sim.render(render, render)
        return n

    return play


def _rate(play: Callable[[int], int], seconds: float) -> float:
    """Steps per second of ``play`` over about ``seconds`` of wall time."""
    play(5)  # warm up
    done, batch, start = 0, 8, time.perf_counter()
    while True:
        done += play(batch)
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            return done / elapsed
        # Aim the next batch at the time left, so slow cases do not overshoot much.
        batch = max(1, min(8192, int(done / elapsed * (seconds - elapsed)) + 1))


def cmd_bench(args: argparse.Namespace) -> int:
    """Measures steps per second through the Python API (median of several runs)."""
    floorplans = [1, 201, 301, 401]
    cases: list[tuple[str, int | None]] = [
        ("step (no rendering)", None),
        ("step + render 300x300", 300),
        ("step + render 128x128", 128),
    ]
    results: dict[str, Any] = {}
    print(f"hearth {hearth.__version__} bench: {args.runs} runs of {args.seconds:g} s each")
    for label, res in cases:
        play = _random_player(floorplans, args.seed, res)
        runs = [_rate(play, args.seconds) for _ in range(args.runs)]
        results[label] = {
            "median_steps_per_s": statistics.median(runs),
            "runs": runs,
            "resolution": res,
        }
        print(f"  {label:<24} {statistics.median(runs):>12,.0f} steps/s")
    report = {
        "version": hearth.__version__,
        "python": platform.python_version(),
        "machine": platform.machine(),
        "processor": platform.processor(),
        "floorplans": floorplans,
        "seconds_per_run": args.seconds,
        "runs": args.runs,
        "results": results,
    }
    text = json.dumps(report, indent=2)
    print(text)
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(text + "\n")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``hearth``."""
    p = argparse.ArgumentParser(prog="hearth", description=__doc__.splitlines()[0])
    p.add_argument("--version", action="version", version=f"hearth {hearth.__version__}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    demo = sub.add_parser("demo", help="play a few actions in each room type and write PNGs")
    demo.add_argument("--out", default="out/demo", help="output folder (default: out/demo)")
    demo.add_argument("--seed", type=int, default=0, help="episode seed (default: 0)")
    demo.set_defaults(func=cmd_demo)

    render = sub.add_parser("render", help="write one picture of a home")
    render.add_argument("--floorplan", type=int, required=True, help="floorplan id, e.g. 1")
    render.add_argument("--seed", type=int, default=0, help="episode seed (default: 0)")
    render.add_argument("--out", required=True, help="PNG file to write")
    render.add_argument("--size", type=int, default=300, help="image side in px (default: 300)")
    render.add_argument("--topdown", action="store_true", help="a top-down map instead")
    render.add_argument(
        "--px-per-metre", type=float, default=40.0, help="top-down scale (default: 40)"
    )
    render.set_defaults(func=cmd_render)

    bench = sub.add_parser("bench", help="measure steps per second through the Python API")
    bench.add_argument("--seconds", type=float, default=1.0, help="length of each run (s)")
    bench.add_argument("--runs", type=int, default=5, help="runs per case (median reported)")
    bench.add_argument("--seed", type=int, default=0, help="seed of scenes and actions")
    bench.add_argument("--json", help="also write the JSON report to this file")
    bench.set_defaults(func=cmd_bench)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Runs the command line; returns the exit code."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except hearth.HearthError as e:
        print(f"hearth {args.command}: error: {e}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # Output piped into a program that stopped reading (e.g. `| head`): not an error.
        sys.stderr.close()
        return 0
