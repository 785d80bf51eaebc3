"""JARVIS's learned language planner: dialog (and, for EDH, the subgoals done) in,
future subgoals out.

The network is a small encoder-decoder trained from scratch on the train split (no
pretrained text model can be installed offline): a pre-norm Transformer encoder over the
dialog's words and a GRU decoder with dot-product attention that emits one ``Verb:Class``
token per subgoal. The tokenisation is the Rust core's (``hearth._core.PlannerVocab``), so
that training here and inference inside the evaluator read the same ids.

With ``output="task"`` the network emits the TEACh task instead (``F:<family>`` then
``P:<parameter>`` tokens) and the Rust lexicon planner's recipes expand it into
subgoals: a learned parser of the dialog with exact counts and orders.

With ``canonical_objects`` (the default) every object mention the Rust lexicon recognises
(names, synonyms, typos, plurals) reaches the network as one type token (``#Mug``), so
names people use and the generator's meet in one input.

A trained planner is a folder (see :func:`write_planner`): ``manifest.json``,
``encoder.onnx``, ``decoder.onnx`` and ``model.pt`` (the PyTorch weights, for further
training). The evaluator runs the ONNX files in Rust with beam search; the manifest ties
the planner to the dataset it was trained on, and loading it on another dataset raises a
:class:`hearth.DatasetError`.

Dialog augmentation (:func:`augment`) rewrites the generator's dialogs the way people
vary theirs, so that the model cannot learn a fixed phrasebook: other names for objects
and verbs, indirect openings, typos, chatter, dropped or merged turns.

:func:`resolve` turns the user-facing spellings into a folder: ``"learned"`` is the
planner shipped in ``hearth/learn/weights/planner_<benchmark>``, ``"learned:DIR"`` any
folder, ``"lexicon"`` the rule-based planner (``None``).
"""

from __future__ import annotations

import json
import math
import random
import re
from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from hearth import _core
from hearth import data as hdata
from hearth._core import InvalidOptionError
from hearth.learn.checkpoint import (
    locate_module,
    module_digest,
    read_module_manifest,
    write_module_manifest,
)

#: Where the shipped planners live.
WEIGHTS = Path(__file__).parent / "weights"
#: The planner spellings the evaluator takes.
PLANNERS = ("lexicon", "learned", "learned:DIR")

SOURCE_SPECIALS = list(_core.PLANNER_SOURCE_SPECIALS)
TARGET_SPECIALS = list(_core.PLANNER_TARGET_SPECIALS)
PAD, BOS, EOS = 0, 1, 2


# --------------------------------------------------------------------------- examples


@dataclass
class Example:
    """One training or evaluation example."""

    id: str
    family: str
    dialog: list[tuple[str, str]]
    history: list[tuple[str, str]]
    future: list[tuple[str, str]]
    task: tuple[str, tuple[str, ...]] = ("", ())

    def targets(self, output: str = "subgoals") -> list[str]:
        """The target tokens for a planner of `output` "subgoals" or "task"."""
        if output == "task":
            return [f"F:{self.task[0]}", *(f"P:{p}" for p in self.task[1])]
        return [target_token(v, c) for v, c in self.future]


def _pairs(subgoals: Iterable[dict[str, str]]) -> list[tuple[str, str]]:
    return [(g["verb"], g["class"]) for g in subgoals]


def examples_of(records: Iterable[str], benchmark: str) -> list[Example]:
    """Examples from instance records (JSON lines) of ``edh`` or ``tfd``."""
    if benchmark not in ("edh", "tfd"):
        raise InvalidOptionError(f"a planner is trained for edh or tfd, not {benchmark!r}")
    out = []
    for raw in records:
        r = json.loads(raw)
        dialog = r["dialog_history"] if benchmark == "edh" else r["dialog"]
        out.append(
            Example(
                id=r["id"],
                family=r["task"]["family"],
                dialog=[(u["speaker"], u["text"]) for u in dialog],
                history=_pairs(r.get("history_subgoals", [])) if benchmark == "edh" else [],
                future=_pairs(r["future_subgoals"]),
                task=(r["task"]["family"], tuple(r["task"]["params"])),
            )
        )
    return out


