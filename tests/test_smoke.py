"""Random play through the Python API raises nothing and keeps the counters consistent."""

from __future__ import annotations

import numpy as np
import pytest

import hearth

from .conftest import FLOORPLANS, make_sim


@pytest.mark.slow
def test_random_actions_2000_steps() -> None:
    rng = np.random.default_rng(0)
    sims = [make_sim(fp, int(rng.integers(0, 1000))) for fp in (*FLOORPLANS, 17, 229)]
    codes = set(hearth.failure_codes())
    n_objects = {id(s): len(s.state()["objects"]) for s in sims}
    successes = 0
    for i in range(2000):
        sim = sims[i % len(sims)]
        if sim.done:
            sim = sims[i % len(sims)] = make_sim(sim.floorplan, sim.seed + 1)
            n_objects[id(sim)] = len(sim.state()["objects"])
        steps, failures = sim.steps, sim.failures
        a = int(rng.integers(1, 18))
        x, y = rng.random(2).tolist()
        r = sim.step(a, x, y)
        successes += r["success"]
        assert sim.steps == steps + 1
        assert sim.failures == failures + (not r["success"])
        assert r["done"] == sim.done
        if r["success"]:
            assert r["failure"] is None and r["failure_message"] is None
        else:
            assert r["failure"] in codes and r["failure_message"]
        if r["target"] is not None:
            assert 0 <= r["target"] < len(sim.state()["objects"])
        for e in r["events"]:
            assert isinstance(e, tuple) and isinstance(e[0], str)
        if i % 97 == 0:
            frame = sim.render(64, 64)
            assert frame["rgb"].shape == (64, 64, 3)
    assert successes > 0, "random play succeeds at least at moving and turning"
