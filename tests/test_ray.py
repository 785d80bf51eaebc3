"""``--backend ray``: the records, the resumption and the dataset bytes of the local backend.

A local Ray cluster (two CPUs, on the loopback interface) is started once for the module.
Under CI (``CI`` set) Ray must be installed (``make setup`` installs it): these tests never
skip there.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

import hearth
from hearth import data, ray_backend
from hearth import evaluation as evaluate

ROOT = Path(__file__).resolve().parent.parent


class StopAfter:
    """Turns left `turns` times, then stops; with `die_once` (a file path) the first
    act of the first process to get there kills that process (a worker lost mid-chunk)."""

    required_observations = ("rgb",)
    observation_size = 32
    name = "stop_after"

    def __init__(self, turns: int = 3, die_once: str | None = None) -> None:
        self.turns = turns
        self.die_once = die_once
        self.t = 0

    def reset(self) -> None:
        self.t = 0

    def act(self, obs: dict[str, Any], info: dict[str, Any]) -> dict[str, Any]:
        if self.die_once is not None:
            try:
                fd = os.open(self.die_once, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
            except FileExistsError:
                pass
            else:
                os.write(fd, str(os.getpid()).encode())
                os.close(fd)
                os._exit(1)
        self.t += 1
        return {"action": 3 if self.t <= self.turns else 0, "point": (0.5, 0.5)}


def _need_ray() -> Any:
    """The ray module: required under CI, else these tests skip without it."""
    if os.environ.get("CI"):
        import ray as module

        return module
    return pytest.importorskip("ray")


@pytest.fixture(scope="module")
def ray() -> Iterator[Any]:
    """A local two-CPU Ray cluster whose workers import this checkout (and the tests)."""
    module = _need_ray()
    old = os.environ.get("PYTHONPATH")
    paths = [str(ROOT / "python"), str(ROOT), *([old] if old else [])]
    os.environ["PYTHONPATH"] = os.pathsep.join(paths)
    module.init(num_cpus=2, include_dashboard=False, logging_level="warning")
    try:
        yield module
    finally:
        module.shutdown()
        if old is None:
            os.environ.pop("PYTHONPATH", None)
        else:
            os.environ["PYTHONPATH"] = old


def _lines(folder: Path) -> list[str]:
    return (folder / "results.jsonl").read_text().splitlines()


def _strip(folder: Path) -> list[dict[str, Any]]:
    return [{k: v for k, v in json.loads(x).items() if k != "wall_ms"} for x in _lines(folder)]


@pytest.mark.parametrize("benchmark", ["edh", "tfd", "tatc"])
def test_ray_gives_the_records_of_the_local_backend(
    ray: Any, dataset: Path, tmp_path: Path, benchmark: str
) -> None:
    args = dict(dataset=dataset, limit=6, progress=False)
    local = evaluate.run("jarvis", benchmark, "valid_unseen", tmp_path / "local", **args)
    remote = evaluate.run(
        "jarvis", benchmark, "valid_unseen", tmp_path / "ray", backend="ray", **args
    )
    assert remote["complete"] and remote.n == local.n == 6
    assert _strip(tmp_path / "ray") == _strip(tmp_path / "local")
    assert remote["overall"] == local["overall"]
    same = ("run.json", "summary.md")
    assert all(
        (tmp_path / "ray" / f).read_text() == (tmp_path / "local" / f).read_text() for f in same
    )


def test_a_partial_ray_run_resumes_without_replaying_finished_chunks(
    ray: Any, dataset: Path, tmp_path: Path
) -> None:
    args = dict(dataset=dataset, limit=8, progress=False, backend="ray")
    whole = tmp_path / "whole"
    evaluate.run("jarvis", "edh", "valid_seen", whole, **args)
    part = tmp_path / "part"
    evaluate.run("jarvis", "edh", "valid_seen", part, **args)
    lines = _lines(part)
    # Chunks finished out of order, the last one torn while it was written.
    kept = [lines[5], lines[6], lines[1]]
    (part / "results.jsonl").write_text("\n".join(kept) + "\n" + lines[3][:25])
    (part / "summary.json").unlink()
    s = evaluate.run("jarvis", "edh", "valid_seen", part, **args)
    assert s["complete"] and s.n == 8
    assert _strip(part) == _strip(whole)
    # The kept records are the very lines of the first run (their wall times too).
    assert [_lines(part)[k] for k in (1, 5, 6)] == [lines[1], lines[5], lines[6]]


def test_a_killed_worker_chunk_is_retried(ray: Any, dataset: Path, tmp_path: Path) -> None:
    marker = tmp_path / "died"
    args = dict(benchmark="tfd", split="valid_unseen", limit=4, dataset=dataset, progress=False)
    remote = evaluate.evaluate(
        StopAfter(die_once=str(marker)), out=tmp_path / "ray", workers=2, backend="ray", **args
    )
    assert marker.exists()  # a worker process died in a chunk ...
    pid = int(marker.read_text())
    assert pid != os.getpid()
    local = evaluate.evaluate(StopAfter(), out=tmp_path / "local", **args)
    assert remote.n == local.n == 4  # ... and the chunk was played again
    assert _strip(tmp_path / "ray") == _strip(tmp_path / "local")


def test_ray_generates_the_bytes_of_the_local_generator(ray: Any, tmp_path: Path) -> None:
    sizes = {"train": 2, "valid_unseen": 3}
    local = data.generate(tmp_path / "local", sizes=sizes, seed=7, progress=False)
    remote = data.generate(tmp_path / "ray", sizes=sizes, seed=7, progress=False, backend="ray")
    assert remote == local

    def files(root: Path) -> dict[str, bytes]:
        return {p.relative_to(root).as_posix(): p.read_bytes() for p in root.rglob("*.json*")}

    assert len(files(tmp_path / "local")) == 9  # the manifest, 4 files of each split
    assert files(tmp_path / "ray") == files(tmp_path / "local")


def test_a_worker_refuses_another_dataset(ray: Any, dataset: Path, tmp_path: Path) -> None:
    other = tmp_path / "other"
    data.generate(other, sizes={"valid_unseen": 1}, seed=1, progress=False)
    sha = data.manifest_sha256(dataset)
    assert ray_backend._split(str(dataset), "valid_unseen", sha).root == dataset
    with pytest.raises(hearth.DatasetError, match="not the driver's"):
        ray_backend._split(str(other), "valid_unseen", sha)
    with pytest.raises(hearth.DatasetError, match=r"manifest\.json is missing"):
        ray_backend._split(str(tmp_path / "none"), "valid_unseen", sha)
    # Raised on a worker, the error reaches the driver as itself.
    ref = ray.remote(ray_backend._split).remote(str(other), "valid_unseen", sha)
    with pytest.raises(hearth.DatasetError, match=r"on Ray node .* not the driver's"):
        ray_backend._get(ray, ref, "a chunk")


def test_bad_backends_and_addresses_name_what_is_allowed(
    monkeypatch: pytest.MonkeyPatch, dataset: Path, tmp_path: Path
) -> None:
    with pytest.raises(hearth.InvalidOptionError, match="expected one of local, ray"):
        evaluate.run("expert", "tfd", "valid_unseen", tmp_path, dataset=dataset, backend="dask")
    with pytest.raises(hearth.InvalidOptionError, match="--backend ray"):
        data.generate(tmp_path / "g", address="auto")
    with pytest.raises(hearth.InvalidOptionError, match="HOST:PORT"):
        ray_backend.check_backend("ray", "no port here")
    monkeypatch.setitem(sys.modules, "ray", None)  # as if Ray were not installed
    with pytest.raises(hearth.InvalidOptionError, match=r"pip install 'hearth\[ray\]'"):
        evaluate.run("expert", "tfd", "valid_unseen", tmp_path, dataset=dataset, backend="ray")


def test_the_cli_names_an_unreachable_cluster(dataset: Path, tmp_path: Path) -> None:
    _need_ray()
    cmd = [sys.executable, "-m", "hearth", "eval", "--agent", "expert", "--benchmark", "tfd",
           "--split", "valid_unseen", "--data", str(dataset), "--out", str(tmp_path / "e"),
           "--backend", "ray", "--address", "127.0.0.1:1", "--quiet"]  # fmt: skip
    env = {**os.environ, "PYTHONPATH": str(ROOT / "python")}
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=120)
    assert p.returncode == 2
    assert "no Ray cluster answers at 127.0.0.1:1" in p.stderr and "ray start --head" in p.stderr