def split_examples(
    split: str, benchmark: str, data: Any = None, games: set[str] | None = None
) -> list[Example]:
    """The examples of a split's EDH or TfD instances (only those of `games` if given)."""
    from hearth.learn.demos import open_split

    part = open_split(split, data)
    raws = [i.raw for i in part.instances(benchmark)]
    ex = examples_of(raws, benchmark)
    if games is not None:
        ex = [e for e in ex if e.id.split(".")[0] in games]
    return ex


# --------------------------------------------------------------------------- vocabularies


def target_token(verb: str, cls: str) -> str:
    """The planner's output token of a (verb, object class) subgoal, ``"verb:class"``."""
    return f"{verb}:{cls}"


def build_vocabularies(
    examples: Sequence[Example],
    min_count: int = 2,
    extra_words: Iterable[str] = (),
    canonical: bool = True,
    output: str = "subgoals",
) -> tuple[list[str], list[str]]:
    """(source words, target tokens) of training examples: specials first, then by falling
    count (ties alphabetical); source words seen fewer than `min_count` times are left to
    the nearest-word rule. `canonical`: object mentions read as type tokens."""
    words: Counter[str] = Counter()
    targets: Counter[str] = Counter()
    for e in examples:
        words.update(_core.planner_source_tokens(e.dialog, e.history, canonical))
        targets.update(e.targets(output))
        words.update(target_token(v, c) for v, c in e.history if v != "Navigate")
    for w in extra_words:
        words[w] += min_count
    src = [w for w, n in sorted(words.items(), key=lambda x: (-x[1], x[0])) if n >= min_count]
    src = SOURCE_SPECIALS + [w for w in src if w not in SOURCE_SPECIALS]
    tgt = TARGET_SPECIALS + [t for t, _ in sorted(targets.items(), key=lambda x: (-x[1], x[0]))]
    return src, tgt


# --------------------------------------------------------------------------- augmentation

#: Names people use for objects, beyond the generator's (TEACh type -> phrases).
OBJECT_NAMES: dict[str, list[str]] = {
    "Mug": ["mug", "coffee cup", "coffee mug", "cup"],
    "Cup": ["cup", "glass", "drinking cup"],
    "Knife": ["knife", "cutting knife", "big knife", "sharp knife", "kitchen knife"],
    "ButterKnife": ["butter knife", "small knife", "knife"],
    "Tomato": ["tomato", "tomatoe", "red fruit", "tomatoes"],
    "Apple": ["apple", "red fruit", "appel", "apples"],
    "Potato": ["potato", "spud", "potatoe", "potatoes", "tater"],
    "Lettuce": ["lettuce", "lettice", "greens", "salad leaves", "lettuces"],
    "Bread": ["bread", "loaf", "loaf of bread", "bread loaf"],
    "Egg": ["egg", "eggs"],
    "Toaster": ["toaster", "toaster thing", "toaster machine"],
    "Pan": ["pan", "frying pan", "skillet", "frypan"],
    "Pot": ["pot", "saucepan", "cooking pot", "stock pot"],
    "Plate": ["plate", "dish", "plat", "dinner plate"],
    "Bowl": ["bowl", "dish", "bowel"],
    "Microwave": ["microwave", "microwave oven", "micro wave"],
    "HousePlant": ["plant", "house plant", "flower", "potted plant", "plants"],
    "Faucet": ["faucet", "tap", "water", "the water"],
    "Sink": ["sink", "basin", "kitchen sink"],
    "CounterTop": ["counter", "countertop", "kitchen counter", "worktop"],
    "DiningTable": ["dining table", "table", "kitchen table", "dinning table"],
    "CoffeeTable": ["coffee table", "low table"],
    "SideTable": ["side table", "end table", "night stand"],
    "Sofa": ["sofa", "couch"],
    "ArmChair": ["armchair", "arm chair", "chair"],
    "CoffeeMachine": ["coffee machine", "coffee maker", "coffeemaker", "espresso machine"],
    "Fridge": ["fridge", "refrigerator", "frige", "the cold box"],
    "StoveBurner": ["stove", "burner", "hob", "stovetop"],
    "GarbageCan": ["trash can", "bin", "garbage", "trash"],
    "Cloth": ["cloth", "rag", "towel", "dish cloth"],
    "DishSponge": ["sponge", "dish sponge"],
    "RemoteControl": ["remote", "remote control", "tv remote", "clicker"],
    "WateringCan": ["watering can", "water can"],
    "Spatula": ["spatula", "flipper"],
    "Fork": ["fork", "forks"],
    "Spoon": ["spoon", "spoons"],
    "Cabinet": ["cabinet", "cupboard", "cabnet"],
    "Drawer": ["drawer", "drawers"],
}

