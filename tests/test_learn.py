"""Imitation learning: replayed demonstrations, few-shot draws, checkpoints, E.T."""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import hearth
from hearth import data
from hearth.policy import Policy

torch = pytest.importorskip("torch")

from hearth.learn import checkpoint as ckpt  # noqa: E402
from hearth.learn import et  # noqa: E402
from hearth.learn.demos import Demonstrations, class_id, fewshot_subset  # noqa: E402
from hearth.learn.vocab import Vocabulary  # noqa: E402
from hearth.train import et as train_et  # noqa: E402

SIZE = 32


@pytest.fixture(autouse=True)
def _torch_state() -> Iterator[None]:
    """One thread, and the global torch settings training changes put back afterwards."""
    threads, det = torch.get_num_threads(), torch.are_deterministic_algorithms_enabled()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)
    torch.use_deterministic_algorithms(det)


@pytest.fixture(scope="module")
def two_families(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Another small dataset: 8 train games of two families (4 each)."""
    root = tmp_path_factory.mktemp("fewshot") / "ds"
    data.generate(
        root, sizes={"train": 8}, seed=5, families=["Coffee", "Water Plant"], progress=False
    )
    return root


def _tiny_config(vocab: Vocabulary, **kw: object) -> et.ETConfig:
    base = {"vocab_size": len(vocab), "size": SIZE, "d_model": 32, "layers": 1, "heads": 2}
    base.update(ff=64, max_dialog=96, max_history=32, max_steps=64, cnn_channels=(8, 8, 16, 16))
    base.update(kw)
    return et.ETConfig(**base)  # type: ignore[arg-type]


def _save_tiny(path: Path, dataset: Path, seed: int = 0) -> et.ETModel:
    vocab = Vocabulary.from_split("train", dataset)
    torch.manual_seed(seed)
    model = et.ETModel(_tiny_config(vocab))
    ckpt.save_checkpoint(
        path,
        model.state_dict(),
        kind="et",
        config=model.config.to_dict(),
        vocabularies={"dialog": vocab},
        dataset=ckpt.dataset_info(dataset, benchmark="edh", instances=0),
        seed=seed,
        metrics={"valid_seen": {"action_acc": 0.5}},
    )
    return model


# ---------------------------------------------------------------------------
# Demonstrations


def test_tfd_replays_reproduce_every_recorded_outcome(dataset: Path) -> None:
    demos = Demonstrations("valid_seen", "tfd", size=SIZE, data=dataset)
    games = {g.id: g for g in data.load("valid_seen", dataset).games()}
    assert len(demos) == len(games) == 12
    for item in demos.episodes():
        game = games[item["game"]]
        acts = [a for a in game.actions if a.action != 17]
        assert item["actions"].tolist() == [a.action for a in acts] + [0]
        assert item["success"][:-1].tolist() == [a.success for a in acts]
        hit = [a.action in range(9, 17) and a.target is not None for a in acts]
        assert (item["classes"][:-1] >= 0).tolist() == hit
        assert np.allclose(item["points"][:-1], [[a.x, a.y] for a in acts])
        assert item["rgb"].shape == (len(acts) + 1, SIZE, SIZE, 3)
        assert item["game_success"] is True
        assert len(item["history_actions"]) == 0 and item["future_subgoals"]


def test_edh_items_are_what_the_env_shows_and_the_segment_succeeds(dataset: Path) -> None:
    obs_keys = ["rgb", "semantic"]
    demos = Demonstrations("valid_seen", "edh", size=SIZE, observations=obs_keys, data=dataset)
    env = gym.make(
        "hearth/EDH-v0", split="valid_seen", data_path=dataset, width=SIZE, height=SIZE,
        observations=obs_keys,
    )  # fmt: skip
    assert len(demos) > 12
    for item in demos.episodes():
        obs, info = env.reset(options={"instance": item["id"]})
        assert [list(u) for u in info["dialog"]] == item["dialog"]
        hist = info["history"]["actions"]
        assert [a[0] for a in hist] == item["history_actions"].tolist()
        assert [bool(a[3]) for a in hist] == item["history_success"].tolist()
        want = [class_id(a[5]) if a[0] in range(9, 17) else -1 for a in hist]
        assert want == item["history_classes"].tolist()
        ended = False
        for t, (a, p) in enumerate(zip(item["actions"][:-1], item["points"][:-1], strict=True)):
            assert np.array_equal(obs["rgb"], item["rgb"][t])
            assert np.array_equal(obs["semantic"], item["semantic"][t])
            obs, _, terminated, truncated, info = env.step({"action": int(a), "point": p})
            assert info["action_success"] == bool(item["success"][t])
            if terminated or truncated:  # the segment's changes hold before its end
                ended = True
                break
        if not ended:
            assert np.array_equal(obs["rgb"], item["rgb"][-1])
        assert env.unwrapped.metrics()["success"], item["id"]


def test_replay_is_deterministic_and_the_cache_returns_the_same(
    dataset: Path, two_families: Path, tmp_path: Path
) -> None:
    kw = {"size": SIZE, "observations": ("rgb", "depth"), "data": dataset, "limit": 5}
    a = list(Demonstrations("valid_unseen", "edh", **kw).episodes())
    cache = tmp_path / "cache"
    b = list(Demonstrations("valid_unseen", "edh", cache_dir=cache, **kw).episodes())
    c = [Demonstrations("valid_unseen", "edh", cache_dir=cache, **kw)[i] for i in range(5)]
    assert len(list((cache / f"valid_unseen-edh-{SIZE}px").glob("*.rgb.npy"))) == 5
    for x, y, z in zip(a, b, c, strict=True):
        for k in ("rgb", "depth", "actions", "classes", "points", "history_actions"):
            assert np.array_equal(x[k], y[k]) and np.array_equal(x[k], z[k]), k
        assert x["dialog"] == z["dialog"] and x["id"] == z["id"]
    with pytest.raises(hearth.DatasetError, match="another dataset"):
        Demonstrations("train", "edh", size=SIZE, data=two_families, cache_dir=cache)


def test_demonstrations_reject_bad_options(dataset: Path) -> None:
    with pytest.raises(hearth.InvalidOptionError, match="edh, tfd"):
        Demonstrations("valid_seen", "tatc", data=dataset)
    with pytest.raises(hearth.InvalidOptionError, match="rgb"):
        Demonstrations("valid_seen", observations=("pose",), data=dataset)
    with pytest.raises(hearth.InvalidOptionError, match="task families"):
        Demonstrations("valid_seen", families=["Juggling"], data=dataset)
    with pytest.raises(hearth.UnknownSplitError):
        Demonstrations("nope", data=dataset)


def test_fewshot_subset_is_a_seeded_draw_per_family(two_families: Path) -> None:
    games = data.load("train", two_families).instances("games")
    one = fewshot_subset("train", per_family=2, seed=0, data=two_families)
    assert one == fewshot_subset("train", per_family=2, seed=0, data=two_families)
    assert len(one) == 4
    fams = [g.task.family for g in games if g.id in one]
    assert sorted(fams) == ["Coffee", "Coffee", "Water Plant", "Water Plant"]
    assert [g.id for g in games if g.id in one] == one  # split order
    draws = {tuple(fewshot_subset("train", 2, seed, two_families)) for seed in range(6)}
    assert len(draws) > 1  # another seed, another draw
    assert len(fewshot_subset("train", per_family=10, data=two_families)) == 8
    demos = Demonstrations("train", "edh", size=SIZE, per_family=2, seed=0, data=two_families)
    assert set(demos.game_ids) == set(one) and len(demos) > 0
    with pytest.raises(hearth.InvalidOptionError, match="per_family"):
        fewshot_subset("train", per_family=0, data=two_families)


def test_vocabulary_is_built_from_train_and_round_trips(dataset: Path) -> None:
    vocab = Vocabulary.from_split("train", dataset)
    assert vocab.tokens[:5] == ("<pad>", "<unk>", "<commander>", "<follower>", "<start>")
    assert {"tomato", "slice", "knife"} <= set(vocab.tokens)
    ids = vocab.encode([["Commander", "Slice the Tomato!"], ["Follower", "xyzzy ok"]])
    assert vocab.decode(ids) == "<start> <commander> slice the tomato <follower> <unk> ok"
    assert Vocabulary.from_dict(vocab.to_dict()) == vocab
    with pytest.raises(hearth.InvalidOptionError):
        Vocabulary(["a", "b"])


def test_hearth_and_the_data_side_import_without_torch() -> None:
    code = (
        "import sys; sys.modules['torch'] = None\n"
        "import hearth, hearth.learn\n"
        "from hearth.learn import fewshot_subset, Vocabulary, Demonstrations\n"
        "assert 'torch' not in [m for m in sys.modules if sys.modules[m] is not None]\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


# ---------------------------------------------------------------------------
# Checkpoints


def test_checkpoint_round_trip_and_refusals(
    dataset: Path, two_families: Path, tmp_path: Path
) -> None:
    path = tmp_path / "m.pt"
    model = _save_tiny(path, dataset)
    assert not list(tmp_path.glob(".*tmp*"))  # written atomically, nothing left over
    c = ckpt.load_checkpoint(path, dataset)
    m = c.manifest
    assert m["dataset"]["version"] == data.DATASET_VERSION
    assert m["hearth_version"] == hearth.__version__ and m["torch_version"] == torch.__version__
    assert c.metrics["valid_seen"]["action_acc"] == 0.5 and c.kind == "et"
    assert c.vocabulary() == Vocabulary.from_split("train", dataset)
    for k, v in model.state_dict().items():
        assert torch.equal(c.state_dict[k], v), k
    # Another dataset: refused, naming both manifests.
    with pytest.raises(ckpt.CheckpointError, match="manifest sha256") as e:
        ckpt.load_checkpoint(path, two_families)
    assert isinstance(e.value, hearth.DatasetError) and str(two_families) in str(e.value)
    assert ckpt.load_checkpoint(path, two_families, check_dataset=False).kind == "et"
    # Damaged files.
    raw = path.read_bytes()
    (tmp_path / "cut.pt").write_bytes(raw[: len(raw) // 2])
    (tmp_path / "junk.pt").write_bytes(b"not a checkpoint at all")
    torch.save({"weights": torch.zeros(3)}, tmp_path / "other.pt")
    for name, match in (("cut", "damaged"), ("junk", "damaged"), ("other", "not a hearth")):
        with pytest.raises(ckpt.CheckpointError, match=match):
            ckpt.load_checkpoint(tmp_path / f"{name}.pt", dataset)
    with pytest.raises(ckpt.CheckpointError, match="no such"):
        ckpt.load_checkpoint(tmp_path / "missing.pt", dataset)
    with pytest.raises(ckpt.CheckpointError, match="not a hearth"):
        et.ETPolicy.load(tmp_path / "other.pt", dataset)


def test_the_shipped_checkpoint_loads_and_names_its_dataset(dataset: Path) -> None:
    if not et.DEFAULT_WEIGHTS.exists():
        pytest.skip("no shipped weights in this checkout")
    assert et.DEFAULT_WEIGHTS.stat().st_size < 8_000_000
    policy = et.load_policy(check_dataset=False)
    assert policy.observation_size % 16 == 0
    assert policy.manifest["dataset"]["benchmark"] == "edh"
    with pytest.raises(ckpt.CheckpointError, match="trained on"):
        et.load_policy(data=dataset)  # the small test dataset is not its dataset


# ---------------------------------------------------------------------------
# E.T.


def test_et_overfits_two_episodes(dataset: Path) -> None:
    torch.manual_seed(0)
    demos = Demonstrations("valid_seen", "edh", size=SIZE, data=dataset, limit=2)
    cfg = _tiny_config(demos.vocabulary, dropout=0.0, d_model=64, heads=4, ff=128)
    samples = et.build_samples(demos.episodes(), cfg)
    model = et.ETModel(cfg)
    opt = torch.optim.AdamW(model.parameters(), lr=3e-3)
    batch = et.collate(samples)
    for _ in range(300):
        loss, stats = et.losses(model, batch)
        if stats["action_correct"] == stats["steps"] and stats["loss"] < 0.05:
            break
        opt.zero_grad()
        loss.backward()
        opt.step()
    m = et.offline_metrics(model, samples)
    assert m["action_acc"] == 1.0 and m["stop_acc"] == 1.0, m
    assert m["class_acc"] == 1.0 and m["interactions"] > 0, m


def test_windows_cut_long_episodes_and_keep_earlier_actions(dataset: Path) -> None:
    demos = Demonstrations("valid_seen", "tfd", size=SIZE, data=dataset)
    item = next(i for i in demos.episodes() if len(i["actions"]) > 40)
    cfg = _tiny_config(demos.vocabulary, max_steps=16, max_history=8)
    ws = et.windows(item, cfg)
    n = len(item["actions"])
    assert len(ws) == -(-n // 16)
    assert np.concatenate([w["target_actions"] for w in ws]).tolist() == item["actions"].tolist()
    assert ws[1]["history_actions"].tolist() == item["actions"][8:16].tolist()
    assert ws[1]["prev_actions"][0] == cfg.n_actions  # the start token
    assert ws[1]["prev_actions"][1:].tolist() == item["actions"][16:31].tolist()


def test_largest_region_point_picks_the_big_region_near_its_centre() -> None:
    mask = np.zeros((8, 10), dtype=bool)
    mask[0, 0] = True  # a small region
    mask[2:7, 3:8] = True  # the big one
    mask[4, 5] = False  # a hole at its centroid
    r, c = et.largest_region_point(mask)
    assert mask[r, c] and abs(r - 4) + abs(c - 5) == 1
    assert et.largest_region_point(np.zeros((4, 4), dtype=bool)) is None


def test_et_policy_acts_on_the_edh_env(dataset: Path, tmp_path: Path) -> None:
    path = tmp_path / "et.pt"
    _save_tiny(path, dataset)
    policy = et.ETPolicy.load(path, dataset)
    assert isinstance(policy, Policy)
    assert policy.observation_size == SIZE and policy.required_observations == ("rgb", "semantic")
    env = gym.make(
        "hearth/EDH-v0", split="valid_seen", data_path=dataset, width=SIZE, height=SIZE,
        observations=list(policy.required_observations),
    )  # fmt: skip
    for seed in range(2):
        policy.reset()
        obs, info = env.reset(seed=seed)
        for _ in range(8):
            out = policy.act(obs, info)
            a, (x, y) = out["action"], out["point"]
            assert isinstance(a, int) and 0 <= a < 17
            assert 0.0 <= x <= 1.0 and 0.0 <= y <= 1.0
            if a in range(9, 17):  # it clicks on a visible object
                assert obs["semantic"][int(y * SIZE), int(x * SIZE)] > 0
            obs, _, terminated, truncated, info = env.step(out)
            if terminated or truncated:
                break
    with pytest.raises(hearth.InvalidOptionError, match="width=32"):
        policy.act({"rgb": np.zeros((48, 48, 3), np.uint8), "semantic": np.zeros((48, 48))}, info)


def test_clicks_fall_back_to_visible_classes_then_navigation(dataset: Path, tmp_path: Path) -> None:
    path = tmp_path / "et.pt"
    _save_tiny(path, dataset)
    policy = et.ETPolicy.load(path, dataset, class_topk=2)
    sem = np.zeros((SIZE, SIZE), dtype=np.int32)
    sem[4:10, 20:30] = 7 + 1  # class 7 visible
    logits = np.full(116, -5.0)
    logits[[3, 7, 9]] = [3.0, 2.0, 1.0]  # class 3 (most likely) is not visible
    cls, (x, y) = policy._click(sem, logits)
    assert cls == 7 and sem[int(y * SIZE), int(x * SIZE)] == 8
    logits[7] = -9.0  # now neither of the two most likely is visible
    assert policy._click(sem, logits) is None


def test_training_is_deterministic(dataset: Path, tmp_path: Path) -> None:
    def train(seed: int, out: str) -> Path:
        argv = ["--benchmark", "edh", "--train-limit", "3", "--valid-limit", "2", "--epochs", "2"]
        argv += ["--size", str(SIZE), "--d-model", "32", "--layers", "1", "--heads", "2"]
        argv += ["--ff", "64", "--seed", str(seed), "--no-unseen", "--quiet"]
        argv += ["--data", str(dataset), "--out", str(tmp_path / out)]
        assert train_et.main(argv) == 0
        return tmp_path / out / "et.pt"

    a, b, c = train(0, "a"), train(0, "b"), train(1, "c")
    sa, sb, sc = (ckpt.load_checkpoint(p, dataset).state_dict for p in (a, b, c))
    assert all(torch.equal(sa[k], sb[k]) for k in sa)
    assert a.read_bytes() == b.read_bytes()
    assert not all(torch.equal(sa[k], sc[k]) for k in sa)
    curve = json.loads((tmp_path / "a" / "curve.json").read_text())
    assert [r["epoch"] for r in curve["curve"]] == [1, 2]
    m = ckpt.load_checkpoint(a, dataset).manifest
    assert m["metrics"]["best_epoch"] in (1, 2) and m["seed"] == 0
    assert m["dataset"]["instances"] == 3 and m["model"]["config"]["size"] == SIZE


def test_incremental_windows_equal_the_full_forward_pass(dataset: Path) -> None:
    vocab = Vocabulary.from_split("train", dataset)
    torch.manual_seed(3)
    model = et.ETModel(_tiny_config(vocab, max_steps=6, max_history=5))
    policy = et.ETPolicy(model, vocab)
    plain = policy.scores
    seen: list[tuple[np.ndarray, np.ndarray]] = []

    def checked(obs: dict, info: dict) -> tuple[np.ndarray, np.ndarray]:
        a, c = plain(obs, info)
        with torch.no_grad():
            fa, fc = model(policy.window_batch(), frame_embeddings=policy.window_embeddings())
        seen.append((np.concatenate([a, c]), np.concatenate([fa[0, -1], fc[0, -1]])))
        return a, c

    policy.scores = checked  # type: ignore[method-assign]
    env = gym.make(
        "hearth/EDH-v0", split="valid_seen", data_path=dataset, width=SIZE, height=SIZE,
        observations=list(policy.required_observations),
    )  # fmt: skip
    obs, info = env.reset(options={"instance": env.unwrapped.instance_ids[1]})
    starts = set()
    for _ in range(16):
        out = policy.act(obs, info)
        starts.add(policy._start_at)
        obs, _, terminated, truncated, info = env.step(out)
        if terminated or truncated:
            break
    assert len(starts) >= 3  # the window restarted
    for inc, full in seen:
        assert np.allclose(inc, full, atol=1e-4)


def test_history_frames_are_the_envs(dataset: Path) -> None:
    demos = Demonstrations("valid_seen", "edh", size=SIZE, data=dataset, history_frames=True)
    item = next(i for i in demos.episodes() if len(i["history_actions"]) > 3)
    env = gym.make(
        "hearth/EDH-v0", split="valid_seen", data_path=dataset, width=SIZE, height=SIZE,
        history_frames=True,
    )  # fmt: skip
    _, info = env.reset(options={"instance": item["id"]})
    frames = info["history"]["frames"]
    assert item["history_rgb"].shape == (len(frames), SIZE, SIZE, 3)
    assert all(np.array_equal(f, g) for f, g in zip(frames, item["history_rgb"], strict=True))


def test_et_policy_hears_the_tatc_commander(dataset: Path, tmp_path: Path) -> None:
    path = tmp_path / "et.pt"
    _save_tiny(path, dataset)
    policy = et.ETPolicy.load(path, dataset)
    obs = {"rgb": np.zeros((SIZE, SIZE, 3), np.uint8), "semantic": np.zeros((SIZE, SIZE))}
    policy.reset()
    policy.act(obs, {"dialog": [], "benchmark": "tatc", "heard": []})
    quiet = policy._dialog.copy()
    policy.act(obs, {"dialog": [], "benchmark": "tatc", "heard": ["pick up the mug"]})
    told = policy._dialog.copy()
    assert len(told) > len(quiet)
    policy.act(obs, {"dialog": [], "benchmark": "tatc", "heard": []})
    assert np.array_equal(policy._dialog, told)  # what was said stays in the dialog
