"""Datasets: generation, determinism, verified loading, refusal of damaged data."""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import pytest

import hearth
from hearth import cli, data

from .conftest import DATASET_SIZES as SIZES


def _copy(dataset: Path, tmp_path: Path) -> Path:
    dst = tmp_path / "copy"
    shutil.copytree(dataset, dst)
    return dst


def _files(root: Path) -> dict[str, bytes]:
    return {
        str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()
    }


def test_every_split_has_its_games_and_instances(dataset: Path) -> None:
    m = data.read_manifest(dataset)
    assert m["game_format_version"] == hearth.GAME_FORMAT_VERSION
    assert m["generator_version"] == hearth.GENERATOR_VERSION
    assert sorted(m["files"]) == sorted(f"{s}/{f}" for s in SIZES for f in data.KINDS.values())
    for name, n in SIZES.items():
        split = data.load(name, dataset, generate_missing=False)
        games = list(split.games())
        assert len(games) == n == len(split)
        assert len({g.id for g in games}) == n
        edh, tfd, tatc = (
            list(split.edh_instances()),
            list(split.tfd_instances()),
            list(split.tatc_instances()),
        )
        counts = split.stats["counts"]
        assert (counts["games"], counts["edh"], counts["tfd"], counts["tatc"]) == (
            n,
            len(edh),
            len(tfd),
            len(tatc),
        )
        # Segments the task gains nothing from, or that are met where they start,
        # are no instances: most games, not all, give one.
        assert len({e.game for e in edh}) * 2 >= n
        ids = {g.id for g in games}
        allowed = set(hearth.split_floorplans(name))
        for g in games:
            assert g.task.family in hearth.task_families()
            assert g.floorplan in allowed
            assert g.dialog and g.actions
            assert all(u.speaker in ("Commander", "Follower") for u in g.dialog)
            assert g.commander[0] == ("ProgressCheck", None, 0)
        for e in edh:
            assert e.game in ids and e.id.startswith(e.game + ".edh")
            assert 0 <= e.start < e.end and e.ref_len == e.end - e.start
            assert e.future_subgoals and e.expected
            assert all(set(x) == {"object_type", "property", "value", "count"} for x in e.expected)
            assert e.expected_init[0] < e.expected_init[1]  # not met at its start
            assert all(u.at <= e.start for u in e.dialog)
            assert e.init_gc[0] <= e.final_gc[0]
        by_game = {g.id: g for g in games}
        for t in tfd:
            g = by_game[t.game]
            assert t.ref_len == len(g.actions) and t.dialog == g.dialog
            # The reference completes the task (satisfied may exceed the total).
            assert t.task == g.task and t.final_gc[0] >= t.final_gc[1]
        for t in tatc:
            assert t.id == t.game + ".tatc" and t.dialog == ()
            assert t.init_gc[0] < t.init_gc[1]
    # Twelve slots cycle over the twelve families.
    families = {g.task.family for g in data.load("valid_unseen", dataset).games()}
    assert families == set(hearth.task_families())


def test_statistics_match_the_records(dataset: Path) -> None:
    split = data.load("valid_seen", dataset)
    games = list(split.games())
    edh = list(split.edh_instances())
    stats = split.stats
    for fam, f in stats["by_family"].items():
        mine = [g for g in games if g.task.family == fam]
        assert f["games"] == len(mine)
        assert f["edh"] == sum(1 for e in edh if e.task.family == fam)
        assert f["mean_ref_len"] == round(sum(len(g.actions) for g in mine) / len(mine), 2)
        assert 0 <= f["rejection_rate"] < 1
    rooms = {}
    for g in games:
        rooms[g.room] = rooms.get(g.room, 0) + 1
    assert {r: v["games"] for r, v in stats["by_room"].items()} == rooms
    assert stats["floorplans"] == sorted({g.floorplan for g in games})


def test_every_game_of_the_validation_splits_replays_exactly(dataset: Path) -> None:
    for name in ("valid_seen", "valid_unseen"):
        for g in data.load(name, dataset).games():
            assert g.replay() == len(g.actions)


def test_an_edited_game_record_does_not_replay(dataset: Path) -> None:
    g = next(data.load("valid_seen", dataset).games())
    d = json.loads(g.raw)
    i = next(i for i, a in enumerate(d["actions"]) if a["success"])
    d["actions"][i]["success"] = False
    d["actions"][i]["failure"] = "BlockedMove"
    bad = data.Game.from_json(json.dumps(d))
    with pytest.raises(hearth.ReplayError, match=rf"action {i} "):
        bad.replay()
    d = json.loads(g.raw)
    d["final_state"] = "0" * 16
    with pytest.raises(hearth.ReplayError):
        data.Game.from_json(json.dumps(d)).replay()


