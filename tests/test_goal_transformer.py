"""The Goal Transformer: replayed steps, training, ONNX export, the Rust runtime's outputs
against PyTorch's, dataset checks, and JARVIS exploring with it in both evaluators."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip("torch")
pytest.importorskip("onnxruntime")

import hearth  # noqa: E402
from hearth import _core, evaluation  # noqa: E402
from hearth.learn import goal_transformer as lg  # noqa: E402
from hearth.learn import perception as lperc  # noqa: E402
from hearth.learn.checkpoint import dataset_info  # noqa: E402
from hearth.learn.planner import ensure_runtime  # noqa: E402

SIZE = 16


@pytest.fixture(scope="module")
def steps(dataset: Path) -> list[dict[str, np.ndarray]]:
    return lg.build_steps("valid_seen", SIZE, games=2, data=dataset, workers=1)


def test_steps_follow_the_game(steps, dataset: Path) -> None:
    from hearth.learn.demos import open_split

    g = open_split("valid_seen", dataset).instances("games")[0]
    s = steps[0]
    n = len(g.actions)
    assert s["frames"].shape == (n, SIZE, SIZE, 3)
    assert s["actions"].tolist() == [a.action for a in g.actions]
    assert s["prev"][0] == lg.NO_ACTION and s["prev"][1:].tolist() == s["actions"][:-1].tolist()
    # The subgoals ahead of the first step start with the game's first interaction.
    first = next(i for i, a in enumerate(g.actions) if a.action in lg.VERBS and a.success)
    verb = list(lg.VERBS.values()).index(lg.VERBS[g.actions[first].action]) + 1
    assert s["upcoming"][0][0][0] == verb
    # After the last interaction nothing is ahead.
    last = max(i for i, a in enumerate(g.actions) if a.action in lg.VERBS and a.success)
    assert (s["upcoming"][last + 1 :] == [lg.PAD_VERB, lg.PAD_CLASS]).all()


@pytest.fixture(scope="module")
def tiny(tmp_path_factory: pytest.TempPathFactory, steps, dataset: Path) -> Path:
    """A tiny Goal Transformer overfit on two games, over an untrained tiny encoder."""
    ensure_runtime()
    torch.manual_seed(0)
    root = tmp_path_factory.mktemp("gt")
    pmodel = lperc.build_model(lperc.PerceptionConfig(SIZE, (8, 16)))
    encoder = lg.build_encoder(pmodel.eval())
    feats = lg.encode_games(encoder, steps)
    cfg = lg.GoalConfig(feature_dim=feats[0].shape[1], history=4, d_model=32, ff=64, size=SIZE,
                        dropout=0.0)  # fmt: skip
    model = lg.build_model(cfg)
    opt = torch.optim.Adam(model.parameters(), lr=3e-3)
    items = lg.windows(steps, cfg.history)
    x, a, v, s, y = lg.batch(steps, feats, items, cfg.history)
    for _ in range(200):
        loss = torch.nn.functional.cross_entropy(model(x, a, v, s), y)
        opt.zero_grad()
        loss.backward()
        opt.step()
    model.eval()
    with torch.no_grad():
        acc = float((model(x, a, v, s).argmax(1) == y).float().mean())
    return lg.write_goal_transformer(
        root / "goal_transformer",
        model,
        encoder,
        dataset=dataset_info(dataset, split="valid_seen"),
        perception={"folder": "untrained"},
        seed=0,
        metrics={"train_accuracy": acc, "motions": len(items)},
        training={"test": True},
    )


def test_an_overfit_goal_transformer_learns_its_motions(tiny: Path) -> None:
    m = lg.read_manifest(tiny)["metrics"]
    assert m["motions"] > 50 and m["train_accuracy"] > 0.9, m


def test_onnx_in_rust_matches_pytorch(tiny: Path, steps) -> None:
    core = _core.GoalTransformerCore(str(tiny))
    model, m = lg.load_model(tiny)
    assert core.size == SIZE and core.history == 4
    # The encoder: Rust's features of frames equal PyTorch's (the same untrained weights).
    torch.manual_seed(0)
    encoder = lg.build_encoder(lperc.build_model(lperc.PerceptionConfig(SIZE, (8, 16))).eval())
    frames = steps[1]["frames"][:6]
    rust = np.stack([core.encode(f) for f in frames]).astype(np.float32)
    with torch.no_grad():
        assert np.abs(rust - encoder(lperc.to_input(frames)).numpy()).max() < 1e-4
    # The model: a short history (left padding) and a full one.
    for n in (2, 6):
        acts = steps[1]["prev"][:n].tolist()
        up = [("Pickup", "Mug"), ("Place", "Sink")]
        got = np.array(core.scores(rust[:n], acts, up))
        k = m["history"]
        take = min(n, k)
        x = np.zeros((1, k, rust.shape[1]), np.float32)
        x[0, k - take :] = rust[n - take : n]
        a = np.full((1, k), lg.NO_ACTION)
        a[0, k - take :] = acts[n - take :]
        v = np.zeros((1, k), np.float32)
        v[0, k - take :] = 1
        sg = np.array([_core.goal_subgoal_tokens(up, 3)])
        t = torch.from_numpy
        with torch.no_grad():
            want = model(t(x), t(a), t(v), t(sg)).numpy()[0]
        assert np.abs(got - want).max() < 1e-4, (n, got, want)


def test_a_goal_transformer_refuses_another_dataset_and_bad_spellings(tiny: Path) -> None:
    with pytest.raises(hearth.DatasetError, match="trained on dataset"):
        _core.GoalTransformerCore(str(tiny), "0" * 64)
    with pytest.raises(hearth.InvalidOptionError, match="no Goal Transformer manifest"):
        _core.GoalTransformerCore(str(tiny.parent / "nowhere"))
    with pytest.raises(hearth.InvalidOptionError, match="frontier, random, goal_transformer"):
        lg.resolve("clever")
    assert lg.resolve("frontier") is None and lg.resolve("random") is None
    assert lg.resolve(f"goal_transformer:{tiny.parent}") == tiny


def test_jarvis_explores_with_it_in_both_evaluators(
    tiny: Path, dataset: Path, tmp_path: Path
) -> None:
    from hearth.agents import Jarvis

    spec = f"goal_transformer:{tiny}"
    rust = evaluation.run(
        "jarvis", "tfd", "valid_seen", tmp_path / "gt", limit=3, workers=1, dataset=dataset,
        progress=False, explorer=spec,
    )  # fmt: skip
    run = json.loads((tmp_path / "gt" / "run.json").read_text())
    assert run["explorer"] == spec and len(run["explorer_sha256"]) == 64
    frontier = evaluation.run(
        "jarvis", "tfd", "valid_seen", tmp_path / "fr", limit=3, workers=1, dataset=dataset,
        progress=False,
    )  # fmt: skip
    assert [r["steps"] for r in rust.records] != [r["steps"] for r in frontier.records]
    py = hearth.evaluate(
        lambda: Jarvis(explorer=spec, data=dataset), "tfd", "valid_seen", limit=3, workers=1,
        dataset=dataset,
    )  # fmt: skip
    strip = ("wall_ms", "agent")
    a = [{k: v for k, v in r.items() if k not in strip} for r in rust.records]
    b = [{k: v for k, v in r.items() if k not in strip} for r in py.records]
    assert a == b
    # random is the no_exploration ablation.
    rnd = evaluation.run(
        "jarvis", "tfd", "valid_seen", tmp_path / "rnd", limit=2, workers=1, dataset=dataset,
        progress=False, explorer="random",
    )  # fmt: skip
    assert json.loads((tmp_path / "rnd" / "run.json").read_text())["ablation"] == "no_exploration"
    assert rnd.n == 2
    with pytest.raises(hearth.InvalidOptionError, match="only jarvis takes --explorer"):
        evaluation.run(
            "expert", "tfd", "valid_seen", tmp_path / "x", explorer=spec, dataset=dataset,
            progress=False,
        )  # fmt: skip
    with pytest.raises(hearth.DatasetError, match="trained on dataset"):
        Jarvis(explorer="goal_transformer")  # the shipped one was not trained on the test data


def test_the_shipped_goal_transformer_loads(dataset: Path) -> None:
    ensure_runtime()
    folder = lg.WEIGHTS / "goal_transformer"
    m = lg.read_manifest(folder)
    v = m["metrics"]["valid_unseen"]
    assert v["motions"] > 1000 and v["accuracy"] > v["majority"], v
    assert sum(f.stat().st_size for f in folder.iterdir()) < 6_000_000
    core = _core.GoalTransformerCore(str(folder))
    frame = np.zeros((core.size, core.size, 3), np.uint8)
    f = np.array([core.encode(frame)], np.float32)
    scores = core.scores(f, [lg.NO_ACTION], [("Pickup", "Apple")])
    assert len(scores) == 6 and np.isfinite(scores).all()


def test_train_jarvis_modules_trains_the_goal_transformer_on_the_new_encoder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from hearth import cli, cli_train
    from hearth.train import goal_transformer as train_goal
    from hearth.train import perception as train_perception

    calls: list[tuple[str, list[str]]] = []
    monkeypatch.setattr(train_perception, "main", lambda argv: calls.append(("p", argv)) or 0)
    monkeypatch.setattr(train_goal, "main", lambda argv: calls.append(("g", argv)) or 0)
    argv = ["train", "jarvis-modules", "--out", str(tmp_path), "--quiet"]
    assert cli.main([*argv, "--modules", "perception", "goal_transformer"]) == 0
    assert [c[0] for c in calls] == ["p", "g"]
    g = calls[1][1]
    assert g[g.index("--perception") + 1] == str(tmp_path / "perception")
    assert set(cli_train.SHIPPED["goal_transformer"]) <= set(g)
    calls.clear()
    # Alone, it encodes with the shipped perception network.
    assert cli.main([*argv, "--modules", "goal_transformer"]) == 0
    assert [c[0] for c in calls] == ["g"] and "--perception" not in calls[0][1]
