"""``hearth eval`` / ``hearth report``: sanity rows, resumption, refusal of mixed runs."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import hearth
from hearth import _core, cli
from hearth import evaluation as evaluate


def _ids(folder: Path) -> list[str]:
    return [json.loads(x)["id"] for x in (folder / "results.jsonl").read_text().splitlines()]


def _strip(folder: Path) -> list[dict]:
    out = []
    for line in (folder / "results.jsonl").read_text().splitlines():
        r = json.loads(line)
        r.pop("wall_ms")
        out.append(r)
    return out


def test_expert_solves_and_random_fails(dataset: Path, tmp_path: Path) -> None:
    for bench in ("tfd", "tatc"):
        s = evaluate.run("expert", bench, "valid_unseen", tmp_path / bench, dataset=dataset,
                         progress=False)  # fmt: skip
        assert s["complete"] and s["overall"]["n"] == 12
        assert s["overall"]["sr"] == 1.0 and s["overall"]["gc"] == 1.0
        assert len(s["by_family"]) == 12
        assert s["ends"] == {"stop": 12}
    levels = {}
    for level in ("full", "no_location"):
        s = evaluate.run("expert", "tatc", "valid_seen", tmp_path / level, dataset=dataset,
                         limit=3, commander=level, progress=False)  # fmt: skip
        levels[level] = s
        assert s["config"]["commander"] == level and s["overall"]["sr"] == 1.0
        recs = [
            json.loads(x) for x in (tmp_path / level / "results.jsonl").read_text().splitlines()
        ]
        assert {r["commander"] for r in recs} == {level}
    assert "commander: no_location" in (tmp_path / "no_location" / "summary.md").read_text()
    edh = evaluate.run("expert", "edh", "valid_seen", tmp_path / "edh", dataset=dataset,
                       limit=10, progress=False)  # fmt: skip
    assert edh["overall"]["n"] == 10 and edh["overall"]["sr"] >= 0.8
    rnd = evaluate.run("random", "edh", "valid_seen", tmp_path / "rnd", dataset=dataset,
                       limit=10, progress=False)  # fmt: skip
    assert rnd["overall"]["sr"] <= 0.1
    assert rnd["outcomes"]["reached 30"]["episodes"] + rnd["ends"].get("max_steps", 0) == 10
    shares = [v["share"] for v in rnd["failure_reasons"].values()]
    assert abs(sum(shares) - 1.0) < 1e-9
    text = (tmp_path / "rnd" / "summary.md").read_text()
    assert "| valid_seen | 0.0 [0.0] |" in text and "Failure reasons" in text


def test_an_interrupted_run_resumes_to_the_same_records(dataset: Path, tmp_path: Path) -> None:
    args = dict(dataset=dataset, limit=6, progress=False, workers=2)
    whole = tmp_path / "whole"
    evaluate.run("random", "tfd", "valid_seen", whole, **args)
    part = tmp_path / "part"
    evaluate.run("random", "tfd", "valid_seen", part, **args)
    lines = (part / "results.jsonl").read_text().splitlines()
    # Keep two records and half of the third, as if killed while writing.
    (part / "results.jsonl").write_text("\n".join(lines[:2]) + "\n" + lines[2][:20])
    (part / "summary.json").unlink()
    s = evaluate.run("random", "tfd", "valid_seen", part, **{**args, "workers": 1})
    assert s["complete"]
    assert _ids(part) == _ids(whole)
    assert _strip(part) == _strip(whole)
    with pytest.raises(hearth.DatasetError, match=r"another evaluation .*agent"):
        evaluate.run("expert", "tfd", "valid_seen", part, **args)


def test_bad_arguments_name_what_is_allowed(dataset: Path, tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="expert, random"):
        evaluate.run("gpt", "edh", "valid_seen", tmp_path, dataset=dataset)
    with pytest.raises(ValueError, match="edh, tfd, tatc"):
        evaluate.run("expert", "alfred", "valid_seen", tmp_path, dataset=dataset)
    with pytest.raises(hearth.UnknownSplitError):
        evaluate.run("expert", "edh", "dev", tmp_path, dataset=dataset)
    with pytest.raises(ValueError, match="full, no_segmentation, no_location"):
        evaluate.run("random", "tatc", "valid_seen", tmp_path, dataset=dataset, commander="x")
    with pytest.raises(ValueError, match="no ablation"):
        evaluate.run("random", "edh", "valid_seen", tmp_path, dataset=dataset, ablation="x")


def test_the_cli_evaluates_and_reports(
    dataset: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    a, b = tmp_path / "a", tmp_path / "b"
    for agent, out in (("expert", a), ("random", b)):
        code = cli.main(["eval", "--agent", agent, "--benchmark", "tfd", "--split",
                         "valid_unseen", "--limit", "4", "--data", str(dataset), "--out",
                         str(out), "--quiet"])  # fmt: skip
        assert code == 0
    text = capsys.readouterr().out
    assert "# random on TFD valid_unseen" in text
    assert cli.main(["report", str(a), str(b), "--out", str(tmp_path / "r"), "--plots"]) == 0
    rep = capsys.readouterr().out
    for png in ("sr_per_family.png", "failure_reasons.png"):
        assert (tmp_path / "r" / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    rep = rep[: rep.index("wrote ")]
    assert "| expert tfd valid_unseen | 4 | 0 | 100.0 [" in rep
    assert "| random tfd valid_unseen | 4 | 0 | 0.0 [0.0] |" in rep
    assert (tmp_path / "r" / "report.md").read_text().strip() == rep.strip()
    assert cli.main(["report", str(tmp_path / "nothing")]) == 2


def test_jarvis_and_its_ablations_run_through_the_evaluator(dataset: Path, tmp_path: Path) -> None:
    runs = {}
    for ablation in (None, "gt_subgoals", "ideal_executor"):
        out = tmp_path / str(ablation)
        runs[ablation] = evaluate.run("jarvis", "tfd", "valid_seen", out, dataset=dataset,
                                      limit=2, ablation=ablation, progress=False)  # fmt: skip
        recs = [json.loads(x) for x in (out / "results.jsonl").read_text().splitlines()]
        assert len(recs) == 2 and all(r["end"] != "crashed" for r in recs), recs
        want = "jarvis" if ablation is None else f"jarvis ({ablation})"
        assert {r["agent"] for r in recs} == {want}
    with pytest.raises(ValueError, match="ideal_executor"):
        evaluate.run("jarvis", "tfd", "valid_seen", tmp_path / "x", dataset=dataset,
                     ablation="no_brain")  # fmt: skip


def test_hand_written_dialogs_and_planner_quality(dataset: Path, tmp_path: Path) -> None:
    s = evaluate.run("expert", "tfd", "valid_seen", tmp_path / "h", dataset=dataset,
                     dialogs="human", limit=3, progress=False)  # fmt: skip
    assert s["overall"]["n"] == 3 and s["overall"]["sr"] == 1.0
    assert _ids(tmp_path / "h") == ["human-00.tfd", "human-01.tfd", "human-02.tfd"]
    assert "hand-written dialogs" in (tmp_path / "h" / "summary.md").read_text()
    with pytest.raises(ValueError, match="benchmark='tfd'"):
        evaluate.run("expert", "edh", "valid_seen", tmp_path / "e", dataset=dataset,
                     dialogs="human")  # fmt: skip
    q = evaluate.planner_quality("valid_seen", dataset)
    assert q["edh"]["all"]["n"] == len(hearth.data.load("valid_seen", dataset).instances("edh"))
    assert q["tfd"]["all"]["n"] == 12 and q["human"]["all"]["n"] == 144
    assert q["human_heldout"]["all"]["n"] == 36
    # The control: the same instances (ids, homes, tasks) with the generator's dialogs.
    human = [json.loads(r) for r in _core.human_tfd_instances()]
    gen = [json.loads(r) for r in _core.human_tfd_instances(True)]
    assert [h["id"] for h in human] == [g["id"] for g in gen]
    pairs = list(zip(human, gen, strict=True))
    assert all(h["task"] == g["task"] and h["seed"] == g["seed"] for h, g in pairs)
    assert sum(h["dialog"] != g["dialog"] for h, g in pairs) == len(human)
    held = evaluate.run("expert", "tfd", "valid_seen", tmp_path / "hh", dataset=dataset,
                        dialogs="human-heldout", limit=2, progress=False)  # fmt: skip
    heldout_ids = [h["id"] for h, x in zip(human, _core.human_dialogs_heldout(), strict=True) if x]
    assert _ids(tmp_path / "hh") == heldout_ids[:2] and held["overall"]["sr"] == 1.0
    # The held-out part's control: the same held-out instances, generated dialogs.
    evaluate.run("expert", "tfd", "valid_seen", tmp_path / "hg", dataset=dataset,
                 dialogs="human-heldout-generated", limit=2, progress=False)  # fmt: skip
    assert _ids(tmp_path / "hg") == heldout_ids[:2]
    for scores in q.values():
        for v in scores.values():
            assert 0 <= v["exact"] <= v["edit"] <= 1 and 0 <= v["exact_no_nav"] <= 1
    table = evaluate.render_planner_quality(q)
    assert table.splitlines()[-1].startswith("| all |")
