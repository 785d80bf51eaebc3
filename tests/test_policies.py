"""Python policies through ``hearth eval`` / ``hearth.evaluate``: judged as the Rust agents."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import hearth
from hearth import _core, cli
from hearth import evaluation as evaluate


class Wander:
    """A seeded random walker that stops after `steps` actions (a test policy)."""

    required_observations = ("rgb",)
    observation_size = 64
    name = "wander"

    def __init__(self, steps: int = 12) -> None:
        self.steps = steps
        self.seeds: list[int] = []
        self.rng = np.random.default_rng(0)
        self.t = 0

    def reset(self, seed: int | None = None) -> None:
        self.seeds.append(int(seed if seed is not None else -1))
        self.rng = np.random.default_rng(seed)
        self.t = 0

    def act(self, obs: dict[str, np.ndarray], info: dict[str, Any]) -> dict[str, Any]:
        assert obs["rgb"].shape == (64, 64, 3)
        assert "dialog" in info and info["benchmark"] in ("edh", "tfd", "tatc")
        self.t += 1
        if self.t > self.steps:
            return {"action": 0, "point": (0.5, 0.5)}
        a = int(self.rng.integers(1, 16))
        return {"action": a, "point": self.rng.random(2).astype(np.float32)}


class Broken(Wander):
    """Fails on its third action."""

    def act(self, obs: dict[str, np.ndarray], info: dict[str, Any]) -> dict[str, Any]:
        if self.t == 2:
            raise RuntimeError("policy bug")
        return super().act(obs, info)


class BadAction(Wander):
    """Answers with something that is not an action."""

    def act(self, obs: dict[str, np.ndarray], info: dict[str, Any]) -> Any:
        return 3


def make_wander() -> Wander:
    """The ``module:factory`` form used below."""
    return Wander()


def _strip(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [{k: v for k, v in r.items() if k != "wall_ms"} for r in records]


def _records(folder: Path) -> list[dict[str, Any]]:
    return [json.loads(x) for x in (folder / "results.jsonl").read_text().splitlines()]


@pytest.mark.slow
def test_python_jarvis_gets_the_records_of_rust_jarvis(dataset: Path, tmp_path: Path) -> None:
    """20 instances of each benchmark: ``--agent jarvis`` (Rust, worker threads) and
    ``--agent hearth.agents:Jarvis`` (the Python policy path) give identical records."""
    for bench in ("edh", "tfd", "tatc"):
        splits = (
            [("valid_seen", 20)] if bench == "edh" else [("valid_seen", 12), ("valid_unseen", 8)]
        )
        rust: list[dict[str, Any]] = []
        py: list[dict[str, Any]] = []
        for split, n in splits:
            for agent, into in (("jarvis", rust), ("hearth.agents:Jarvis", py)):
                out = tmp_path / f"{bench}-{split}-{agent.replace(':', '_')}"
                argv = ["eval", "--agent", agent, "--benchmark", bench, "--split", split]
                argv += ["--limit", str(n), "--out", str(out), "--data", str(dataset), "--quiet"]
                assert cli.main(argv) == 0
                into.extend(_records(out))
        assert len(rust) == 20 and len(py) == 20
        assert _strip(rust) == _strip(py), bench
        assert {r["agent"] for r in py} == {"jarvis"}
        # Not a vacuous comparison: JARVIS does things and sometimes succeeds.
        assert sum(r["success"] for r in rust) >= 2
        assert sum(r["steps"] for r in rust) > 5 * len(rust)
        assert not any(r["end"] == "crashed" for r in rust)


def test_a_python_policy_is_judged_and_seeded_per_instance(dataset: Path, tmp_path: Path) -> None:
    policy = Wander()
    s = hearth.evaluate(policy, "tfd", "valid_seen", limit=5, dataset=dataset, seed=7)
    assert isinstance(s, evaluate.Summary) and s.n == 5 and len(s.records) == 5
    ids = [r["id"] for r in s.records]
    assert policy.seeds == [_core.instance_seed(i, 7) for i in ids]
    assert len(set(policy.seeds)) == 5
    for r in s.records:
        assert r["agent"] == "wander" and r["end"] == "stop"
        assert r["steps"] == 13 and r["path_len"] == 13  # 12 actions and the Stop
        assert 0 <= r["gc"] <= 1 and r["ref_len"] > 0
    assert s.sr == 0.0 and "| valid_seen |" in s.markdown()
    # The same policy and seed give the same records; another seed other walks.
    again = hearth.evaluate(Wander(), "tfd", "valid_seen", limit=5, dataset=dataset, seed=7)
    assert _strip(again.records) == _strip(s.records)
    other = hearth.evaluate(Wander(), "tfd", "valid_seen", limit=5, dataset=dataset, seed=8)
    assert [r["failures_by_reason"] for r in other.records] != [
        r["failures_by_reason"] for r in s.records
    ] or [r["final_sat"] for r in other.records] != [r["final_sat"] for r in s.records]


def test_worker_processes_give_the_records_of_one(dataset: Path, tmp_path: Path) -> None:
    spec = "tests.test_policies:make_wander"
    one = evaluate.run(spec, "edh", "valid_seen", tmp_path / "one", dataset=dataset, limit=6,
                       workers=1, progress=False)  # fmt: skip
    two = evaluate.run(spec, "edh", "valid_seen", tmp_path / "two", dataset=dataset, limit=6,
                       workers=2, progress=False)  # fmt: skip
    assert one.n == two.n == 6
    assert _strip(_records(tmp_path / "one")) == _strip(_records(tmp_path / "two"))
    assert json.loads((tmp_path / "two" / "run.json").read_text())["agent"] == spec


def test_an_interrupted_python_run_resumes(dataset: Path, tmp_path: Path) -> None:
    out = tmp_path / "r"
    full = hearth.evaluate(Wander(), "edh", "valid_seen", limit=5, out=out, dataset=dataset)
    lines = (out / "results.jsonl").read_text().splitlines()
    (out / "results.jsonl").write_text("\n".join(lines[:2]) + "\n" + lines[2][:17])
    again = hearth.evaluate(Wander(), "edh", "valid_seen", limit=5, out=out, dataset=dataset)
    assert _strip(_records(out)) == _strip(full.records) and again.n == 5
    with pytest.raises(hearth.DatasetError, match="another evaluation"):
        hearth.evaluate(Wander(), "edh", "valid_seen", limit=4, out=out, dataset=dataset)


def test_policy_failures_are_crashed_records(dataset: Path, tmp_path: Path) -> None:
    s = hearth.evaluate(Broken(), "tfd", "valid_seen", limit=3, out=tmp_path / "b", dataset=dataset)
    assert s.n == 3 and s["crashed"] == 3 and s["overall"]["crashed"] == 3
    for r in s.records:
        assert r["end"] == "crashed" and r["success"] is False
        assert "RuntimeError: policy bug" in r["error"] and "Traceback" in r["error"]
    bad = hearth.evaluate(BadAction(), "tfd", "valid_seen", limit=1, dataset=dataset)
    assert "expected the env's action dict" in bad.records[0]["error"]


def test_what_is_not_a_policy_is_refused(dataset: Path, tmp_path: Path) -> None:
    with pytest.raises(hearth.InvalidOptionError, match=r"not a hearth\.Policy"):
        hearth.evaluate(object(), "tfd", "valid_seen", limit=1, dataset=dataset)

    class Blind(Wander):
        required_observations = ("rgb", "smell")

    with pytest.raises(hearth.InvalidOptionError, match="allowed are"):
        hearth.evaluate(Blind(), "tfd", "valid_seen", limit=1, dataset=dataset)
    with pytest.raises(hearth.InvalidOptionError, match="no attribute"):
        hearth.evaluate("tests.test_policies:nothing", "tfd", "valid_seen", dataset=dataset)
    with pytest.raises(hearth.InvalidOptionError, match="no such checkpoint"):
        hearth.evaluate(str(tmp_path / "missing.pt"), "tfd", "valid_seen", dataset=dataset)
    with pytest.raises(hearth.InvalidOptionError, match="must pickle"):
        from hearth.agents import Jarvis

        hearth.evaluate(Jarvis(), "tfd", "valid_seen", limit=2, workers=2, dataset=dataset)
    assert isinstance(Wander(), hearth.Policy)
