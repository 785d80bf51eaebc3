"""``hearth eval`` / ``hearth report``: sanity rows, resumption, refusal of mixed runs."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import hearth
from hearth import cli, evaluate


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
    assert cli.main(["report", str(a), str(b), "--out", str(tmp_path / "r")]) == 0
    rep = capsys.readouterr().out
    assert "| expert tfd valid_unseen | 4 | 100.0 [" in rep
    assert "| random tfd valid_unseen | 4 | 0.0 [0.0] |" in rep
    assert (tmp_path / "r" / "report.md").read_text().strip() == rep.strip()
    assert cli.main(["report", str(tmp_path / "nothing")]) == 2
