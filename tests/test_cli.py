"""The command line and the core's PNG codec."""

from __future__ import annotations

import subprocess
import sys
import zlib
from pathlib import Path

import numpy as np
import pytest

import hearth
from hearth import encode_png, read_png, write_png
from hearth.cli import build_parser, main


def test_png_round_trip(tmp_path: Path) -> None:
    rng = np.random.default_rng(0)
    rgb = rng.integers(0, 256, size=(17, 23, 3), dtype=np.uint8)
    grey = rng.integers(0, 256, size=(5, 4), dtype=np.uint8)
    assert np.array_equal(read_png(write_png(tmp_path / "a" / "rgb.png", rgb)), rgb)
    assert np.array_equal(read_png(write_png(tmp_path / "g.png", grey)), grey)
    data = encode_png(rgb)
    assert data.startswith(b"\x89PNG\r\n\x1a\n") and data.endswith(b"IEND\xaeB`\x82")
    ihdr_crc = int.from_bytes(data[29:33], "big")
    assert ihdr_crc == zlib.crc32(data[12:29])


@pytest.mark.parametrize(
    "bad",
    [np.zeros((4, 4, 4), np.uint8), np.zeros((4, 4), np.float32), np.zeros((0, 3, 3), np.uint8)],
)
def test_png_refuses_bad_arrays(bad: np.ndarray) -> None:
    with pytest.raises(ValueError):
        encode_png(bad)


def test_cli_help_lists_subcommands() -> None:
    text = build_parser().format_help()
    for cmd in ("demo", "render", "bench"):
        assert cmd in text
    out = subprocess.run(
        [sys.executable, "-m", "hearth", "--version"], capture_output=True, text=True, check=True
    )
    assert out.stdout.strip() == f"hearth {hearth.__version__}"


def test_cli_reports_hearth_errors(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code = main(["render", "--floorplan", "99", "--out", str(tmp_path / "x.png")])
    assert code == 2
    err = capsys.readouterr().err
    assert "unknown floorplan 99" in err and "201-230" in err
    assert not (tmp_path / "x.png").exists()


def test_cli_render(tmp_path: Path) -> None:
    ego, top = tmp_path / "ego.png", tmp_path / "top.png"
    assert main(["render", "--floorplan", "1", "--out", str(ego), "--size", "64"]) == 0
    assert read_png(ego).shape == (64, 64, 3)
    assert main(["render", "--floorplan", "1", "--out", str(top), "--topdown"]) == 0
    assert read_png(top).ndim == 3


@pytest.mark.slow
def test_cli_demo_writes_eight_pngs(tmp_path: Path) -> None:
    out = tmp_path / "demo"
    proc = subprocess.run(
        [sys.executable, "-m", "hearth", "demo", "--out", str(out), "--limit", "0"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    names = sorted(p.name for p in out.iterdir())
    rooms = ("bathroom", "bedroom", "kitchen", "living_room")
    assert names == sorted(f"{r}_{k}.png" for r in rooms for k in ("ego", "topdown"))
    for r in rooms:
        assert read_png(out / f"{r}_ego.png").shape == (300, 300, 3)
        assert r in proc.stdout
    assert "summary" in proc.stdout and "Pickup" in proc.stdout


def test_cli_demo_evaluates_the_agents_on_edh(
    dataset: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "demo"
    assert main(["demo", "--out", str(out), "--limit", "3", "--data", str(dataset)]) == 0
    text = capsys.readouterr().out
    assert "| expert edh valid_unseen | 3 |" in text
    assert "| random edh valid_unseen | 3 | 0 | 0.0 [0.0] |" in text
    assert (out / "eval_expert_edh_valid_unseen_3" / "summary.md").exists()


@pytest.mark.slow
def test_cli_bench_writes_json(tmp_path: Path) -> None:
    import json

    path = tmp_path / "bench.json"
    assert main(["bench", "--seconds", "0.05", "--runs", "1", "--json", str(path)]) == 0
    report = json.loads(path.read_text())
    results = report["results"]
    for group in ("random play", "vector", "reset", "step overhead"):
        assert results[group], group

    def speeds(node: dict) -> list[float]:
        if "median_steps_per_s" in node:
            return [node["median_steps_per_s"]]
        return [v for sub in node.values() if isinstance(sub, dict) for v in speeds(sub)]

    found = speeds(results)
    assert len(found) >= 10 and all(v > 0 for v in found), found
    o = results["step overhead"]
    assert o["gym_env_step_per_s"] > 0 and o["sim_step_per_s"] > 0
