"""The learned language planner: tokenisation, training, ONNX export, the Rust runtime's
outputs against PyTorch's, dataset checks, and JARVIS with it in both evaluators."""

from __future__ import annotations

import json
import random
from pathlib import Path

import pytest

torch = pytest.importorskip("torch")
pytest.importorskip("onnxruntime")

import hearth  # noqa: E402
from hearth import _core, evaluation  # noqa: E402
from hearth.learn import planner as lp  # noqa: E402
from hearth.learn.checkpoint import dataset_info  # noqa: E402
from hearth.train import planner as train_planner  # noqa: E402


def _tiny_planner(
    tmp: Path, dataset: Path, benchmark: str = "tfd", n: int = 6, output: str = "subgoals"
) -> Path:
    """A tiny planner overfit on the first `n` valid_seen examples (seconds)."""
    torch.manual_seed(0)
    ex = lp.split_examples("valid_seen", benchmark, dataset)[:n]
    src_vocab, tgt_vocab = lp.build_vocabularies(ex, min_count=1, output=output)
    vocab = _core.PlannerVocab(src_vocab)
    idx = {t: k for k, t in enumerate(tgt_vocab)}
    srcs = vocab.ids_many([(e.dialog, e.history) for e in ex], 256, True)
    tgts = [[idx[t] for t in e.targets(output)] for e in ex]
    cfg = lp.PlannerConfig(
        len(src_vocab),
        len(tgt_vocab),
        d_model=32,
        layers=1,
        heads=2,
        ff=64,
        hidden=48,
        dropout=0.0,
        max_source=256,
        max_output=200,
        beam=4,
        output=output,
    )
    model = lp.build_model(cfg)
    opt = torch.optim.AdamW(model.parameters(), lr=1e-2)
    src = train_planner._pad(srcs)
    tgt = train_planner._pad([[lp.BOS, *t, lp.EOS] for t in tgts])
    for _ in range(400):
        logits = model(src, src == lp.PAD, tgt[:, :-1])
        loss = torch.nn.functional.cross_entropy(
            logits.reshape(-1, logits.shape[-1]), tgt[:, 1:].reshape(-1), ignore_index=lp.PAD
        )
        if float(loss.detach()) < 0.01:
            break
        opt.zero_grad()
        loss.backward()
        opt.step()
    model.eval()
    folder = tmp / f"planner_{benchmark}"
    lp.write_planner(
        folder,
        model,
        benchmark=benchmark,
        source_vocab=src_vocab,
        target_vocab=tgt_vocab,
        dataset=dataset_info(dataset, benchmark=benchmark, split="valid_seen"),
        seed=0,
        metrics={},
        training={"test": True},
    )
    return folder


@pytest.fixture(scope="module")
def tiny(tmp_path_factory: pytest.TempPathFactory, dataset: Path) -> Path:
    lp.ensure_runtime()
    folder = tmp_path_factory.mktemp("planner")
    _tiny_planner(folder, dataset, "edh", n=4)  # learned:DIR takes a folder of both
    return _tiny_planner(folder, dataset)


def test_source_tokens_mark_speakers_and_history() -> None:
    toks = _core.planner_source_tokens(
        [("Commander", "Make coffee!"), ("Follower", "ok")],
        [("Navigate", "Mug"), ("Pickup", "Mug")],
    )
    assert toks == ["<c>", "make", "coffee", "!", "<f>", "ok", "<h>", "Pickup:Mug"]
    canon = _core.planner_source_tokens([("Commander", "grab the coffee cup")], [], True)
    assert canon == ["<c>", "grab", "the", "#Mug"]
    with pytest.raises(hearth.InvalidOptionError, match="Commander"):
        _core.planner_source_tokens([("Narrator", "hi")])
    with pytest.raises(hearth.InvalidOptionError, match="Navigate, Pickup"):
        _core.planner_source_tokens([], [("Juggle", "Mug")])
    with pytest.raises(hearth.InvalidOptionError, match="starts with"):
        _core.PlannerVocab(["hello"])


