"""``hearth bench`` reports every env case side by side (rates are measured, never
asserted as timings)."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

from hearth import bench_envs
from hearth.cli import main


@pytest.mark.slow
def test_bench_reports_every_case_in_one_json(tmp_path: Path) -> None:
    path = tmp_path / "bench.json"
    argv = ["bench", "--seconds", "0.05", "--runs", "1", "--num-envs", "3"]
    assert main([*argv, "--long-run", "3000", "--json", str(path)]) == 0
    report = json.loads(path.read_text())
    assert report["cores"] >= 1 and len(report["load_average_before"]) == 3
    results = report["results"]
    play = results["random play"]
    hearth_cases = [v for k, v in play.items() if k.startswith("Household-v0")]
    variants = [(True, True, True), (True, True, False), (False, True, True), (False, False, True)]
    assert sorted(
        (c["resolution"], c["dialog"], c["solvable_only"], c["build_ahead"]) for c in hearth_cases
    ) == sorted((r, *v) for r in (64, 128, 300) for v in variants)
    assert len(results["reset"]) == 3
    assert all(c["median_steps_per_s"] > 0 for c in play.values())
    if importlib.util.find_spec("minigrid") is not None:
        assert play["MiniGrid-Empty-8x8-v0"]["median_steps_per_s"] > 0
        assert all(c["vs_minigrid"] > 0 for c in hearth_cases)
    for r in results["reset"].values():
        assert 0 < r["median_ms"] <= r["p99_ms"] and r["resets"] >= 5
    over = results["step overhead"]
    assert over["gym_env_step_per_s"] > 0 and over["sim_step_per_s"] > 0
    vec = results["vector"]
    with_dialog = [(1, 1, True), (2, 1, True), (2, 2, True), (3, 1, True), (3, 2, True)]
    cases = sorted((v["num_envs"], v["threads"], v["dialog"]) for v in vec.values())
    assert cases == sorted([*with_dialog, (3, 1, False), (3, 2, False)])
    assert all(v["median_steps_per_s"] > 0 for v in vec.values())
    assert set(results["vector scaling"]) == {"3 envs", "3 envs, no dialog"}
    # The scaling is the median ratio of 1- and 2-thread runs taken in turns.
    pairs = results["vector scaling pairs"]
    assert set(pairs) == set(results["vector scaling"])
    for key, ratios in pairs.items():
        assert len(ratios) == 1 and results["vector scaling"][key] == ratios[0] > 0
    run = results["long run"]
    assert run["env_steps"] >= 3000 and run["rss_mib_after"] > 0


def test_rss_is_measured() -> None:
    assert bench_envs.rss_mib() > 1.0


def test_random_actions_cover_every_id_with_float32_points() -> None:
    import numpy as np

    acts = bench_envs.random_actions(np.random.default_rng(0), 2000)
    assert {a["action"] for a in acts} == set(range(17))
    assert all(a["point"].dtype == np.float32 and a["point"].shape == (2,) for a in acts)