def test_generation_is_byte_identical_whatever_the_workers(dataset: Path, tmp_path: Path) -> None:
    again = tmp_path / "again"
    data.generate(again, sizes=SIZES, seed=3, workers=1, progress=False)
    assert _files(again) == _files(dataset)
    other = tmp_path / "other"
    data.generate(other, sizes={"valid_seen": 2}, seed=4, workers=2, progress=False)
    first = (other / "valid_seen" / "games.jsonl").read_bytes()
    assert first != (dataset / "valid_seen" / "games.jsonl").read_bytes()[: len(first)]


def test_missing_truncated_and_edited_files_are_refused(dataset: Path, tmp_path: Path) -> None:
    root = _copy(dataset, tmp_path)
    split = data.load("valid_seen", root)
    games = root / "valid_seen" / "games.jsonl"
    original = games.read_bytes()

    games.write_bytes(original[:-10])
    with pytest.raises(hearth.DatasetError, match=r"games\.jsonl: truncated"):
        list(split.games())
    edited = bytearray(original)
    edited[len(edited) // 2] ^= 0x01
    games.write_bytes(bytes(edited))
    with pytest.raises(hearth.DatasetError, match=r"games\.jsonl: edited after generation"):
        next(split.games())
    games.unlink()
    with pytest.raises(hearth.DatasetError, match=r"games\.jsonl: missing"):
        next(split.games())
    games.write_bytes(original)
    assert len(list(split.games())) == SIZES["valid_seen"]
    # Other files of the split are still fine meanwhile.
    (root / "valid_seen" / "edh.jsonl").write_bytes(b"")
    with pytest.raises(hearth.DatasetError, match=r"edh\.jsonl"):
        split.instances("edh")
    assert len(split.instances("tfd")) == SIZES["valid_seen"]


def test_wrong_versions_and_bad_manifests_are_refused(dataset: Path, tmp_path: Path) -> None:
    root = _copy(dataset, tmp_path)
    manifest = root / "manifest.json"
    m = json.loads(manifest.read_text())
    for key in ("generator_version", "game_format_version", "format_version"):
        manifest.write_text(json.dumps({**m, key: 999}))
        with pytest.raises(hearth.DatasetError, match=rf"{key} is 999 .* regenerate"):
            data.load("train", root)
    manifest.write_text("{not json")
    with pytest.raises(hearth.DatasetError, match="not a valid manifest"):
        data.load("train", root)
    manifest.unlink()
    with pytest.raises(hearth.DatasetError, match=r"manifest\.json is missing"):
        data.load("train", root, generate_missing=False)
    with pytest.raises(hearth.UnknownSplitError, match="valid_unseen"):
        data.load("validation", dataset)
    with pytest.raises(hearth.DatasetError, match="no 'test_seen' split here"):
        data.load("test_seen", dataset, generate_missing=False)


def test_an_interrupted_generation_leaves_nothing_that_loads(
    dataset: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    real = data._generate_split
    calls = []

    def interrupted(name, *args, **kwargs):
        calls.append(name)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(name, *args, **kwargs)

    monkeypatch.setattr(data, "_generate_split", interrupted)
    fresh = tmp_path / "fresh"
    with pytest.raises(KeyboardInterrupt):
        data.generate(fresh, sizes={"train": 1, "valid_seen": 1}, progress=False)
    assert not fresh.exists()
    assert list(tmp_path.iterdir()) == []  # no staging directory left behind
    with pytest.raises(hearth.DatasetError):
        data.load("train", fresh, generate_missing=False)
    # Replacing an existing dataset: the old one stays whole until the new one is.
    calls.clear()
    root = _copy(dataset, tmp_path)
    before = _files(root)
    with pytest.raises(KeyboardInterrupt):
        data.generate(root, sizes={"train": 1, "valid_seen": 1}, force=True, progress=False)
    assert _files(root) == before
    assert len(data.load("valid_seen", root)) == SIZES["valid_seen"]


def test_an_existing_dataset_is_kept_or_refused_never_mixed(dataset: Path, tmp_path: Path) -> None:
    root = _copy(dataset, tmp_path)
    before = _files(root)
    m = data.generate(root, sizes=SIZES, seed=3, progress=False)  # same request: kept
    assert m == data.read_manifest(root) and _files(root) == before
    with pytest.raises(hearth.DatasetError, match="--force"):
        data.generate(root, sizes={"train": 1}, seed=3, progress=False)
    data.generate(root, sizes={"valid_seen": 1}, seed=3, force=True, progress=False)
    assert data.Dataset(root).splits == ["valid_seen"]


def test_bad_generation_arguments_name_what_is_allowed(tmp_path: Path) -> None:
    with pytest.raises(hearth.UnknownSplitError, match="train, valid_seen"):
        data.generate(tmp_path / "x", sizes={"dev": 3}, progress=False)
    with pytest.raises(ValueError, match="positive integer"):
        data.generate(tmp_path / "x", sizes={"train": 0}, progress=False)
    with pytest.raises(hearth.InvalidTaskError, match="Water Plant"):
        data.generate(tmp_path / "x", sizes={"train": 1}, families=["Fly"], progress=False)
    with pytest.raises(ValueError, match="'human' or 'shortest'"):
        data.generate(tmp_path / "x", sizes={"train": 1}, expert="robot", progress=False)
    with pytest.raises(ValueError, match="standard, varied"):
        data.generate(tmp_path / "x", sizes={"train": 1}, dialogs="fancy", progress=False)
    with pytest.raises(ValueError, match=r"expected .standard. or .varied."):
        hearth._core.generate_slots("train", 0, 0, 1, None, "human", 1, "fancy")
    assert not (tmp_path / "x").exists()


def test_varied_dialogs_reword_the_same_games(dataset: Path, tmp_path: Path) -> None:
    root = tmp_path / "varied"
    data.generate(root, sizes={"valid_unseen": 12}, seed=3, dialogs="varied", progress=False)
    assert data.read_manifest(root)["request"]["dialogs"] == "varied"
    assert "dialogs" not in data.read_manifest(dataset)["request"]  # standard: as always
    standard = {g.id: g for g in data.load("valid_unseen", dataset).games()}
    varied = list(data.load("valid_unseen", root).games())
    assert len(varied) == len(standard) == 12
    reworded = 0
    for g in varied:
        s = standard[g.id]
        assert (g.task, g.actions, g.commander) == (s.task, s.actions, s.commander)
        assert g.replay() == len(g.actions)
        reworded += g.dialog != s.dialog
    assert reworded >= 8, f"{reworded} of 12 dialogs reworded"
    again = tmp_path / "again"
    data.generate(again, sizes={"valid_unseen": 12}, seed=3, dialogs="varied", progress=False)
    assert _files(again) == _files(root)


def test_families_and_shortest_expert(tmp_path: Path) -> None:
    root = tmp_path / "coffee"
    data.generate(
        root, sizes={"valid_unseen": 3}, families=["Coffee"], expert="shortest", progress=False
    )
    split = data.load("valid_unseen", root)
    games = list(split.games())
    assert {g.task.family for g in games} == {"Coffee"}
    assert {g.room for g in games} == {"kitchen"}
    assert all(g.replay() == len(g.actions) for g in games)
    assert data.read_manifest(root)["request"]["expert"] == "shortest"


def test_the_cli_generates_and_prints_the_tables(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "cli"
    code = cli.main(["generate", "--out", str(out), "--splits", "valid_seen", "--size",
                     "valid_seen=2", "--quiet"])  # fmt: skip
    assert code == 0
    text = capsys.readouterr().out
    assert "| valid_seen | 2 |" in text and "by family" in text and "by room type" in text
    assert len(data.load("valid_seen", out)) == 2
    varied = tmp_path / "cli-varied"
    code = cli.main(["generate", "--out", str(varied), "--splits", "valid_seen", "--size",
                     "valid_seen=2", "--dialogs", "varied", "--quiet"])  # fmt: skip
    assert code == 0 and data.read_manifest(varied)["request"]["dialogs"] == "varied"
    capsys.readouterr()
    with pytest.raises(SystemExit):
        cli.main(["generate", "--size", "dev=3"])
    assert "unknown split 'dev'" in capsys.readouterr().err


def test_data_dir_follows_hearth_data(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setenv("HEARTH_DATA", str(tmp_path / "here"))
    assert data.data_dir() == tmp_path / "here"
    monkeypatch.delenv("HEARTH_DATA")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    assert data.data_dir() == tmp_path / "cache" / "hearth" / data.DATASET_VERSION
    assert os.sep not in data.DATASET_VERSION


@pytest.mark.slow
def test_the_default_valid_seen_split_replays_exactly(tmp_path: Path) -> None:
    root = tmp_path / "default"
    data.generate(root, sizes={"valid_seen": data.DEFAULT_SIZES["valid_seen"]}, progress=False)
    split = data.load("valid_seen", root)
    n = 0
    for g in split.games():
        assert g.replay() == len(g.actions)
        n += 1
    assert n == 180
    assert split.stats["counts"]["edh"] >= 180
    assert len(split.stats["by_family"]) == 12
