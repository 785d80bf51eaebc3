"""Sims used from several threads (the GIL is released while stepping and rendering)."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numpy as np

import hearth


def _episode(floorplan: int) -> tuple[bytes, bytes]:
    sim = hearth.Sim(floorplan, 1)
    rng = np.random.default_rng(floorplan)
    for _ in range(100):
        if sim.done:
            break
        x, y = rng.random(2).tolist()
        sim.step(int(rng.integers(1, 17)), x, y)
        sim.render(64, 64)
    return sim.state_bytes(), sim.render(96)["rgb"].tobytes()


def test_threads_give_the_same_results_as_one_thread() -> None:
    floorplans = [1, 201, 301, 401] * 2
    alone = [_episode(fp) for fp in floorplans]
    with ThreadPoolExecutor(max_workers=4) as pool:
        together = list(pool.map(_episode, floorplans))
    assert together == alone