def test_augmentation_is_seeded_and_keeps_speakers() -> None:
    d = [
        ("Commander", "Please pick up the mug and place it in the coffee maker."),
        ("Follower", "ok"),
        ("Commander", "then turn on the coffee maker"),
    ]
    a = lp.augment(d, random.Random(5))
    assert a == lp.augment(d, random.Random(5))
    assert {s for s, _ in a} <= {"Commander", "Follower"}
    outs = {json.dumps(lp.augment(d, random.Random(k))) for k in range(40)}
    assert len(outs) > 20, "augmentation barely varies the dialog"
    # Other names for the same object appear (coffee maker -> coffee machine etc.).
    text = " ".join(t for o in outs for _, t in json.loads(o))
    assert "coffee machine" in text or "espresso machine" in text or "coffeemaker" in text


def test_overfit_planner_reproduces_its_targets_in_torch_and_in_rust(
    tiny: Path, dataset: Path
) -> None:
    model, manifest = lp.load_model(tiny)
    ex = lp.split_examples("valid_seen", "tfd", dataset)[:6]
    core = _core.PlannerCore(str(tiny))
    vocab = _core.PlannerVocab(manifest["source_vocab"])
    srcs = vocab.ids_many([(e.dialog, e.history) for e in ex], 256, True)
    tgt_vocab = manifest["target_vocab"]
    for e, src in zip(ex, srcs, strict=True):
        assert core.source_ids(e.dialog, e.history) == src
        s = torch.tensor([src])
        greedy = lp.greedy_decode(model, s, s == lp.PAD, 200)[0]
        assert [tgt_vocab[t] for t in greedy] == [lp.target_token(*g) for g in e.future]
        assert core.plan(e.dialog, e.history) == e.future, e.id


def test_a_task_planner_parses_the_task_and_the_recipes_expand_it(
    tmp_path: Path, dataset: Path
) -> None:
    folder = _tiny_planner(tmp_path, dataset, output="task")
    core = _core.PlannerCore(str(folder))
    assert core.output == "task"
    for e in lp.split_examples("valid_seen", "tfd", dataset)[:6]:
        assert core.decode(e.dialog, e.history) == e.targets("task"), e.id
        plan = core.plan(e.dialog, e.history)
        # The recipe of the task: its interactions are the family's (a non-empty plan
        # that reaches the task's object classes).
        assert plan and any(v != "Navigate" for v, _ in plan), e.id


def test_onnx_in_rust_matches_pytorch(tiny: Path, dataset: Path) -> None:
    model, _ = lp.load_model(tiny)
    core = _core.PlannerCore(str(tiny))
    e = lp.split_examples("valid_seen", "tfd", dataset)[7]
    src = core.source_ids(e.dialog, e.history)
    mem_r, s, d, h_r = core.encode(src)
    with torch.no_grad():
        mem_t, h_t = model.encode(torch.tensor([src]))
    assert (s, d) == tuple(mem_t.shape[1:])
    assert torch.allclose(torch.tensor(mem_r).reshape(mem_t.shape), mem_t, atol=1e-4)
    assert torch.allclose(torch.tensor(h_r), h_t[0], atol=1e-4)
    prev = [lp.BOS, 5, 7]
    hid = torch.randn(3, h_t.shape[1])
    logp_r, h2_r = core.step(mem_r, s, d, prev, hid.flatten().tolist())
    with torch.no_grad():
        logp_t, h2_t = model.step(torch.tensor(prev), hid, mem_t.repeat(3, 1, 1))
    assert torch.allclose(torch.tensor(logp_r).reshape(logp_t.shape), logp_t, atol=1e-4)
    assert torch.allclose(torch.tensor(h2_r).reshape(h2_t.shape), h2_t, atol=1e-4)


