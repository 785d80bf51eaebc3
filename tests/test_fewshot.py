"""``hearth fewshot``: the subset, training, evaluation and Table 1, reproducible."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from hearth import cli, data, fewshot
from hearth.learn import load_checkpoint
from hearth.train import et as train_et
from hearth.train import goal_transformer as train_goal
from hearth.train import perception as train_perception

#: A tiny E.T. so that training takes seconds.
TINY = ["--epochs", "1", "--size", "32", "--d-model", "32", "--layers", "1", "--heads", "2"]
TINY += ["--ff", "64", "--max-steps", "24", "--max-history", "16", "--no-unseen", "--quiet"]
TINY_PERCEPTION = ["--epochs", "1", "--size", "16", "--widths", "8,16", "--grid", "0"]
TINY_GOAL = ["--epochs", "1", "--d-model", "16", "--ff", "32", "--heads", "2", "--quiet"]
TINY_PLANNER = ["--epochs", "2", "--d-model", "16", "--hidden", "16", "--ff", "32", "--heads", "2"]


def _numbers(table: dict[str, Any]) -> list[Any]:
    return [
        (
            r["model"],
            r["regime"],
            {c: {k: v for k, v in x.items() if k != "folder"} for c, x in r["cells"].items()},
        )
        for r in table["rows"]
    ]


@pytest.mark.slow
def test_fewshot_writes_table1_and_is_reproducible(dataset: Path, tmp_path: Path) -> None:
    full = tmp_path / "full"
    assert (
        train_et.main(["--benchmark", "edh", "--out", str(full), "--data", str(dataset), *TINY])
        == 0
    )
    ckpt = str(full / "et.pt")
    # A tiny full-data perception network (the shipped one refuses the test dataset).
    seeing = tmp_path / "seeing"
    argv = ["--out", str(seeing), "--data", str(dataset), "--cache", "none", "--quiet"]
    assert (
        train_perception.main([*argv, *TINY_PERCEPTION, "--games", "2", "--valid-games", "1"]) == 0
    )
    # And a tiny full-data Goal Transformer over its encoder.
    goal = tmp_path / "goal"
    argv = ["--out", str(goal), "--data", str(dataset), "--perception", str(seeing / "perception")]
    assert train_goal.main([*argv, *TINY_GOAL, "--games", "2", "--valid-games", "1"]) == 0
    tables = []
    for k in range(2):
        out = tmp_path / f"run{k}"
        argv = ["fewshot", "--out", str(out), "--per-family", "1", "--limit", "2", "--seed", "5"]
        argv += ["--full", ckpt, "--workers", "1"]
        argv += ["--train-args", " ".join(TINY), "--data", str(dataset), "--quiet"]
        argv += ["--jarvis-planner", "lexicon", "--planner-args", " ".join(TINY_PLANNER)]
        argv += ["--jarvis-perception", f"gt_seg:{seeing}"]
        argv += ["--perception-args", " ".join(TINY_PERCEPTION)]
        argv += [
            "--jarvis-explorer",
            f"goal_transformer:{goal}",
            "--goal-args",
            " ".join(TINY_GOAL),
        ]
        assert cli.main(argv) == 0
        table = json.loads((out / "table1.json").read_text())
        tables.append(table)
        assert (out / "table1.png").stat().st_size > 1000
        md = (out / "table1.md").read_text()
        assert "| E.T. | few-shot |" in md and "Published" in md
        subset = json.loads((out / "subset.json").read_text())
        # One game of each family of the (small) train split.
        games = data.load("train", dataset).instances("games")
        fams = {g.task.family for g in games}
        assert len(subset["games"]) == table["subset_games"] == len(fams)
        assert {g.task.family for g in games if g.id in subset["games"]} == fams
        # E.T. trains on the drawn games' EDH segments (and only on those games).
        m = json.loads((out / "et_fewshot" / "curve.json").read_text())
        assert 1 <= m["train_games"] <= len(fams)
        seen = load_checkpoint(out / "et_fewshot" / "et.pt", dataset).manifest["dataset"]
        assert seen["fewshot_game_ids"] and set(seen["fewshot_game_ids"]) <= set(subset["games"])
        beside = json.loads((out / "et_fewshot" / "fewshot_games.json").read_text())
        assert beside["games"] == seen["fewshot_game_ids"] and beside["seed"] == 5
        rows = {(r["model"], r["regime"]): r for r in table["rows"]}
        assert set(rows) == {(m, r) for m in ("E.T.", "JARVIS") for r in ("full", "few-shot")}
        for r in rows.values():
            assert {c: r["cells"][c]["n"] for c in r["cells"]} == {
                f"{b} {s}": 2 for b in ("edh", "tfd") for s in ("valid_seen", "valid_unseen")
            }
        # JARVIS few-shot plans with planners trained on the drawn games only.
        for bench in ("edh", "tfd"):
            pm = json.loads((out / "planner_fewshot" / f"planner_{bench}" / "manifest.json")
                            .read_text())  # fmt: skip
            assert set(pm["dataset"]["fewshot_game_ids"]) <= set(subset["games"])
        jrun = json.loads((out / "eval" / "jarvis_fewshot_tfd_valid_seen" / "run.json").read_text())
        assert jrun["planner"].endswith("planner_fewshot")
        full_dir = out / "eval" / "jarvis_full_tfd_valid_seen"
        full_run = json.loads((full_dir / "run.json").read_text())
        assert "planner" not in full_run  # --jarvis-planner lexicon
        # Learned depth in both rows: the shipped-style one and one trained on the subset.
        assert full_run["perception"] == f"gt_seg:{seeing}"
        assert jrun["perception"] == f"gt_seg:{out / 'perception_fewshot' / 'perception'}"
        pm = json.loads((out / "perception_fewshot" / "perception" / "manifest.json").read_text())
        assert set(pm["dataset"]["fewshot_game_ids"]) <= set(subset["games"])
        # And a Goal Transformer of the subset over that network's encoder.
        few_goal = out / "goal_transformer_fewshot" / "goal_transformer"
        assert jrun["explorer"] == f"goal_transformer:{few_goal}"
        assert full_run["explorer"] == f"goal_transformer:{goal}"
        gm = json.loads((few_goal / "manifest.json").read_text())
        assert set(gm["dataset"]["fewshot_game_ids"]) <= set(subset["games"])
        assert gm["perception"]["folder"] == "perception"
        # The few-shot E.T. was evaluated from its own checkpoint, not the full one.
        run = json.loads((out / "eval" / "et_fewshot_edh_valid_seen" / "run.json").read_text())
        assert run["agent"].endswith("et_fewshot/et.pt")
    assert _numbers(tables[0]) == _numbers(tables[1])
    a = (tmp_path / "run0" / "subset.json").read_text()
    assert a == (tmp_path / "run1" / "subset.json").read_text()


def test_fewshot_refuses_bad_arguments(dataset: Path, tmp_path: Path) -> None:
    import hearth

    with pytest.raises(hearth.InvalidOptionError, match="per_family"):
        fewshot.run(tmp_path, per_family=0, dataset=dataset)
    with pytest.raises(hearth.InvalidOptionError, match="limit"):
        fewshot.run(tmp_path, limit=0, dataset=dataset)
    fewshot._subset(tmp_path, 1, 0, dataset)
    with pytest.raises(hearth.DatasetError, match="another few-shot draw"):
        fewshot._subset(tmp_path, 1, 1, dataset)