#: Verbs people use (generator phrase -> alternatives).
VERB_PHRASES: dict[str, list[str]] = {
    "pick up": ["grab", "take", "get", "fetch", "pick up"],
    "grab": ["pick up", "take", "get", "grab"],
    "take": ["grab", "get", "take"],
    "slice": ["cut", "chop", "slice", "cut up"],
    "cut": ["slice", "chop", "cut"],
    "place": ["put", "set", "place", "leave"],
    "put": ["place", "set", "put", "pop"],
    "turn on": ["switch on", "start", "turn on"],
    "turn off": ["switch off", "stop", "turn off"],
    "rinse": ["wash", "clean", "rinse"],
    "wash": ["rinse", "clean", "wash"],
    "clean": ["wash", "rinse", "clean"],
    "cook": ["fry", "heat", "cook"],
    "toast": ["toast", "brown"],
    "fill": ["fill", "fill up"],
}

OPENINGS = [
    "could you ",
    "can you please ",
    "i need you to ",
    "please ",
    "hey, ",
    "we need to ",
    "i'd like you to ",
    "would you ",
    "ok so ",
    "first, ",
    "",
]
CHATTER = [
    "how are you?",
    "lol",
    "ok",
    "one sec",
    "thanks!",
    "good job",
    "nice",
    "hmm",
    "are you there?",
    "sorry, slow connection",
    "hello?",
    "cool",
    "great",
    "yes",
    "i think so",
    "let me look",
    "what a nice kitchen",
    "haha ok",
]


def _phrases() -> list[tuple[str, list[str]]]:
    table: dict[str, list[str]] = {}
    for forms in OBJECT_NAMES.values():
        for f in forms:
            table.setdefault(f, [])
            table[f] = sorted(set(table[f]) | set(forms))
    for k, forms in VERB_PHRASES.items():
        table.setdefault(k, [])
        table[k] = sorted(set(table[k]) | set(forms))
    return sorted(table.items(), key=lambda kv: (-len(kv[0]), kv[0]))


_PHRASES = _phrases()
_PHRASE_RE = re.compile(
    r"\b(" + "|".join(re.escape(p) for p, _ in _PHRASES) + r")\b", flags=re.IGNORECASE
)
_PHRASE_FORMS = dict(_PHRASES)


def _typo(word: str, rng: random.Random) -> str:
    if len(word) < 4 or not word.isalpha():
        return word
    k = rng.randrange(1, len(word) - 1)
    op = rng.randrange(4)
    if op == 0:
        return word[:k] + word[k + 1 :]
    if op == 1:
        return word[:k] + word[k] + word[k:]
    if op == 2:
        return word[: k - 1] + word[k] + word[k - 1] + word[k + 1 :]
    return word[:k] + rng.choice("abcdefghijklmnopqrstuvwxyz") + word[k + 1 :]


@dataclass
class Augment:
    """Probabilities of the dialog rewrites."""

    synonym: float = 0.35
    typo: float = 0.04
    opening: float = 0.3
    chatter: float = 0.3
    drop_follower: float = 0.25
    merge: float = 0.2
    no_punct: float = 0.2


def augment_text(text: str, rng: random.Random, a: Augment) -> str:
    """One utterance rewritten with the probabilities of `a`: phrases swapped for their
    synonyms, typos in words, punctuation dropped."""

    def swap(m: re.Match[str]) -> str:
        forms = _PHRASE_FORMS.get(m.group(0).lower())
        if forms and rng.random() < a.synonym:
            return rng.choice(forms)
        return m.group(0)

    text = _PHRASE_RE.sub(swap, text)
    if a.typo:
        text = " ".join(_typo(w, rng) if rng.random() < a.typo else w for w in text.split(" "))
    if rng.random() < a.no_punct:
        text = re.sub(r"[.,!?]", "", text)
    return text


