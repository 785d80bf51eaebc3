"""Episodes you can watch: `hearth video`, `hearth eval --videos`, and the
report page, looked at in headless Chromium."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from hearth import _core, data, video
from hearth import evaluation as evaluate
from hearth._core import InvalidOptionError
from hearth.cli import main

imageio = pytest.importorskip("imageio.v2", reason="pip install hearth[video]")
Image = pytest.importorskip("PIL.Image")


@pytest.fixture(scope="module")
def short_tatc(dataset: Path) -> data.TatcInstance:
    """The valid_unseen TATC instance with the shortest reference (a short episode)."""
    insts = data.load("valid_unseen", dataset).instances("tatc")
    return min(insts, key=lambda i: (i.ref_len, i.id))


@pytest.fixture(scope="module")
def short_edh(dataset: Path) -> tuple[data.EdhInstance, str]:
    """The valid_unseen EDH instance with the shortest reference, and its game."""
    part = data.load("valid_unseen", dataset)
    inst = min(part.instances("edh"), key=lambda i: (i.ref_len, i.id))
    return inst, next(g.raw for g in part.instances("games") if g.id == inst.game)


@pytest.mark.slow
def test_mp4_shows_the_episode_that_eval_plays(short_edh, dataset, tmp_path):
    inst, game = short_edh
    out = tmp_path / "ep.mp4"
    rec = video.record_episode(inst.id, out, benchmark="edh", dataset=dataset)
    # Watching changes nothing: the record is the evaluator's, to the byte but wall time.
    plain = json.loads(_core.evaluate("edh", [inst.raw], "jarvis", {inst.game: game}, 0, 1)[0])
    assert video.same_episode(rec, plain)
    assert rec["id"] == inst.id
    count, first, last = 0, None, None
    for f in imageio.get_reader(str(out)):
        count += 1
        first = f if first is None else first
        last = f
    # One frame per step plus the start, then the held result card.
    hold = round(video.HOLD_S * 8.0)
    assert count == rec["steps"] + 1 + hold
    assert first.shape == (video.HEIGHT, video.WIDTH, 3)
    first, last = first.astype(int), last.astype(int)
    assert first.std() > 20, "the frame shows pictures, not a blank"
    view = first[video.GAP : video.GAP + video.PANEL, video.GAP : video.GAP + video.PANEL]
    assert view.std() > 10, "the egocentric panel is drawn"
    jarvis_map = first[:, 2 * video.PANEL + 3 * video.GAP :]
    assert jarvis_map.std() > 10, "JARVIS's map panel is drawn"
    assert np.abs(first - last).mean() > 5, "the result card differs from the start"
    assert oct(out.stat().st_mode & 0o777) != oct(0o600), "a normal file, not a temp file's mode"
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")], "no temp files left"


@pytest.mark.slow
def test_gif_and_the_python_follower(short_tatc, dataset, tmp_path):
    out = tmp_path / "ep.gif"
    rec = video.record_episode(
        short_tatc.id,
        out,
        agent="hearth.agents:Jarvis",
        benchmark="tatc",
        split="valid_unseen",
        dataset=dataset,
        every=5,
    )
    im = Image.open(out)
    assert im.format == "GIF" and im.size == (video.WIDTH // 2, video.HEIGHT // 2)
    assert im.n_frames > 2
    # The Python JARVIS shows its map too (hearth.agents.Jarvis.inspect).
    im.seek(im.n_frames // 2)
    mid = np.asarray(im.convert("RGB")).astype(int)
    assert mid[: video.PANEL // 2, (2 * video.PANEL + 3 * video.GAP) // 2 :].std() > 10
    # The same Python policy without a camera plays the same episode.
    from hearth.agents import Jarvis

    plain = json.loads(
        evaluate.play(Jarvis(), "tatc", short_tatc.raw, None, name="hearth.agents:Jarvis")
    )
    assert video.same_episode(rec, plain)


def test_edh_video_starts_after_the_history(short_edh):
    inst, game = short_edh
    seen: list[dict] = []
    line = _core.watch_episode("edh", inst.raw, "expert", seen.append, game, 0)
    rec = json.loads(line)
    assert rec["success"], "the expert finishes the segment"
    # One moment at the start (after the replayed history: step 0), then one per action.
    assert [m["step"] for m in seen] == list(range(rec["steps"] + 1))
    assert seen[0]["action"] is None and all(m["action"] for m in seen[1:])
    assert seen[0]["map"] is None, "the expert keeps no map of its own"
    assert [d[1] for d in seen[0]["dialog"]] == [u.speaker for u in inst.dialog]
    # The path: positions in metres inside the home's top-down picture.
    h, w = seen[0]["top_down"].shape[:2]
    for m in seen:
        x, z = m["position"]
        assert 0 <= x * 40 <= w and 0 <= z * 40 <= h


def test_bad_video_requests_are_named(short_tatc, dataset, tmp_path):
    with pytest.raises(InvalidOptionError, match=r"mp4 or \.gif"):
        video.record_episode(short_tatc.id, tmp_path / "ep.avi", dataset=dataset)
    with pytest.raises(InvalidOptionError, match="no instance 'nope'"):
        video.record_episode("nope", tmp_path / "ep.mp4", benchmark="tatc", dataset=dataset)
    with pytest.raises(InvalidOptionError, match="fps"):
        video.record_episode(short_tatc.id, tmp_path / "ep.mp4", fps=0, dataset=dataset)
    with pytest.raises(_core.HearthError, match="frame size"):
        _core.watch_episode("tatc", short_tatc.raw, "jarvis", print, size=4)

    # A failing callback stops the episode with its own error, and no file is left.
    def boom(_m):
        raise RuntimeError("camera broke")

    with pytest.raises(RuntimeError, match="camera broke"):
        _core.watch_episode("tatc", short_tatc.raw, "jarvis", boom)
    assert list(tmp_path.iterdir()) == []


def _chromium() -> str:
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        if os.environ.get("HEARTH_BROWSER_TESTS") == "required":
            pytest.fail("chromium is missing (make test installs Debian's chromium)")
        pytest.skip("no chromium here: `make test` installs it and runs this test")
    return exe


def _browse(exe: str, page: Path, profile: Path, *args: str) -> subprocess.CompletedProcess:
    flags = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--hide-scrollbars",
        f"--user-data-dir={profile}",
        "--virtual-time-budget=8000",
    ]
    return subprocess.run(
        [exe, *flags, *args, page.as_uri()],
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    )


def _black_band(img: np.ndarray) -> tuple[int, int, int]:
    """(x0, x1, bottom) of the topmost band of near-black pixels at least 200 wide and 10
    rows high in a screenshot (the strip under a video frame's three views)."""
    dark = img.sum(axis=2) < 60
    streak: list[tuple[int, int]] = []
    for y in range(dark.shape[0]):
        row = np.concatenate(([0], dark[y].astype(np.int8), [0]))
        edges = np.flatnonzero(np.diff(row))
        starts, ends = edges[::2], edges[1::2]
        k = int(np.argmax(ends - starts)) if len(starts) else -1
        run = (int(starts[k]), int(ends[k])) if k >= 0 and ends[k] - starts[k] >= 200 else None
        if run is not None and (not streak or abs(run[0] - streak[-1][0]) <= 2):
            streak.append(run)
        elif len(streak) >= 10:
            break
        else:
            streak = [run] if run is not None else []
    assert len(streak) >= 10, "no black band of a video frame on the page"
    return streak[-1][0], streak[-1][1], y


@pytest.mark.slow
def test_eval_videos_and_the_report_page_in_a_browser(dataset, tmp_path, capsys):
    exe = _chromium()
    folder = tmp_path / "run"
    argv = [
        "eval",
        "--agent",
        "jarvis",
        "--benchmark",
        "edh",
        "--split",
        "valid_unseen",
        "--limit",
        "6",
        "--out",
        str(folder),
        "--data",
        str(dataset),
        "--quiet",
        "--videos",
        "1",
    ]
    assert main(argv) == 0
    records = [json.loads(x) for x in (folder / "results.jsonl").read_text().splitlines()]
    index = json.loads((folder / "videos" / "index.json").read_text())
    want = {r["id"] for r in video.pick(records, 1)}
    assert {v["id"] for v in index} == want and want
    assert {v["success"] for v in index} == {r["success"] for r in records}
    summary = (folder / "summary.md").read_text()
    for v in index:
        assert (folder / "videos" / v["file"]).stat().st_size > 10_000
        assert f"(videos/{v['file']})" in summary, "summary.md links every video"
        still = Image.open(folder / "videos" / v["poster"])
        assert still.size == (video.WIDTH, video.HEIGHT)
    rep = tmp_path / "report"
    assert main(["report", str(folder), "--out", str(rep), "--plots"]) == 0
    page = rep / "index.html"
    assert "Videos" in (rep / "report.md").read_text()
    # Look at it as a person would: the videos and plots load, the tables are there.
    dom = _browse(exe, page, tmp_path / "profile", "--dump-dom").stdout
    assert dom.count('data-loaded="yes"') == len(index) + 2, dom[-2000:]
    assert "error" not in [x.split('"')[0] for x in dom.split('data-loaded="')[1:]]
    assert "SR [TLW]" in dom and "Failure reasons" in dom
    assert dom.count(' poster="') == len(index), "each MP4 shows its last frame as a still"
    shot = tmp_path / "shot.png"
    _browse(exe, page, tmp_path / "profile", "--window-size=1280,1400", f"--screenshot={shot}")
    img = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    assert img.shape == (1400, 1280, 3)
    # The page's background is light and far from uniform with the tables and plots.
    assert img.std() > 25
    # The video shows its still: find the video by the black band at the bottom of its
    # frames (the widest run of black pixels on the page), and compare the picture above
    # the player's controls with the poster file.
    (v,) = index
    x0, x1, y1 = _black_band(img)
    poster = Image.open(folder / "videos" / v["poster"]).convert("RGB")
    w = x1 - x0
    h = round(w * poster.height / poster.width)
    assert w > 200 and y1 - h >= 0, (x0, x1, y1)
    want = np.asarray(poster.resize((w, h))).astype(int)
    shown = img[y1 - h : y1, x0:x1]
    top = int(h * 0.6)
    diff = np.abs(shown[:top] - want[:top]).mean()
    assert diff < 20, f"the page shows something else where the video is ({diff:.1f})"
    background = np.abs(img[:top, -w:] - want[:top]).mean()
    assert background > 3 * diff, "the poster stands out from the page"