def test_a_planner_refuses_another_dataset(tiny: Path) -> None:
    with pytest.raises(hearth.DatasetError, match="trained on dataset"):
        _core.PlannerCore(str(tiny), "0" * 64)
    with pytest.raises(hearth.InvalidOptionError, match="no planner manifest"):
        _core.PlannerCore(str(tiny.parent / "nowhere"))
    with pytest.raises(hearth.InvalidOptionError, match="lexicon, learned, learned:DIR"):
        lp.resolve("smart", "edh")


def test_planner_quality_and_eval_take_a_learned_planner(
    tiny: Path, dataset: Path, tmp_path: Path
) -> None:
    q = evaluation.planner_quality("valid_seen", dataset, f"learned:{tiny.parent}")
    # The TfD planner was overfit on the first six TfD instances of 12.
    assert q["tfd"]["all"]["n"] == 12 and q["tfd"]["all"]["exact"] >= 6 / 12
    assert q["human"]["all"]["n"] == len(_core.human_dialogs_heldout())
    assert 0 < q["human_heldout"]["all"]["n"] < q["human"]["all"]["n"]
    out = tmp_path / "ev"
    s = evaluation.run(
        "jarvis",
        "tfd",
        "valid_seen",
        out,
        limit=3,
        workers=1,
        dataset=dataset,
        progress=False,
        planner=f"learned:{tiny.parent}",
    )
    assert s.n == 3
    run = json.loads((out / "run.json").read_text())
    assert run["planner"] == f"learned:{tiny.parent}" and len(run["planner_sha256"]) == 64
    with pytest.raises(hearth.InvalidOptionError, match="only jarvis"):
        evaluation.run(
            "expert",
            "tfd",
            "valid_seen",
            tmp_path / "x",
            planner="learned",
            dataset=dataset,
            progress=False,
        )


def test_python_jarvis_with_a_learned_planner_gets_the_evaluator_records(
    tiny: Path, dataset: Path, tmp_path: Path
) -> None:
    from hearth.agents import Jarvis

    folder = f"learned:{tiny.parent}"
    for bench in ("tfd", "edh"):
        rust = evaluation.run(
            "jarvis",
            bench,
            "valid_seen",
            tmp_path / bench,
            limit=4,
            workers=1,
            dataset=dataset,
            progress=False,
            planner=folder,
        )
        py = hearth.evaluate(
            lambda: Jarvis(planner=folder, data=dataset),
            bench,
            "valid_seen",
            limit=4,
            workers=1,
            dataset=dataset,
        )
        strip = ("wall_ms", "agent")
        a = [{k: v for k, v in r.items() if k not in strip} for r in rust.records]
        b = [{k: v for k, v in r.items() if k not in strip} for r in py.records]
        assert len(a) == 4 and a == b, bench
    with pytest.raises(hearth.DatasetError, match="trained on dataset"):
        Jarvis(planner="learned")  # the shipped planners were not trained on the test data


def test_the_shipped_planners_load_and_refuse_the_test_dataset(dataset: Path) -> None:
    lp.ensure_runtime()
    for bench in ("edh", "tfd"):
        folder = lp.WEIGHTS / f"planner_{bench}"
        m = lp.read_manifest(folder)
        assert m["benchmark"] == bench and m["metrics"]["beam"]["valid_unseen"]["n"] > 0
        size = sum(f.stat().st_size for f in folder.iterdir())
        assert size < 12_000_000, size
        core = _core.PlannerCore(str(folder))  # no dataset check
        if bench == "tfd":
            said = [("Follower", "hi, what should I do?"), ("Commander", "Make a cup of coffee")]
            plan = core.plan(said)
            assert ("ToggleOn", "CoffeeMachine") in plan, plan
        else:
            said = [("Commander", "Make a coffee"), ("Commander", "put it in the coffee maker")]
            plan = core.plan(said, [("Navigate", "Mug"), ("Pickup", "Mug")])
            assert any(c == "CoffeeMachine" and v != "Navigate" for v, c in plan), plan
        with pytest.raises(hearth.DatasetError, match="trained on dataset"):
            lp.load("learned", bench, dataset)