def augment(dialog: Sequence[tuple[str, str]], rng: random.Random, a: Augment | None = None):
    """A rewritten dialog with the same meaning (see the module docs)."""
    a = a or Augment()
    out: list[tuple[str, str]] = []
    first_commander = True
    for speaker, text in dialog:
        if speaker == "Follower" and rng.random() < a.drop_follower:
            continue
        text = augment_text(text, rng, a)
        if speaker == "Commander" and first_commander:
            first_commander = False
            if rng.random() < a.opening:
                text = rng.choice(OPENINGS) + text[:1].lower() + text[1:]
        if out and out[-1][0] == speaker == "Commander" and rng.random() < a.merge:
            out[-1] = (speaker, out[-1][1] + " " + text)
            continue
        out.append((speaker, text))
    if len(out) > 1 and rng.random() < a.chatter:
        k = rng.randrange(0, len(out))
        out.insert(k, (rng.choice(("Commander", "Follower")), rng.choice(CHATTER)))
    return out or list(dialog)


# --------------------------------------------------------------------------- the model


@dataclass
class PlannerConfig:
    """The network's shape and limits."""

    source_vocab: int
    target_vocab: int
    d_model: int = 128
    layers: int = 2
    heads: int = 4
    ff: int = 256
    hidden: int = 128
    dropout: float = 0.1
    max_source: int = 384
    max_output: int = 300
    beam: int = 4
    canonical_objects: bool = True
    output: str = "subgoals"


def _torch():
    import torch
    from torch import nn

    return torch, nn


