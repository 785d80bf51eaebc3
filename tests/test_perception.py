"""Learned perception: preprocessing shared with Rust, frames, training, ONNX export, the
Rust runtime's outputs against PyTorch's, dataset checks, and JARVIS with it in both
evaluators."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip("torch")
pytest.importorskip("onnxruntime")

import hearth  # noqa: E402
from hearth import _core, evaluation  # noqa: E402
from hearth.learn import perception as lperc  # noqa: E402
from hearth.learn import tables  # noqa: E402
from hearth.learn.checkpoint import dataset_info  # noqa: E402
from hearth.learn.demos import open_split  # noqa: E402
from hearth.learn.planner import ensure_runtime  # noqa: E402

SIZE = 16


def test_preprocessing_is_the_rust_cores() -> None:
    flat = np.full((300, 300, 3), 77, np.uint8)
    assert (_core.perception_shrink(flat, 64) == 77).all()
    img = np.zeros((4, 4, 3), np.uint8)
    img[:, 2:] = 200
    small = _core.perception_shrink(img, 2)
    assert small[:, 0].max() == 0 and (small[:, 1] == 200).all()
    # Cell centres: 300 px over 64 cells.
    idx = _core.perception_sample_index(300, 64)
    assert idx == [((2 * x + 1) * 300) // 128 for x in range(64)]
    bins = _core.perception_depth_bins(np.array([[0.0, 0.15, 4.99, 9.0, np.inf]], np.float32))
    assert bins.tolist() == [[0, 1, 49, 49, 49]]
    with pytest.raises(hearth.InvalidOptionError, match="size must be"):
        _core.perception_shrink(flat, 0)


@pytest.fixture(scope="module")
def frames(dataset: Path) -> dict[str, np.ndarray]:
    return lperc.build_frames(
        "valid_seen", SIZE, every=20, views=1, games=3, data=dataset, workers=1
    )


def test_frames_are_seeded_and_labelled(frames: dict[str, np.ndarray], dataset: Path) -> None:
    n = len(frames["rgb"])
    assert n > 4 and frames["rgb"].shape == (n, SIZE, SIZE, 3)
    assert frames["classes"].shape == (n, SIZE, SIZE) and frames["classes"].max() > 0
    assert np.isfinite(frames["depth"].astype(np.float32)).mean() > 0.9
    # Expert views and random views alternate (views=1), and the draw is seeded.
    again = lperc.build_frames(
        "valid_seen", SIZE, every=20, views=1, games=3, data=dataset, workers=2
    )
    for k in ("rgb", "classes", "depth", "game"):
        assert np.array_equal(frames[k], again[k]), k
    g = open_split("valid_seen", dataset).instances("games")[0]
    one = lperc.frames_of_game(g, SIZE, 20, 1, 0)
    assert np.array_equal(one["rgb"], frames["rgb"][frames["game"] == 0])


def _tiny(folder: Path, frames: dict[str, np.ndarray], dataset: Path, steps: int = 500) -> Path:
    """A tiny U-Net overfit on the first eight frames (seconds). The learning rate is
    one at which the loss falls smoothly: at 1e-2 it spikes now and then, and a run that
    ends on a spike is no evidence either way."""
    frames = {k: v[:8] for k, v in frames.items()}
    torch.manual_seed(0)
    model = lperc.build_model(lperc.PerceptionConfig(SIZE, (8, 16)))
    opt = torch.optim.Adam(model.parameters(), lr=3e-3)
    x = lperc.to_input(frames["rgb"])
    yc = torch.from_numpy(frames["classes"].astype(np.int64))
    yd = torch.from_numpy(
        np.stack([_core.perception_depth_bins(d.astype(np.float32)) for d in frames["depth"]])
    ).long()
    for _ in range(steps):
        seg, dep = model(x)
        loss = torch.nn.functional.cross_entropy(seg, yc) + torch.nn.functional.cross_entropy(
            dep, yd
        )
        opt.zero_grad()
        loss.backward()
        opt.step()
    model.eval()
    pc, pd = lperc.predict(model, frames["rgb"])
    m = lperc.metrics(pc, frames["classes"], pd, frames["depth"])
    return lperc.write_perception(
        folder / "perception",
        model,
        dataset=dataset_info(dataset, split="valid_seen"),
        seed=0,
        metrics={"train": m},
        training={"test": True},
    )


@pytest.fixture(scope="module")
def tiny(tmp_path_factory: pytest.TempPathFactory, frames, dataset: Path) -> Path:
    ensure_runtime()
    return _tiny(tmp_path_factory.mktemp("perception"), frames, dataset)


def test_an_overfit_network_learns_its_frames(tiny: Path) -> None:
    m = lperc.read_manifest(tiny)["metrics"]["train"]
    assert m["pixel_accuracy"] > 0.9, m
    assert m["delta1"] > 0.8, m
    assert 0 < m["abs_rel"] < 0.2, m


def test_metrics_score_perfect_and_wrong_predictions() -> None:
    c = np.array([[[0, 3], [3, 5]]])
    d = np.array([[[1.0, 2.0], [3.0, 4.0]]], np.float32)
    good = lperc.metrics(c, c, d, d)
    assert good["miou"] == 1.0 and good["abs_rel"] == 0.0 and good["delta1"] == 1.0
    bad = lperc.metrics(np.zeros_like(c), c, d * 2, d)
    assert bad["miou"] == 0.0 and bad["delta1"] == 0.0 and abs(bad["abs_rel"] - 1.0) < 1e-9
    assert list(good["per_class"]) == [lperc.class_names()[3], lperc.class_names()[5]]


def test_onnx_in_rust_matches_pytorch(tiny: Path, frames, dataset: Path) -> None:
    core = _core.PerceptionCore(str(tiny))
    assert core.size == SIZE
    model, _ = lperc.load_model(tiny)
    g = open_split("valid_seen", dataset).instances("games")[1]
    sim = _core.Sim(g.floorplan, g.seed)
    for a in g.actions[:12]:
        sim.step(a.action, a.x, a.y)
    rgb = sim.render(300, 300)["rgb"]
    c, d = core.predict(rgb)
    tc, td = lperc.predict(model, _core.perception_shrink(rgb, SIZE)[None])
    assert c.shape == (SIZE, SIZE) and np.array_equal(c, tc[0])
    assert np.abs(d - td[0]).max() < 1e-4


def test_a_model_refuses_another_dataset_and_bad_spellings(tiny: Path) -> None:
    with pytest.raises(hearth.DatasetError, match="trained on dataset"):
        _core.PerceptionCore(str(tiny), "0" * 64)
    with pytest.raises(hearth.InvalidOptionError, match="no perception manifest"):
        _core.PerceptionCore(str(tiny.parent / "nowhere"))
    with pytest.raises(hearth.InvalidOptionError, match="oracle, learned, learned:DIR"):
        lperc.resolve("sharp")
    with pytest.raises(hearth.InvalidOptionError, match="not a perception folder"):
        lperc.resolve(f"gt_seg:{tiny.parent / 'nowhere'}")
    assert lperc.resolve("oracle") is None
    assert lperc.resolve(f"gt_depth:{tiny.parent}") == (tiny, "segmentation")
    assert lperc.resolve(f"gt_seg:{tiny}") == (tiny, "depth")


def test_eval_takes_learned_perception(tiny: Path, dataset: Path, tmp_path: Path) -> None:
    spec = f"learned:{tiny.parent}"
    runs = {}
    folders = {"oracle": "oracle_tfd", spec: "learned_tfd", f"gt_seg:{tiny}": "gt_seg_tfd"}
    for p, name in folders.items():
        out = tmp_path / name
        s = evaluation.run(
            "jarvis", "tfd", "valid_seen", out, limit=3, workers=1, dataset=dataset,
            progress=False, perception=p,
        )  # fmt: skip
        assert s.n == 3
        runs[p] = s.records
    run = json.loads((tmp_path / "learned_tfd" / "run.json").read_text())
    assert run["perception"] == spec and len(run["perception_sha256"]) == 64
    # The perception table reads those folders: one row each, the missing one left out.
    table = tables.render(tmp_path)
    oracle_sr = json.loads((tmp_path / "oracle_tfd" / "summary.json").read_text())["overall"]["sr"]
    row = next(line for line in table.splitlines() if line.startswith("| GT seg + GT depth |"))
    assert row.split("|")[4].strip().startswith(f"{100 * oracle_sr:.1f} [")  # TfD SR
    assert "| GT seg + GT depth |" in table and "| GT seg + learned depth |" in table
    assert "| learned seg + learned depth |" in table and "learned seg + GT depth" not in table
    assert "(n=3)" in table and "ms/step" in table, table
    # A network that has seen three frames acts otherwise than the oracle.
    steps = {p: [r["steps"] for r in rs] for p, rs in runs.items()}
    assert steps["oracle"] != steps[spec], steps
    with pytest.raises(hearth.InvalidOptionError, match="only jarvis"):
        evaluation.run(
            "expert", "tfd", "valid_seen", tmp_path / "x", perception=spec, dataset=dataset,
            progress=False,
        )  # fmt: skip
    with pytest.raises(hearth.InvalidOptionError, match="does not perceive"):
        evaluation.run(
            "jarvis", "tfd", "valid_seen", tmp_path / "y", perception=spec, dataset=dataset,
            progress=False, ablation="ideal_executor",
        )  # fmt: skip


def test_python_jarvis_with_learned_perception_gets_the_evaluator_records(
    tiny: Path, dataset: Path, tmp_path: Path
) -> None:
    from hearth.agents import Jarvis

    for spec in (f"learned:{tiny}", f"gt_depth:{tiny}"):
        rust = evaluation.run(
            "jarvis", "tfd", "valid_seen", tmp_path / spec[:8], limit=3, workers=1,
            dataset=dataset, progress=False, perception=spec,
        )  # fmt: skip
        py = hearth.evaluate(
            lambda spec=spec: Jarvis(perception=spec, data=dataset),
            "tfd",
            "valid_seen",
            limit=3,
            workers=1,
            dataset=dataset,
        )
        strip = ("wall_ms", "agent")
        a = [{k: v for k, v in r.items() if k not in strip} for r in rust.records]
        b = [{k: v for k, v in r.items() if k not in strip} for r in py.records]
        assert len(a) == 3 and a == b, spec
    with pytest.raises(hearth.DatasetError, match="trained on dataset"):
        Jarvis(perception="learned")  # the shipped model was not trained on the test data


def test_the_shipped_model_sees_an_unseen_home(dataset: Path) -> None:
    ensure_runtime()
    folder = lperc.WEIGHTS / "perception"
    m = lperc.read_manifest(folder)
    assert m["metrics"]["valid_unseen"]["miou"] > 0.2, m["metrics"]["valid_unseen"]["miou"]
    assert sum(f.stat().st_size for f in folder.iterdir()) < 6_000_000
    core = _core.PerceptionCore(str(folder))  # no dataset check
    # A test-dataset home: its floorplans are the generator's, its seeds new.
    g = open_split("valid_unseen", dataset).instances("games")[0]
    sim = _core.Sim(g.floorplan, g.seed)
    idx = np.array(_core.perception_sample_index(300, core.size))
    acc, rel = [], []
    for a in g.actions[:40]:
        f = sim.render(300, 300)
        c, d = core.predict(f["rgb"])
        true = lperc._labels(sim, f)[np.ix_(idx, idx)]
        depth = f["depth"][np.ix_(idx, idx)]
        acc.append((c == true).mean())
        ok = np.isfinite(depth) & (depth < 5)
        rel.append(np.mean(np.abs(d[ok] - depth[ok]) / depth[ok]))
        sim.step(a.action, a.x, a.y)
    assert np.mean(acc) > 0.7, np.mean(acc)
    assert np.mean(rel) < 0.3, np.mean(rel)
