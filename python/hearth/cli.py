"""The ``hearth`` command line: ``demo``, ``render``, ``bench``, ``generate``, ``eval``, ``report``.

Run ``python -m hearth --help`` (or the ``hearth`` console script) for usage.
Every subcommand returns a process exit code; hearth errors are printed as one
line and give exit code 2.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

import hearth
from hearth import cli_data, cli_eval, cli_train, fewshot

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


def _pickable(sim: hearth.Sim) -> set[int]:
    pickupable = {t["name"] for t in hearth.object_types() if "pickupable" in t["affordances"]}
    return {o["id"] for o in sim.state()["objects"] if o["type"] in pickupable}


def _point_on(inst: np.ndarray, iid: int) -> tuple[float, float]:
    """The pixel of instance ``iid`` nearest to its centroid, as a relative point."""
    rows, cols = np.nonzero(inst == iid)
    k = int(np.argmin((rows - rows.mean()) ** 2 + (cols - cols.mean()) ** 2))
    return ((cols[k] + 0.5) / inst.shape[1], (rows[k] + 0.5) / inst.shape[0])


def _pickup_point(sim: hearth.Sim, only: int | None = None) -> tuple[float, float] | None:
    """The image point of the nearest visible pickupable object (or of object ``only``)."""
    frame = sim.render(300, 300)
    inst, depth = frame["instance"], frame["depth"]
    wanted = _pickable(sim) if only is None else {only}
    best: tuple[float, int] | None = None
    for iid in np.unique(inst[inst > 0]).tolist():
        if iid - 1 in wanted:
            d = float(np.median(depth[inst == iid]))
            if best is None or d < best[0]:
                best = (d, iid)
    return None if best is None else _point_on(inst, best[1])


def _step(sim: hearth.Sim, name: str, point: tuple[float, float] | None = None) -> dict:
    """Takes an action by name, prints its outcome, and returns the result."""
    result = sim.step(_action_id(name), *(point or (0.5, 0.5)))
    where = "" if point is None else f" at ({point[0]:.2f}, {point[1]:.2f})"
    print(f"  step {sim.steps:2d} {_describe(sim, result)}{where}")
    return result


def _play_demo(sim: hearth.Sim) -> None:
    """Looks around for something to pick up, walks up to it and picks it up."""
    # A full turn at eye level, then a look down and another turn: stop at the first view
    # with a pickupable object in it.
    look_around = ["Turn Right"] * 4 + ["Look Down"] + ["Turn Right"] * 3
    point = _pickup_point(sim)
    for name in look_around:
        if point is not None:
            break
        _step(sim, name)
        point = _pickup_point(sim)
    if point is None:
        _step(sim, "Pickup", (0.5, 0.5))
        print("  (no pickupable object in view; tried the image centre)")
        return
    result = _step(sim, "Pickup", point)
    if result["failure"] == "too_far" and result["target"] is not None:
        _approach(sim, result["target"])


_HEADINGS = {0: (0, 1), 90: (1, 0), 180: (0, -1), 270: (-1, 0)}


def _approach(sim: hearth.Sim, target: int) -> None:
    """Walks towards object ``target`` (a 0.25 m step at a time) until it can be picked up."""
    for _ in range(10):
        if sim.done:
            return
        state = sim.state()
        agent, obj = state["agent"], state["objects"][target]
        dx, dz = obj["position"][0] - agent["x"], obj["position"][2] - agent["z"]
        fx, fz = _HEADINGS[agent["heading"]]
        along, side = dx * fx + dz * fz, dx * fz - dz * fx
        moves = [
            "Forward" if along > 0 else "Backward",
            "Pan Right" if side > 0 else "Pan Left",
        ]
        if abs(side) > abs(along):
            moves.reverse()
        # The move along the larger offset first; the other if that one is blocked.
        if not _step(sim, moves[0])["success"] and not _step(sim, moves[1])["success"]:
            return
        point = _pickup_point(sim, target)
        if point is None and sim.state()["agent"]["pitch"] < 60:
            _step(sim, "Look Down")
            point = _pickup_point(sim, target)
        if point is None:
            continue
        if _step(sim, "Pickup", point)["failure"] != "too_far":
            return


def cmd_demo(args: argparse.Namespace) -> int:
    """Plays a few actions in one home of each room type and writes pictures, then
    evaluates the baseline agents on a sample of valid_unseen EDH."""
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    summary = []
    for room, floorplan in DEMO_FLOORPLANS:
        sim = hearth.Sim(floorplan, args.seed)
        state = sim.state()
        print(
            f"== {room} (floorplan {floorplan}, seed {args.seed}): "
            f"{state['room']['width']:.2f} x {state['room']['depth']:.2f} m, "
            f"{sum(o['alive'] for o in state['objects'])} objects"
        )
        _play_demo(sim)
        ego = hearth.write_png(out / f"{room}_ego.png", sim.render(300, 300)["rgb"])
        top = hearth.write_png(out / f"{room}_topdown.png", sim.top_down(40.0))
        held = sim.state()["agent"]["held"]
        summary.append((room, floorplan, sim.steps, sim.failures, held))
        print(f"  wrote {ego} and {top}")
    print("\nsummary")
    print(f"  {'room':<12} {'floorplan':>9} {'steps':>5} {'failures':>8}  holding")
    objects = {}
    for room, floorplan, steps, failures, held in summary:
        holding = "nothing"
        if held is not None:
            objects = hearth.Sim(floorplan, args.seed).state()["objects"]
            holding = f"{objects[held]['type']} #{held}"
        print(f"  {room:<12} {floorplan:>9} {steps:>5} {failures:>8}  {holding}")
    if args.limit > 0:
        _demo_benchmark(args, out)
    return 0


#: The agents ``hearth demo`` evaluates on a sample of valid_unseen EDH.
DEMO_AGENTS: tuple[str, ...] = ("jarvis", "expert", "random")


def _demo_benchmark(args: argparse.Namespace, out: Path) -> None:
    """Evaluates the demo agents on the first instances of valid_unseen EDH."""
    from hearth import cli_eval
    from hearth import evaluation as evaluate

    print(f"\n== EDH valid_unseen, first {args.limit} instances (default dataset)")
    folders = []
    for agent in DEMO_AGENTS:
        folder = out / f"eval_{agent}_edh_valid_unseen_{args.limit}"
        evaluate.run(agent, "edh", "valid_unseen", folder, limit=args.limit, dataset=args.data)
        folders.append(str(folder))
    print()
    print(cli_eval.report(folders))


def cmd_render(args: argparse.Namespace) -> int:
    """Writes one egocentric or top-down picture of a home."""
    sim = hearth.Sim(args.floorplan, args.seed)
    image = (
        sim.top_down(args.px_per_metre) if args.topdown else sim.render(args.size, args.size)["rgb"]
    )
    path = hearth.write_png(args.out, image)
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


def _bench_modules(runs: int, seed: int) -> dict[str, Any]:
    """Per-call times (ms, one thread) of JARVIS's shipped learned modules: perception on a
    300 px frame (shrink, network, decoding) and a TfD plan."""
    import numpy as np

    from hearth import _core
    from hearth.learn import perception as lperc
    from hearth.learn import planner as lp

    lp.ensure_runtime()
    frames = []
    for k, fp in enumerate((1, 201, 301, 401)):
        sim = _core.Sim(fp, seed + k)
        rng = np.random.default_rng(seed + k)
        for _ in range(25):
            frames.append(sim.render(300, 300)["rgb"])
            sim.step(int(rng.integers(1, 9)), 0.5, 0.5)
    core = _core.PerceptionCore(str(lperc.WEIGHTS / "perception"))
    times = []
    for _ in range(runs):
        for f in frames:
            t = time.perf_counter()
            core.predict(f)
            times.append(1000 * (time.perf_counter() - t))
    planner = _core.PlannerCore(str(lp.WEIGHTS / "planner_tfd"))
    said = [("Commander", "Make a sandwich: toast two slices of bread and add a tomato slice")]
    plan_ms = []
    for _ in range(runs * 4):
        t = time.perf_counter()
        planner.plan(said)
        plan_ms.append(1000 * (time.perf_counter() - t))
    out = {
        "perception_ms_median": statistics.median(times),
        "perception_ms_p90": float(np.percentile(times, 90)),
        "perception_size": core.size,
        "planner_tfd_ms_median": statistics.median(plan_ms),
    }
    print(
        f"  {'perception per frame (300 px in, ' + str(core.size) + ' px net)':<44} "
        f"{out['perception_ms_median']:>9.2f} ms (p90 {out['perception_ms_p90']:.2f})"
    )
    print(f"  {'TfD planner per plan':<44} {out['planner_tfd_ms_median']:>9.2f} ms")
    return out


def cmd_bench(args: argparse.Namespace) -> int:
    """Measures steps per second through the Python API (median of several runs)."""
    floorplans = [1, 201, 301, 401]
    cases: list[tuple[str, int | None]] = [
        ("step (no rendering)", None),
        ("step + render 300x300", 300),
        ("step + render 128x128", 128),
    ]
    results: dict[str, Any] = {}
    load_before = os.getloadavg() if hasattr(os, "getloadavg") else None
    print(
        f"hearth {hearth.__version__} bench: {args.runs} runs of {args.seconds:g} s each"
        + (f" (load average {load_before[0]:.2f})" if load_before else "")
    )
    for label, res in cases:
        play = _random_player(floorplans, args.seed, res)
        runs = [_rate(play, args.seconds) for _ in range(args.runs)]
        results[label] = {
            "median_steps_per_s": statistics.median(runs),
            "runs": runs,
            "resolution": res,
        }
        print(f"  {label:<44} {statistics.median(runs):>12,.0f} steps/s")
    if not args.no_envs:
        from hearth.bench_envs import bench_envs, long_run

        results.update(bench_envs(args.seconds, args.runs, args.seed, args.num_envs))
        if args.long_run:
            results["long run"] = long_run(args.long_run, args.num_envs or 8, args.seed)
            lr = results["long run"]
            print(
                f"  long run: {lr['env_steps']:,} vector env steps in {lr['seconds']:.1f} s, "
                f"RSS {lr['rss_mib_before']:.1f} -> {lr['rss_mib_after']:.1f} MiB"
            )
    if args.modules:
        results["learned modules"] = _bench_modules(args.runs, args.seed)
    report = {
        "version": hearth.__version__,
        "python": platform.python_version(),
        "machine": platform.machine(),
        "processor": platform.processor(),
        "floorplans": floorplans,
        "cores": os.cpu_count(),
        "load_average_before": load_before,
        "load_average_after": os.getloadavg() if hasattr(os, "getloadavg") else None,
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

    demo = sub.add_parser(
        "demo", help="act in each room type (PNGs), then evaluate agents on a sample of EDH"
    )
    demo.add_argument("--out", default="out/demo", help="output folder (default: out/demo)")
    demo.add_argument("--seed", type=int, default=0, help="episode seed (default: 0)")
    demo.add_argument(
        "--limit",
        type=int,
        default=40,
        help="EDH valid_unseen instances to evaluate the agents on (0: none; default 40)",
    )
    demo.add_argument("--data", help="dataset folder (default: the cache; generated if missing)")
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
    bench.add_argument("--no-envs", action="store_true", help="skip the Gymnasium env cases")
    bench.add_argument(
        "--num-envs", type=int, default=0, help="N of the vector env cases (default 8)"
    )
    bench.add_argument(
        "--modules",
        action="store_true",
        help="also time JARVIS's shipped learned modules per call (needs onnxruntime)",
    )
    bench.add_argument(
        "--long-run",
        type=int,
        default=0,
        metavar="STEPS",
        help="also step the vector env this many env steps and report RSS before/after",
    )
    bench.set_defaults(func=cmd_bench)

    cli_data.add_parser(sub)
    cli_eval.add_parsers(sub)
    fewshot.add_parser(sub)
    cli_train.add_parser(sub)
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