def build_model(cfg: PlannerConfig):
    """The planner network (a ``torch.nn.Module``) for `cfg`."""
    torch, nn = _torch()

    class Block(nn.Module):
        def __init__(self) -> None:
            super().__init__()
            d = cfg.d_model
            self.n1, self.n2 = nn.LayerNorm(d), nn.LayerNorm(d)
            self.qkv = nn.Linear(d, 3 * d)
            self.proj = nn.Linear(d, d)
            self.ff = nn.Sequential(nn.Linear(d, cfg.ff), nn.GELU(), nn.Linear(cfg.ff, d))
            self.drop = nn.Dropout(cfg.dropout)

        def forward(self, x, bias):
            b, s, d = x.shape
            h = cfg.heads
            q, k, v = self.qkv(self.n1(x)).chunk(3, dim=-1)
            q = q.reshape(b, s, h, d // h).transpose(1, 2)
            k = k.reshape(b, s, h, d // h).transpose(1, 2)
            v = v.reshape(b, s, h, d // h).transpose(1, 2)
            att = (q @ k.transpose(-1, -2)) / math.sqrt(d // h) + bias
            y = (att.softmax(-1) @ v).transpose(1, 2).reshape(b, s, d)
            x = x + self.drop(self.proj(y))
            return x + self.drop(self.ff(self.n2(x)))

    class Planner(nn.Module):
        def __init__(self) -> None:
            super().__init__()
            d = cfg.d_model
            self.cfg = cfg
            self.src_emb = nn.Embedding(cfg.source_vocab, d, padding_idx=PAD)
            self.pos = nn.Embedding(cfg.max_source, d)
            self.blocks = nn.ModuleList(Block() for _ in range(cfg.layers))
            self.norm = nn.LayerNorm(d)
            self.init_h = nn.Linear(d, cfg.hidden)
            self.tgt_emb = nn.Embedding(cfg.target_vocab, d, padding_idx=PAD)
            self.gru = nn.GRU(d, cfg.hidden, batch_first=True)
            self.query = nn.Linear(cfg.hidden, d, bias=False)
            self.out = nn.Linear(cfg.hidden + d, d)
            self.logits = nn.Linear(d, cfg.target_vocab)
            self.drop = nn.Dropout(cfg.dropout)

        def encode(self, src, mask=None):
            """src [B, S] -> memory [B, S, D], hidden [B, H]; `mask` [B, S] is True on pads."""
            s = src.shape[1]
            pos = torch.arange(s, device=src.device).unsqueeze(0)
            x = self.drop(self.src_emb(src) + self.pos(pos))
            if mask is None:
                bias = torch.zeros(1, 1, 1, s, dtype=x.dtype)
            else:
                bias = mask[:, None, None, :].to(x.dtype) * -1e9
            for blk in self.blocks:
                x = blk(x, bias)
            mem = self.norm(x)
            if mask is None:
                pooled = mem.mean(1)
            else:
                keep = (~mask).to(mem.dtype).unsqueeze(-1)
                pooled = (mem * keep).sum(1) / keep.sum(1).clamp(min=1)
            return mem, torch.tanh(self.init_h(pooled))

        def attend(self, out, mem, mask=None):
            """GRU outputs [B, T, H] over memory -> logits [B, T, V]."""
            score = self.query(out) @ mem.transpose(1, 2)  # [B, T, S]
            if mask is not None:
                score = score.masked_fill(mask[:, None, :], -1e9)
            ctx = score.softmax(-1) @ mem
            z = torch.tanh(self.out(torch.cat([out, ctx], -1)))
            return self.logits(self.drop(z))

        def forward(self, src, src_mask, tgt_in):
            mem, h0 = self.encode(src, src_mask)
            out, _ = self.gru(self.drop(self.tgt_emb(tgt_in)), h0.unsqueeze(0).contiguous())
            return self.attend(out, mem, src_mask)

        def step(self, prev, hidden, mem, mask=None):
            """prev [B], hidden [B, H] -> log-probabilities [B, V], hidden [B, H]."""
            out, h = self.gru(self.tgt_emb(prev).unsqueeze(1), hidden.unsqueeze(0).contiguous())
            logits = self.attend(out, mem, mask)[:, 0]
            return torch.nn.functional.log_softmax(logits, -1), h[0]

    return Planner()


def greedy_decode(model, src, mask, max_len: int) -> list[list[int]]:
    """Greedy outputs (token ids, no specials) for a batch, in PyTorch (validation)."""
    torch, _ = _torch()
    with torch.no_grad():
        mem, h = model.encode(src, mask)
        b = src.shape[0]
        prev = torch.full((b,), BOS, dtype=torch.long)
        done = torch.zeros(b, dtype=torch.bool)
        out: list[list[int]] = [[] for _ in range(b)]
        for _ in range(max_len):
            logp, h = model.step(prev, h, mem, mask)
            logp[:, PAD] = -1e9
            logp[:, BOS] = -1e9
            prev = logp.argmax(-1)
            for i in range(b):
                if not done[i]:
                    if int(prev[i]) == EOS:
                        done[i] = True
                    else:
                        out[i].append(int(prev[i]))
            if bool(done.all()):
                break
        return out


# --------------------------------------------------------------------------- files


def export_onnx(model, folder: Path) -> None:
    """Writes ``encoder.onnx`` and ``decoder.onnx`` (inputs and outputs as the Rust
    planner reads them)."""
    torch, nn = _torch()
    model = model.eval()

    class Enc(nn.Module):
        def __init__(self) -> None:
            super().__init__()
            self.m = model

        def forward(self, src):
            return self.m.encode(src)

    class Dec(nn.Module):
        def __init__(self) -> None:
            super().__init__()
            self.m = model

        def forward(self, prev, hidden, memory):
            return self.m.step(prev, hidden, memory)

    src = torch.ones(1, 7, dtype=torch.long)
    with torch.no_grad():
        mem, h = model.encode(src)
    kw: dict[str, Any] = {"opset_version": 17, "dynamo": False}
    folder.mkdir(parents=True, exist_ok=True)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        torch.onnx.export(
            Enc(),
            (src,),
            str(folder / "encoder.onnx.tmp"),
            input_names=["src"],
            output_names=["memory", "hidden"],
            dynamic_axes={"src": {1: "s"}, "memory": {1: "s"}},
            **kw,
        )
        prev = torch.ones(2, dtype=torch.long)
        torch.onnx.export(
            Dec(),
            (prev, h.repeat(2, 1), mem.repeat(2, 1, 1)),
            str(folder / "decoder.onnx.tmp"),
            input_names=["prev", "hidden", "memory"],
            output_names=["logp", "hidden_out"],
            dynamic_axes={
                "prev": {0: "b"},
                "hidden": {0: "b"},
                "memory": {0: "b", 1: "s"},
                "logp": {0: "b"},
                "hidden_out": {0: "b"},
            },
            **kw,
        )
    for name in ("encoder.onnx", "decoder.onnx"):
        (folder / f"{name}.tmp").replace(folder / name)


def write_planner(
    folder: str | Path,
    model,
    *,
    benchmark: str,
    source_vocab: list[str],
    target_vocab: list[str],
    dataset: dict[str, Any],
    seed: int,
    metrics: dict[str, Any],
    training: dict[str, Any],
) -> Path:
    """Writes a planner folder: the ONNX files, ``model.pt`` and ``manifest.json`` (last, so
    that a folder with a manifest is complete)."""
    torch, _ = _torch()
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    export_onnx(model, folder)
    import io

    buf = io.BytesIO()
    torch.save({k: v.detach().cpu() for k, v in model.state_dict().items()}, buf)
    hdata.atomic_write(folder / "model.pt", buf.getvalue())
    cfg = model.cfg
    write_module_manifest(
        folder,
        {
            "kind": "planner",
            "benchmark": benchmark,
            "config": asdict(cfg),
            "source_vocab": source_vocab,
            "target_vocab": target_vocab,
            "max_source": cfg.max_source,
            "max_output": cfg.max_output,
            "beam": cfg.beam,
            "canonical_objects": cfg.canonical_objects,
            "output": cfg.output,
        },
        dataset=dataset,
        seed=seed,
        metrics=metrics,
        training=training,
    )
    return folder


def read_manifest(folder: str | Path) -> dict[str, Any]:
    """A planner folder's manifest."""
    return read_module_manifest(folder, "planner", "planner")


def load_model(folder: str | Path):
    """The PyTorch network of a planner folder (for further training or inspection)."""
    torch, _ = _torch()
    m = read_manifest(folder)
    model = build_model(PlannerConfig(**m["config"]))
    model.load_state_dict(torch.load(Path(folder) / "model.pt", weights_only=True))
    return model.eval(), m


# --------------------------------------------------------------------------- runtime


def onnxruntime_library() -> Path:
    """The ONNX Runtime shared library of the installed ``onnxruntime`` wheel."""
    try:
        import onnxruntime
    except ImportError:
        raise InvalidOptionError(
            "learned JARVIS modules need ONNX Runtime: pip install 'hearth[learn]' "
            "(or pip install onnxruntime)"
        ) from None
    capi = Path(onnxruntime.__file__).parent / "capi"
    libs = sorted(capi.glob("libonnxruntime.so*")) + sorted(capi.glob("libonnxruntime*.dylib"))
    libs += sorted(capi.glob("onnxruntime.dll"))
    if not libs:
        raise InvalidOptionError(f"no ONNX Runtime library in {capi}")
    return libs[0]


def ensure_runtime() -> None:
    """Loads ONNX Runtime into the Rust core (once per process)."""
    _core.set_onnx_runtime(str(onnxruntime_library()))


def resolve(spec: str | None, benchmark: str) -> Path | None:
    """The planner folder of a spelling (``None`` for the lexicon); see the module docs. A
    ``learned:DIR`` folder that holds ``planner_edh`` / ``planner_tfd`` gives the one of
    `benchmark` (TATC uses the TfD planner: its dialog has no history)."""
    if spec is None or spec == "lexicon":
        return None
    bench = "tfd" if benchmark == "tatc" else benchmark
    if spec == "learned":
        folder = WEIGHTS / f"planner_{bench}"
    elif spec.startswith("learned:"):
        folder = Path(spec[len("learned:") :])
    else:
        raise InvalidOptionError(f"unknown planner {spec!r}: expected one of {', '.join(PLANNERS)}")
    return locate_module(folder, f"planner_{bench}", spec, "planner")


def digest(folder: Path) -> str:
    """The sha256 of a planner folder's manifest and ONNX files."""
    return module_digest(folder, ["encoder.onnx", "decoder.onnx"])


def load(spec: str, benchmark: str = "edh", data: Any = None):
    """A loaded planner (``hearth._core.PlannerCore``), checked against the dataset."""
    from hearth.learn.demos import manifest_sha256

    folder = resolve(spec, benchmark)
    if folder is None:
        raise InvalidOptionError("the lexicon planner is not a learned planner")
    return _core.PlannerCore(str(folder), manifest_sha256(data))
