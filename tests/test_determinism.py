"""Determinism from Python: same floorplan, seed and actions give the same bytes."""

from __future__ import annotations

import numpy as np

import hearth

from .conftest import make_sim, render


def _actions(seed: int, n: int) -> list[tuple[int, float, float]]:
    rng = np.random.default_rng(seed)
    ids = rng.integers(1, 17, size=n).tolist()  # everything but Stop, interactions included
    pts = rng.random((n, 2)).tolist()
    return [(a, x, y) for a, (x, y) in zip(ids, pts, strict=True)]


def _play(sim: hearth.Sim, actions: list[tuple[int, float, float]]) -> list[dict]:
    out = []
    for a, x, y in actions:
        if sim.done:
            break
        out.append(sim.step(a, x, y))
    return out


def test_same_inputs_same_state_and_frames() -> None:
    actions = _actions(7, 200)
    a, b = make_sim(1, 5), make_sim(1, 5)
    assert a.state_bytes() == b.state_bytes()
    ra, rb = _play(a, actions), _play(b, actions)
    assert ra == rb
    assert a.state_bytes() == b.state_bytes()
    fa, fb = render(a), render(b)
    for key in ("rgb", "depth", "instance"):
        assert fa[key].tobytes() == fb[key].tobytes(), key


def test_seeds_differ() -> None:
    assert make_sim(1, 0).state_bytes() != make_sim(1, 1).state_bytes()


def test_floorplan_fixes_the_room() -> None:
    a, b = make_sim(301, 0).state(), make_sim(301, 9).state()
    assert a["room"] == b["room"]
    fixed = {t["name"] for t in hearth.object_types() if t["fixed"]}
    furniture_a = [(o["type"], o["position"]) for o in a["objects"] if o["type"] in fixed]
    furniture_b = [(o["type"], o["position"]) for o in b["objects"] if o["type"] in fixed]
    assert furniture_a == furniture_b


def test_snapshot_restore_replays_identically() -> None:
    sim = make_sim(1, 2)
    first, rest = _actions(3, 40), _actions(4, 120)
    _play(sim, first)
    snap = sim.snapshot()
    assert snap.steps == sim.steps and snap.floorplan == 1 and snap.seed == 2
    at_snapshot = sim.state_bytes()
    results = _play(sim, rest)
    end_state, end_frame = sim.state_bytes(), render(sim)["rgb"].tobytes()
    steps, failures = sim.steps, sim.failures

    sim.restore(snap)
    assert sim.state_bytes() == at_snapshot
    assert _play(sim, rest) == results
    assert sim.state_bytes() == end_state
    assert render(sim)["rgb"].tobytes() == end_frame
    assert (sim.steps, sim.failures) == (steps, failures)

    # A snapshot restores into another Sim of the same home as well.
    other = make_sim(1, 2)
    other.restore(snap)
    assert other.state_bytes() == at_snapshot


def test_restore_from_another_home_becomes_that_episode() -> None:
    kitchen, bathroom = make_sim(1, 0), make_sim(401, 4)
    bathroom.step(3)
    kitchen.restore(bathroom.snapshot())
    assert (kitchen.floorplan, kitchen.seed, kitchen.steps) == (401, 4, 1)
    assert kitchen.state_bytes() == bathroom.state_bytes()
    actions = _actions(11, 60)
    assert _play(kitchen, actions) == _play(bathroom, actions)
    assert kitchen.state_bytes() == bathroom.state_bytes()
    assert render(kitchen)["rgb"].tobytes() == render(bathroom)["rgb"].tobytes()


def test_restore_reopens_a_finished_episode() -> None:
    sim = make_sim(401, 0)
    snap = sim.snapshot()
    sim.step(0)
    assert sim.done
    sim.restore(snap)
    assert not sim.done and sim.steps == 0
    sim.step(3)
    assert sim.steps == 1
