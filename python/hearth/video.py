"""Episodes you can watch: ``hearth video`` and ``hearth eval --videos K``.

Each frame of a video shows, side by side, the follower's egocentric view, the
north-up map of the home with the path it walked, and the agent's own semantic map
when it keeps one (JARVIS); below them the dialog so far, the subgoal the agent is
working on and the outcome of its last action. The last frame is held for a moment
with the episode's result.

The episode is the one ``hearth eval`` plays: the same instance, agent, seed and
commander give the same record (:func:`record_episode` returns it, and ``hearth eval
--videos`` checks it against ``results.jsonl``). MP4 goes through imageio with
imageio-ffmpeg (whose wheel ships ffmpeg), GIF through Pillow; install them with
``pip install hearth[video]``.
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from hearth import _core, data
from hearth import evaluation as evaluate
from hearth._core import DatasetError, InvalidOptionError

#: Side of each of the three panels (px).
PANEL = 300
#: Gap between panels (px).
GAP = 4
#: Height of the text strip below the panels (px).
TEXT_H = 172
#: Frame size: a multiple of 16 both ways, as video codecs want.
WIDTH = 3 * PANEL + 3 * GAP
HEIGHT = PANEL + 2 * GAP + TEXT_H
#: How long the result card stays at the end (s).
HOLD_S = 2.0
#: The formats `record_episode` writes.
FORMATS = ("mp4", "gif")

_BG = (22, 22, 28)
_FG = (232, 232, 226)
_DIM = (150, 150, 160)
_SPEAKER = {"Commander": (250, 200, 90), "Follower": (120, 190, 250)}


def _imaging() -> tuple[Any, Any, Any]:
    try:
        from PIL import Image, ImageDraw, ImageFont
    except ImportError:
        raise DatasetError("videos need Pillow: pip install hearth[video]") from None
    return Image, ImageDraw, ImageFont


class _Fonts:
    def __init__(self) -> None:
        _, _, font = _imaging()
        self.text = font.load_default(size=13)
        self.head = font.load_default(size=15)
        self.big = font.load_default(size=34)


def _fit(img: np.ndarray, side: int) -> tuple[Any, float]:
    """`img` scaled to fit a `side` x `side` box (nearest neighbour) and the scale."""
    image, _, _ = _imaging()
    h, w = img.shape[:2]
    k = min(side / w, side / h)
    size = (max(1, round(w * k)), max(1, round(h * k)))
    return image.fromarray(np.ascontiguousarray(img)).resize(size, image.NEAREST), k


def _wrap(draw: Any, text: str, font: Any, width: int) -> list[str]:
    lines, line = [], ""
    for word in text.split():
        probe = f"{line} {word}".strip()
        if line and draw.textlength(probe, font=font) > width:
            lines.append(line)
            line = word
        else:
            line = probe
    if line:
        lines.append(line)
    return lines or [""]


class Composer:
    """Turns the moments of an episode into frames (HEIGHT x WIDTH x 3 uint8).

    `title` heads the text strip (instance, agent, benchmark). The path on the map is
    drawn from the positions of the moments seen so far.
    """

    def __init__(self, title: str) -> None:
        self.title = title
        self.fonts = _Fonts()
        self.path: list[tuple[float, float]] = []
        self.last: Any = None

    def track(self, m: dict[str, Any]) -> None:
        """Follows the agent's path through a moment that gets no frame."""
        self.path.append(tuple(m["position"]))

    def frame(self, m: dict[str, Any], px_per_metre: float) -> np.ndarray:
        """The frame of one moment (a dict of :func:`hearth._core.watch_episode`)."""
        self.track(m)
        image, draw_mod, _ = _imaging()
        canvas = image.new("RGB", (WIDTH, HEIGHT), _BG)
        draw = draw_mod.Draw(canvas)
        f = self.fonts
        # 1: the egocentric view, with the clicked point of an interaction.
        ego, k = _fit(m["rgb"], PANEL)
        canvas.paste(ego, (GAP, GAP))
        if m["x"] is not None:  # an interaction: where it clicked
            x, y = GAP + m["x"] * ego.width, GAP + m["y"] * ego.height
            ok = m["success"]
            colour = (80, 220, 120) if ok else (240, 80, 80)
            draw.ellipse((x - 6, y - 6, x + 6, y + 6), outline=colour, width=2)
        # 2: the home from above with the path walked.
        top = m["top_down"]
        tv, k = _fit(top, PANEL)
        ox = GAP * 2 + PANEL + (PANEL - tv.width) // 2
        oy = GAP + (PANEL - tv.height) // 2
        canvas.paste(tv, (ox, oy))
        h = top.shape[0]
        pts = [(ox + x * px_per_metre * k, oy + (h - z * px_per_metre) * k) for x, z in self.path]
        if len(pts) > 1:
            draw.line(pts, fill=(255, 90, 40), width=2)
        if pts:
            x, y = pts[0]
            draw.rectangle((x - 3, y - 3, x + 3, y + 3), outline=(255, 90, 40), width=2)
        # 3: the agent's own map.
        x3 = GAP * 3 + PANEL * 2
        if m["map"] is not None:
            mv, _ = _fit(m["map"], PANEL)
            canvas.paste(mv, (x3 + (PANEL - mv.width) // 2, GAP + (PANEL - mv.height) // 2))
            draw.text((x3 + 6, GAP + 4), "agent's map", font=f.text, fill=_FG)
        else:
            draw.rectangle((x3, GAP, x3 + PANEL - 1, GAP + PANEL - 1), outline=(60, 60, 70))
            draw.text((x3 + 12, GAP + PANEL // 2 - 8), "no agent map", font=f.text, fill=_DIM)
        draw.text((GAP + 6, GAP + 4), "view", font=f.text, fill=_FG)
        draw.text((ox + 6, oy + 4), "home", font=f.text, fill=(30, 30, 30))
        # The text strip.
        y = PANEL + 2 * GAP + 4
        draw.text((10, y), f"{self.title}   step {m['step']}", font=f.head, fill=_FG)
        y += 20
        sub = m["subgoal"] or "-"
        draw.text((10, y), f"subgoal: {sub}", font=f.text, fill=_FG)
        if m["action"] is not None:
            outcome = "ok" if m["success"] else f"failed: {m['failure'] or '?'}"
            colour = (120, 220, 140) if m["success"] else (240, 110, 100)
            draw.text((WIDTH // 2, y), f"last: {m['action']} ({outcome})", font=f.text, fill=colour)
        y += 20
        lines: list[tuple[tuple[int, int, int], str]] = []
        for step, speaker, text in m["dialog"]:
            head = f"[{step}] {speaker}: " if step else f"{speaker}: "
            for j, line in enumerate(_wrap(draw, head + text, f.text, WIDTH - 24)):
                lines.append((_SPEAKER.get(speaker, _FG) if j == 0 else _FG, line))
        room = (HEIGHT - y - 4) // 16
        for colour, line in lines[-room:] if room > 0 else []:
            draw.text((10, y), line, font=f.text, fill=colour)
            y += 16
        self.last = canvas
        return np.asarray(canvas)

    def result_card(self, record: dict[str, Any]) -> np.ndarray:
        """The last frame with the episode's result over it."""
        image, draw_mod, _ = _imaging()
        base = self.last if self.last is not None else image.new("RGB", (WIDTH, HEIGHT), _BG)
        canvas = base.copy()
        draw = draw_mod.Draw(canvas, "RGBA")
        draw.rectangle((0, PANEL // 2 - 44, WIDTH, PANEL // 2 + 44), fill=(0, 0, 0, 190))
        ok = bool(record.get("success"))
        head = "SUCCESS" if ok else "FAILED"
        detail = (
            f"goal conditions {record.get('final_sat', 0)}/{record.get('final_total', 0)}  "
            f"steps {record.get('steps', 0)}  end: {record.get('end', '?')}"
        )
        colour = (110, 230, 140) if ok else (250, 110, 100)
        draw.text((24, PANEL // 2 - 38), head, font=self.fonts.big, fill=colour)
        draw.text((24, PANEL // 2 + 8), detail, font=self.fonts.head, fill=_FG)
        return np.asarray(canvas.convert("RGB"))


class _Writer:
    """Frames to an MP4 (imageio-ffmpeg) or a GIF (Pillow), written atomically."""

    def __init__(self, out: Path, fps: float, every: int) -> None:
        self.out = out
        self.fps = fps
        self.every = every
        self.kind = out.suffix.lower().lstrip(".")
        if self.kind not in FORMATS:
            raise InvalidOptionError(f"unknown video format {out.suffix!r}: .mp4 or .gif")
        out.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=out.parent, prefix=f".{out.stem}.", suffix=out.suffix)
        os.close(fd)
        self.tmp = Path(tmp)
        self.count = 0
        self.gif: list[Any] = []
        self.mp4: Any = None
        if self.kind == "mp4":
            try:
                import imageio.v2 as imageio
            except ImportError:
                raise DatasetError("MP4 videos need imageio: pip install hearth[video]") from None
            try:
                self.mp4 = imageio.get_writer(
                    str(self.tmp),
                    format="FFMPEG",
                    mode="I",
                    fps=fps,
                    codec="libx264",
                    quality=7,
                    pixelformat="yuv420p",
                    macro_block_size=16,
                    ffmpeg_log_level="error",
                )
            except Exception as e:  # no ffmpeg backend
                self.tmp.unlink(missing_ok=True)
                raise DatasetError(
                    f"cannot write MP4 ({e}): pip install hearth[video] (imageio-ffmpeg)"
                ) from None

    def wants(self) -> bool:
        """Whether the next moment becomes a frame (every `every`-th does); counts it."""
        self.count += 1
        return (self.count - 1) % self.every == 0

    def add(self, frame: np.ndarray) -> None:
        """Adds a frame."""
        if self.mp4 is not None:
            self.mp4.append_data(frame)
        else:
            image, _, _ = _imaging()
            small = image.fromarray(frame).resize((WIDTH // 2, HEIGHT // 2), image.BILINEAR)
            self.gif.append(small.quantize(colors=128, method=image.Quantize.MEDIANCUT))

    def hold(self, frame: np.ndarray, seconds: float) -> None:
        """Shows `frame` for `seconds`."""
        for _ in range(max(1, round(seconds * self.fps))):
            self.add(frame)

    def close(self) -> Path:
        """Finishes the file and moves it into place."""
        try:
            if self.mp4 is not None:
                self.mp4.close()
            else:
                if not self.gif:
                    raise DatasetError("no frames to write")
                self.gif[0].save(
                    self.tmp,
                    format="GIF",
                    save_all=True,
                    append_images=self.gif[1:],
                    duration=round(1000 / self.fps),
                    loop=0,
                )
            mask = os.umask(0)
            os.umask(mask)
            os.chmod(self.tmp, 0o666 & ~mask)
            os.replace(self.tmp, self.out)
        finally:
            self.tmp.unlink(missing_ok=True)
        return self.out

    def abort(self) -> None:
        """Drops the partial file."""
        try:
            if self.mp4 is not None:
                self.mp4.close()
        except Exception:
            pass
        self.tmp.unlink(missing_ok=True)


def _find(split: str | None, benchmark: str | None, instance: str, dataset: Any) -> tuple:
    kinds = [benchmark] if benchmark else list(evaluate.BENCHMARKS)
    if split:
        splits = [split]
    else:
        data.load("valid_unseen", dataset)  # the default dataset, generated if missing
        held = data.Dataset(dataset).splits
        splits = [s for s in data.SPLITS if s in held]
    for s in splits:
        part = data.load(s, dataset)
        for b in kinds:
            for inst in part.instances(evaluate.BENCHMARKS[b]):
                if inst.id == instance:
                    game = None
                    if b == "edh":
                        game = next(g.raw for g in part.instances("games") if g.id == inst.game)
                    return s, b, inst, game
    where = f"{benchmark or 'any benchmark'} of {split or 'any split'}"
    raise InvalidOptionError(f"no instance {instance!r} in {where} (see the split's .jsonl files)")


def record_episode(
    instance: str,
    out: str | os.PathLike[str],
    *,
    agent: str = "jarvis",
    benchmark: str | None = None,
    split: str | None = None,
    seed: int = 0,
    commander: str = "full",
    ablation: str | None = None,
    planner: str = "lexicon",
    perception: str = "oracle",
    explorer: str = "frontier",
    dataset: str | os.PathLike[str] | None = None,
    fps: float = 8.0,
    every: int | None = None,
    size: int = PANEL,
    px_per_metre: float = 40.0,
    raw: tuple[str, str | None] | None = None,
    poster: str | os.PathLike[str] | None = None,
) -> dict[str, Any]:
    """Plays instance `instance` with `agent` (as ``hearth eval`` does) and writes its
    video to `out` (``.mp4`` or ``.gif``); returns the episode's record.

    `benchmark` and `split` narrow the search for the id (default: all). `every` keeps
    every n-th step (default 1 for MP4, 2 for GIF, which is also drawn at half size);
    `fps` is frames per second of the file. `raw` gives the instance's JSON record (and
    its game's, for EDH) directly, with `benchmark`, instead of looking the id up.
    `poster`, when given, gets the episode's last frame as a PNG (a video's still).
    """
    target = Path(out)
    kind = target.suffix.lower().lstrip(".")
    if kind not in FORMATS:
        raise InvalidOptionError(f"unknown video format {target.suffix!r}: .mp4 or .gif")
    if not (0.5 <= fps <= 60):
        raise InvalidOptionError(f"fps {fps} out of range: 0.5 to 60")
    every = every if every is not None else (1 if kind == "mp4" else 2)
    if every < 1:
        raise InvalidOptionError("every must be at least 1")
    if commander not in evaluate.COMMANDER_LEVELS:
        raise InvalidOptionError(
            f"unknown commander level {commander!r}: expected one of "
            f"{', '.join(evaluate.COMMANDER_LEVELS)}"
        )
    if benchmark is not None and benchmark not in evaluate.BENCHMARKS:
        raise InvalidOptionError(f"unknown benchmark {benchmark!r}: expected edh, tfd or tatc")
    if raw is not None:
        if benchmark is None:
            raise InvalidOptionError("raw records need their benchmark")
        record, game = raw
        bench, where = benchmark, split
    else:
        where, bench, inst, game = _find(split, benchmark, instance, dataset)
        record = inst.raw
    rust = agent in evaluate.AGENTS
    planner_dir, seeing, exploring, ablation = evaluate.learned_modules(
        agent, bench, ablation, planner, perception, explorer
    )
    learned = planner_dir is not None or seeing is not None or exploring is not None
    root = data.load(where or "valid_unseen", dataset).root if learned else None
    title = f"{instance}  {bench.upper()}  {agent}" + (f" ({ablation})" if ablation else "")
    if bench == "tatc":
        title += f"  commander: {commander}"
    comp = Composer(title)
    writer = _Writer(target, fps, every)
    failed: list[BaseException] = []

    def on_moment(m: dict[str, Any]) -> None:
        if writer.wants():
            writer.add(comp.frame(m, px_per_metre))
        else:
            comp.track(m)

    try:
        if rust:
            line = _core.watch_episode(
                bench,
                record,
                agent,
                on_moment,
                game,
                seed,
                commander=commander,
                ablation=ablation,
                **evaluate.module_args(planner_dir, seeing, exploring, root),
                size=size,
                px_per_metre=px_per_metre,
            )
        else:
            if ablation is not None or learned:
                raise InvalidOptionError(
                    "a Python policy takes no --ablation, --planner, --perception or --explorer"
                )
            policy = evaluate.policy_factory(agent, dataset)()

            def on_session(session: Any) -> None:
                if failed:
                    return
                try:
                    # A policy may show what it is doing (hearth.agents.Jarvis does).
                    seen = policy.inspect() if callable(getattr(policy, "inspect", None)) else {}
                    sub = seen.get("subgoal")
                    m = session.watch(size, px_per_metre, None if sub is None else str(sub))
                    if seen.get("map") is not None:
                        m["map"] = np.asarray(seen["map"], dtype=np.uint8)
                    on_moment(m)
                except BaseException as e:
                    failed.append(e)

            line = evaluate.play(
                policy,
                bench,
                record,
                game,
                seed=seed,
                commander=commander,
                name=agent,
                watch=on_session,
            )
        if failed:
            raise failed[0]
        rec = json.loads(line)
        if rec.get("error"):
            raise DatasetError(f"{instance}: the episode crashed: {rec['error']}")
        last = comp.last
        writer.hold(comp.result_card(rec), HOLD_S)
        writer.close()
        if poster is not None and last is not None:
            fd, tmp = tempfile.mkstemp(dir=Path(poster).parent, suffix=".png")
            os.close(fd)
            last.save(tmp, format="PNG")
            os.chmod(tmp, 0o644)
            os.replace(tmp, poster)
    except BaseException:
        writer.abort()
        raise
    return rec


def same_episode(a: dict[str, Any], b: dict[str, Any]) -> bool:
    """Whether two records are the same episode (all but the wall time)."""
    skip = {"wall_ms"}
    return {k: v for k, v in a.items() if k not in skip} == {
        k: v for k, v in b.items() if k not in skip
    }


def pick(records: Sequence[dict[str, Any]], k: int) -> list[dict[str, Any]]:
    """The first `k` failures and the first `k` successes, in results order."""
    fails = [r for r in records if not r.get("success") and not r.get("error")][:k]
    wins = [r for r in records if r.get("success")][:k]
    keep = {id(r) for r in fails + wins}
    return [r for r in records if id(r) in keep]


def eval_videos(
    folder: str | os.PathLike[str],
    k: int,
    *,
    fmt: str = "mp4",
    dataset: str | os.PathLike[str] | None = None,
    log: Callable[[str], None] | None = None,
) -> list[Path]:
    """Videos of the first `k` failures and `k` successes of a ``hearth eval`` folder,
    into ``FOLDER/videos/ID.FMT``, each checked to replay its record exactly (an MP4
    with its last frame as ``ID.png``, the page's still); also ``videos/index.json``
    (id, success, file, poster) and a Videos section in ``summary.md``. Returns the
    files."""
    root = Path(folder)
    config = json.loads((root / "run.json").read_text(encoding="utf-8"))
    if config.get("dialogs", "generated") != "generated":
        raise InvalidOptionError("--videos is for the split's own instances, not human dialogs")
    if config.get("commander_policy"):
        raise InvalidOptionError("--videos needs the built-in commander")
    if fmt not in FORMATS:
        raise InvalidOptionError(f"unknown video format {fmt!r}: mp4 or gif")
    records = [json.loads(x) for x in evaluate._read_results(root / "results.jsonl")]
    chosen = pick(records, k)
    bench, split = config["benchmark"], config["split"]
    part = data.load(split, dataset)
    raws = {i.id: i for i in part.instances(evaluate.BENCHMARKS[bench])}
    games = {g.id: g.raw for g in part.instances("games")} if bench == "edh" else {}
    out = root / "videos"
    written, index = [], []
    for r in chosen:
        inst = raws[r["id"]]
        path = out / f"{r['id']}.{fmt}"
        got = record_episode(
            r["id"],
            path,
            agent=config["agent"],
            benchmark=bench,
            split=split,
            seed=config["seed"],
            commander=config.get("commander") or "full",
            ablation=config.get("ablation"),
            planner=config.get("planner", "lexicon"),
            perception=config.get("perception", "oracle"),
            explorer=config.get("explorer", "frontier"),
            dataset=dataset,
            raw=(inst.raw, games.get(inst.game) if bench == "edh" else None),
            poster=out / f"{r['id']}.png" if fmt == "mp4" else None,
        )
        if not same_episode(got, r):
            path.unlink(missing_ok=True)
            raise DatasetError(
                f"{r['id']}: the replayed episode differs from results.jsonl "
                "(the agent is not deterministic, or the folder is from another build)"
            )
        written.append(path)
        entry = {"id": r["id"], "success": bool(r["success"]), "file": path.name}
        if fmt == "mp4":
            entry["poster"] = f"{r['id']}.png"
        index.append(entry)
        if log is not None:
            log(f"wrote {path} ({'success' if r['success'] else 'failure'})")
    evaluate._atomic_write(out / "index.json", json.dumps(index, indent=1) + "\n")
    summary = json.loads((root / "summary.json").read_text(encoding="utf-8"))
    links = [
        f"- [{v['id']}](videos/{v['file']}) ({'success' if v['success'] else 'failure'})"
        for v in index
    ]
    text = evaluate.render_summary(summary) + "\n\nVideos\n\n" + "\n".join(links) + "\n"
    evaluate._atomic_write(root / "summary.md", text)
    return written


__all__ = [
    "FORMATS",
    "Composer",
    "eval_videos",
    "pick",
    "record_episode",
    "same_episode",
]
