"""TATC as a conversation: JARVIS listens and asks, the built-in commander answers at
its information level, and the Python loop (PettingZoo AEC env, ``OracleCommander``,
``hearth.agents.Jarvis``) plays the episodes ``hearth eval --benchmark tatc`` plays."""

from __future__ import annotations

import json
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

import hearth
import hearth.tatc as T  # noqa: N812
from hearth import cli
from hearth import evaluation as evaluate
from hearth.agents import Jarvis


def _records(folder: Path) -> list[dict]:
    return [json.loads(x) for x in (folder / "results.jsonl").read_text().splitlines()]


def _env(split: str, level: str = "full") -> T.TatcAECEnv:
    return T.env(
        split=split,
        commander_info=level,
        width=300,
        height=300,
        observations=list(Jarvis.required_observations),
    )


@pytest.mark.slow
def test_the_python_tatc_loop_plays_what_hearth_eval_plays_on_20_instances(
    dataset: Path, tmp_path: Path
) -> None:
    agreed = 0
    for split, n in (("valid_unseen", 12), ("valid_seen", 8)):
        evaluate.run("jarvis", "tatc", split, tmp_path / split, dataset=dataset, limit=n,
                     progress=False)  # fmt: skip
        recs = _records(tmp_path / split)
        env = _env(split)
        commander, follower = T.OracleCommander(env), Jarvis()
        for r in recs:
            m = T.play(env, commander, follower, r["id"])
            assert (m["success"], m["goal_satisfied"], m["goal_total"]) == (
                r["success"],
                r["final_sat"],
                r["final_total"],
            ), r["id"]
            got = [(d["step"], d["speaker"], d["text"]) for d in m["dialog"]]
            want = [(d["step"], d["speaker"], d["text"]) for d in r["dialog"]]
            # The env ends at success; the evaluator waits for the follower's Stop,
            # after the commander's "done".
            if r["success"] and len(want) == len(got) + 1:
                assert want[-1][1] == "Commander" and hearth.agents is not None
                want = want[:-1]
            assert got == want, r["id"]
            if not r["success"]:
                assert m["path_len"] == r["path_len"], r["id"]
            agreed += 1
    assert agreed == 20


def test_jarvis_listens_asks_and_replans_and_the_records_keep_the_dialog(
    dataset: Path, tmp_path: Path
) -> None:
    s = evaluate.run("jarvis", "tatc", "valid_unseen", tmp_path / "full", dataset=dataset,
                     limit=6, progress=False)  # fmt: skip
    recs = _records(tmp_path / "full")
    assert s["overall"]["n"] == 6
    for r in recs:
        turns = r["dialog"]
        assert turns and turns[0]["speaker"] == "Commander" and turns[0]["step"] == 0
        assert r["utterances"] == sum(t["speaker"] == "Commander" for t in turns)
        steps = [t["step"] for t in turns]
        assert steps == sorted(steps) and steps[-1] <= r["steps"]
        asked = [t for t in turns if t["speaker"] == "Follower"]
        assert r.get("questions", 0) == len(asked)
        assert r.get("answers", 0) <= r.get("questions", 0) + 1
    # Across the episodes the follower asked, was answered and changed its plan.
    assert sum(r.get("questions", 0) for r in recs) > 0
    assert sum(r.get("answers", 0) for r in recs) > 0
    assert all(r.get("plan_changes", 0) >= 1 for r in recs)
    # The Python policy path (hearth.evaluate with hearth.agents.Jarvis) is the same run.
    py = evaluate.run(lambda: Jarvis(), "tatc", "valid_unseen", tmp_path / "py", dataset=dataset,
                      limit=6, workers=1, progress=False)  # fmt: skip
    assert py["overall"] == s["overall"]
    for a, b in zip(recs, _records(tmp_path / "py"), strict=True):
        for k in ("success", "steps", "path_len", "final_sat", "dialog", "questions", "answers",
                  "plan_changes"):  # fmt: skip
            assert a.get(k) == b.get(k), (a["id"], k)


