"""``hearth bench`` measures the Gymnasium env, the vector env and a long run."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hearth import bench_envs
from hearth.cli import main


@pytest.mark.slow
def test_bench_reports_env_and_vector_cases(tmp_path: Path) -> None:
    path = tmp_path / "bench.json"
    argv = ["bench", "--seconds", "0.05", "--runs", "1", "--num-envs", "3"]
    assert main([*argv, "--long-run", "3000", "--json", str(path)]) == 0
    results = json.loads(path.read_text())["results"]
    labels = [k for k in results if k.startswith("vector env")]
    assert [results[k]["num_envs"] for k in labels] == [1, 2, 3]
    assert all(results[k]["median_steps_per_s"] > 0 for k in labels)
    assert results["env step (no rendering)"]["median_steps_per_s"] > 0
    run = results["long run"]
    assert run["env_steps"] >= 3000 and run["rss_mib_after"] > 0


def test_rss_is_measured() -> None:
    assert bench_envs.rss_mib() > 1.0