def test_the_commander_says_more_at_higher_information_levels(dataset: Path) -> None:
    env = T.env(split="valid_unseen", width=64, height=64)
    idle = {"action": T.SAY, "point": np.zeros(2, np.float32), "text": ""}
    said = {}
    for level in T.COMMANDER_INFO:
        cmd = T.OracleCommander(env, level)
        env.reset(options={"instance": env.parallel.instance_ids[0]})
        texts, hints = [], []
        for k, agent in enumerate(env.agent_iter(max_iter=12)):
            obs, _, _, _, info = env.last()
            if agent == "commander":
                a = cmd.act(obs, info)
                if a["kind"] == 1:
                    texts.append(a["text"])
                    hints.append(a["hint"])
                env.step(a)
            else:
                ask = "What should I do next?" if k == 3 else ""
                env.step({**idle, "text": ask})
        said[level] = (texts, hints)
    for level in T.COMMANDER_INFO:
        texts, hints = said[level]
        assert len(texts) == 2, texts  # the task, then the answer to "what next?"
        assert texts[0] == said["full"][0][0]
    full, noseg, noloc = (said[lv][1][1] for lv in T.COMMANDER_INFO)
    assert full is not None and noseg is not None and noloc is None
    assert noseg["hotspots"] == [] and (full["ahead"], full["left"]) == (
        noseg["ahead"],
        noseg["left"],
    )
    assert " m " in said["full"][0][1] and " m " not in said["no_location"][0][1]


def test_a_follower_utterance_is_a_step_and_reaches_the_commander(dataset: Path) -> None:
    env = T.env(split="valid_unseen", width=32, height=32)
    env.reset(options={"instance": env.parallel.instance_ids[0]})
    env.step({"kind": 0})
    before = env.parallel.metrics()["steps"]
    env.step({"action": T.SAY, "point": np.zeros(2, np.float32), "text": "where is the mug?"})
    m = env.parallel.metrics()
    assert m["steps"] == before + 1 and m["path_len"] == 0
    _, _, _, _, info = env.last()
    assert info["heard"] == ["where is the mug?"]
    said = {"step": before + 1, "speaker": "Follower", "text": "where is the mug?"}
    assert m["dialog"][-1] == said
    with pytest.raises(hearth.InvalidOptionError, match="TATC env"):
        T.OracleCommander(object())  # type: ignore[arg-type]
    with pytest.raises(hearth.InvalidOptionError, match="commander level"):
        T.OracleCommander(env, "omniscient")


def test_hearth_eval_takes_a_follower_and_a_commander_policy(
    dataset: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture
) -> None:
    (tmp_path / "quiet_commander.py").write_text(
        textwrap.dedent(
            '''
            import hearth.tatc as T  # noqa: N812

            class Quiet:
                """States the task with the built-in commander, then never speaks."""

                def __init__(self, env):
                    self.oracle = T.OracleCommander(env)
                    self.spoke = False

                def reset(self):
                    self.oracle.reset()
                    self.spoke = False

                def act(self, obs, info):
                    if self.spoke:
                        return {"kind": 0, "object_id": 0, "text": ""}
                    self.spoke = True
                    return self.oracle.act(obs, info)
            '''
        )
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    sys.modules.pop("quiet_commander", None)
    base = ["eval", "--benchmark", "tatc", "--split", "valid_unseen", "--data", str(dataset),
            "--limit", "2", "--quiet"]  # fmt: skip
    assert cli.main([*base, "--follower", "jarvis", "--commander", "quiet_commander:Quiet",
                     "--out", str(tmp_path / "q")]) == 0  # fmt: skip
    recs = _records(tmp_path / "q")
    assert len(recs) == 2
    for r in recs:
        commander_turns = [t for t in r["dialog"] if t["speaker"] == "Commander"]
        assert len(commander_turns) == 1 and r["commander"] == "full (quiet_commander:Quiet)"
        assert r["agent"] == "jarvis" and r["end"] in ("stop", "max_steps", "max_failures")
    run = json.loads((tmp_path / "q" / "run.json").read_text())
    assert run["commander_policy"] == "quiet_commander:Quiet"
    # The oracle commander through the same option is the built-in one.
    assert cli.main([*base, "--follower", "jarvis", "--out", str(tmp_path / "o")]) == 0
    assert all(len(r["dialog"]) > 1 for r in _records(tmp_path / "o"))
    capsys.readouterr()
    for bad, msg in (
        (["--follower", "jarvis", "--agent", "expert"], "stands for --agent"),
        (["--agent", "expert", "--commander", "quiet_commander:Quiet"], "built-in commander"),
        (["--agent", "jarvis", "--commander", "nonsense"], "module:factory"),
    ):
        assert cli.main([*base, *bad, "--out", str(tmp_path / "bad")]) == 2
        assert msg in capsys.readouterr().err
    tfd = ["eval", "--benchmark", "tfd", "--split", "valid_unseen", "--data", str(dataset),
           "--limit", "1", "--quiet", "--out", str(tmp_path / "tfd")]  # fmt: skip
    assert cli.main([*tfd, "--agent", "jarvis", "--commander", "quiet_commander:Quiet"]) == 2
    assert "--commander is for --benchmark tatc" in capsys.readouterr().err
