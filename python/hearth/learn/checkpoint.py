"""Checkpoints: one file (``torch.save`` of a dict) with the weights and a manifest.

The manifest says what the weights are and what they were trained on:

- ``model``: the model kind (e.g. "et") and its config (enough to rebuild it);
- ``vocabularies``: the dialog vocabulary (token strings in id order) and any other;
- ``dataset``: the dataset version, the sha256 of its ``manifest.json``, the benchmark,
  the training split and, for few-shot training, the game ids it saw;
- ``seed``, ``torch_version``, ``hearth_version``, ``metrics`` (validation numbers) and
  anything else the trainer adds under ``extra``.

A checkpoint is written atomically (a temporary file in the same folder, then
``os.replace``), so a crash never leaves half a file under the name. The weights carry a
sha256, checked on load. :func:`load_checkpoint` raises :class:`CheckpointError` (a
:class:`hearth.DatasetError`) for a file that is missing, damaged, truncated or not a
hearth checkpoint, and for weights trained on another dataset than the one in use.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hearth import _core
from hearth import data as hdata
from hearth._core import DatasetError, InvalidOptionError

#: The ``format`` of a hearth checkpoint file, and its layout version.
FORMAT = "hearth-checkpoint"
FORMAT_VERSION = 1


class CheckpointError(DatasetError):
    """A checkpoint file that cannot be used: damaged, not a checkpoint, or trained on
    another dataset (a :class:`hearth.DatasetError`)."""


@dataclass
class Checkpoint:
    """A loaded checkpoint: the manifest and the weights (a state dict of tensors)."""

    path: Path | None
    manifest: dict[str, Any]
    state_dict: dict[str, Any] = field(repr=False)

    @property
    def model_config(self) -> dict[str, Any]:
        """The model's config."""
        return dict(self.manifest["model"]["config"])

    @property
    def kind(self) -> str:
        """The model kind ("et", ...)."""
        return str(self.manifest["model"]["kind"])

    @property
    def metrics(self) -> dict[str, Any]:
        """Validation metrics recorded at training time."""
        return dict(self.manifest.get("metrics") or {})

    def vocabulary(self, name: str = "dialog") -> Any:
        """A saved vocabulary as a :class:`~hearth.learn.vocab.Vocabulary`."""
        from hearth.learn.vocab import Vocabulary

        vocabs = self.manifest["vocabularies"]
        if name not in vocabs:
            raise CheckpointError(
                f"{self.path}: no {name!r} vocabulary (it has {', '.join(sorted(vocabs))})"
            )
        return Vocabulary.from_dict(vocabs[name])


def _state_digest(state_dict: Mapping[str, Any]) -> str:
    h = hashlib.sha256()
    for name in sorted(state_dict):
        t = state_dict[name].detach().cpu().contiguous()
        h.update(name.encode())
        h.update(str(t.dtype).encode())
        h.update(str(tuple(t.shape)).encode())
        h.update(t.numpy().tobytes())
    return h.hexdigest()


def dataset_info(
    data: Any = None,
    *,
    benchmark: str | None = None,
    split: str = "train",
    game_ids: list[str] | None = None,
    instances: int | None = None,
) -> dict[str, Any]:
    """The ``dataset`` entry of a manifest for training on `data` (see
    :func:`hearth.learn.demos.open_split`)."""
    from hearth.learn.demos import manifest_sha256

    return {
        "version": hdata.DATASET_VERSION,
        "manifest_sha256": manifest_sha256(data),
        "benchmark": benchmark,
        "split": split,
        "fewshot_game_ids": game_ids,
        "instances": instances,
    }


def save_checkpoint(
    path: str | os.PathLike[str],
    state_dict: Mapping[str, Any],
    *,
    kind: str,
    config: Mapping[str, Any],
    vocabularies: Mapping[str, Any],
    dataset: Mapping[str, Any],
    seed: int,
    metrics: Mapping[str, Any] | None = None,
    extra: Mapping[str, Any] | None = None,
) -> Path:
    """Writes a checkpoint atomically; returns its path.

    Args:
        path: the file to write (its folder is created).
        state_dict: the model's weights (tensors).
        kind: the model kind ("et").
        config: the model's config (plain JSON-like values).
        vocabularies: name -> :class:`~hearth.learn.vocab.Vocabulary` (or its dict form).
        dataset: what it was trained on (see :func:`dataset_info`).
        seed: the training seed.
        metrics: validation metrics.
        extra: anything else worth keeping (plain values).
    """
    import torch

    state = {k: v.detach().cpu().clone() for k, v in state_dict.items()}
    vocabs = {
        name: (v.to_dict() if hasattr(v, "to_dict") else dict(v))
        for name, v in vocabularies.items()
    }
    manifest = {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "model": {"kind": str(kind), "config": dict(config)},
        "vocabularies": vocabs,
        "dataset": dict(dataset),
        "seed": int(seed),
        "torch_version": str(torch.__version__),
        "hearth_version": _core.__version__,
        "metrics": dict(metrics or {}),
        "extra": dict(extra or {}),
        "weights_sha256": _state_digest(state),
    }
    try:  # plain JSON values only: what a weights-only load accepts
        manifest = json.loads(json.dumps(manifest))
    except (TypeError, ValueError) as e:
        raise InvalidOptionError(f"checkpoint manifest values must be plain JSON ({e})") from None
    buf = io.BytesIO()
    torch.save({"manifest": manifest, "state_dict": state}, buf)
    return hdata.atomic_write(path, buf.getvalue())


def load_checkpoint(
    path: str | os.PathLike[str], data: Any = None, *, check_dataset: bool = True
) -> Checkpoint:
    """Reads and checks a checkpoint.

    Args:
        path: the file.
        data: the dataset in use (a folder, :class:`hearth.data.Dataset`,
            :class:`hearth.data.SplitData` or ``None`` for the default one): its manifest
            must be the one the weights were trained on.
        check_dataset: compare the dataset (turn off to load weights for a dataset they
            were not trained on, e.g. to inspect them).

    Raises:
        CheckpointError: the file is missing, unreadable, damaged or not a checkpoint, or
            (with `check_dataset`) it was trained on another dataset; the message names
            the file and the mismatch.
    """
    import torch

    file = Path(path)
    try:
        raw = file.read_bytes()
    except FileNotFoundError:
        raise CheckpointError(f"{file}: no such checkpoint file") from None
    except OSError as e:
        raise CheckpointError(f"{file}: cannot be read ({e})") from None
    try:
        obj = torch.load(io.BytesIO(raw), map_location="cpu", weights_only=True)
    except Exception as e:  # torch raises many kinds for a damaged file
        raise CheckpointError(
            f"{file}: not a readable checkpoint (damaged, truncated or another format: "
            f"{type(e).__name__}: {str(e).splitlines()[0] if str(e) else ''})"
        ) from None
    if not isinstance(obj, dict) or not isinstance(obj.get("manifest"), dict):
        raise CheckpointError(f"{file}: not a hearth checkpoint (no manifest)")
    manifest, state = obj["manifest"], obj.get("state_dict")
    if manifest.get("format") != FORMAT:
        raise CheckpointError(
            f"{file}: not a hearth checkpoint (format {manifest.get('format')!r})"
        )
    if manifest.get("format_version") != FORMAT_VERSION:
        raise CheckpointError(
            f"{file}: checkpoint layout {manifest.get('format_version')!r}, this hearth reads "
            f"{FORMAT_VERSION}"
        )
    for key in ("model", "vocabularies", "dataset", "weights_sha256"):
        if key not in manifest:
            raise CheckpointError(f"{file}: the checkpoint manifest has no {key!r}")
    if not isinstance(state, dict) or not all(torch.is_tensor(v) for v in state.values()):
        raise CheckpointError(f"{file}: the checkpoint holds no weights")
    digest = _state_digest(state)
    if digest != manifest["weights_sha256"]:
        raise CheckpointError(
            f"{file}: damaged: the weights' sha256 is {digest[:16]}..., the manifest says "
            f"{str(manifest['weights_sha256'])[:16]}..."
        )
    if check_dataset:
        check_dataset_matches(manifest, data, file)
    return Checkpoint(file, manifest, state)


def check_dataset_matches(manifest: Mapping[str, Any], data: Any, file: Path | None) -> None:
    """Raises :class:`CheckpointError` unless `data` is the dataset `manifest` was
    trained on."""
    from hearth.learn.demos import dataset_root, manifest_sha256

    want = manifest["dataset"]
    root = dataset_root(data)
    try:
        have = manifest_sha256(root)
    except DatasetError as e:
        raise CheckpointError(
            f"{file}: cannot check the dataset it was trained on ({e}); pass data=... or "
            f"check_dataset=False"
        ) from None
    if have != want.get("manifest_sha256"):
        version = want.get("version")
        what = (
            f"dataset version {version}, this hearth reads {hdata.DATASET_VERSION}"
            if version != hdata.DATASET_VERSION
            else f"dataset {version}"
        )
        raise CheckpointError(
            f"{file}: trained on {what} with manifest sha256 "
            f"{str(want.get('manifest_sha256'))[:16]}..., but the dataset at {root} has "
            f"manifest sha256 {have[:16]}...: use that dataset, retrain, or pass "
            f"check_dataset=False"
        )


__all__ = [
    "FORMAT",
    "FORMAT_VERSION",
    "Checkpoint",
    "CheckpointError",
    "check_dataset_matches",
    "dataset_info",
    "load_checkpoint",
    "save_checkpoint",
]


def write_module_manifest(
    folder: Path,
    fields: Mapping[str, Any],
    *,
    dataset: Mapping[str, Any],
    seed: int,
    metrics: Mapping[str, Any],
    training: Mapping[str, Any],
) -> Path:
    """Writes a learned JARVIS module's ``manifest.json`` (atomically, after its weights):
    `fields` (``kind`` first), then the dataset it was trained on, seed, metrics, training
    record and library versions."""
    import torch

    manifest = {
        **fields,
        "dataset_sha256": dataset["manifest_sha256"],
        "dataset": dict(dataset),
        "seed": seed,
        "metrics": dict(metrics),
        "training": dict(training),
        "torch_version": str(torch.__version__),
        "hearth_version": _core.__version__,
    }
    path = Path(folder) / "manifest.json"
    hdata.atomic_write(path, json.dumps(manifest, indent=1).encode())
    return path


def read_module_manifest(folder: str | Path, kind: str, what: str) -> dict[str, Any]:
    """A learned JARVIS module's manifest; an ``InvalidOptionError`` naming `what` when the
    folder has none or holds another kind of model."""
    path = Path(folder) / "manifest.json"
    try:
        m = json.loads(path.read_text())
    except FileNotFoundError:
        raise InvalidOptionError(f"{folder}: not a {what} folder (no manifest.json)") from None
    if m.get("kind") != kind:
        raise InvalidOptionError(f"{folder} holds a {m.get('kind')!r} model, not a {what}")
    return m


def locate_module(folder: Path, sub: str, spec: str, what: str) -> Path:
    """The module folder a spelling names: `folder` itself, or its subfolder `sub` when
    `folder` holds modules rather than being one (the output folder of a training run);
    an ``InvalidOptionError`` when neither has a manifest. Loads ONNX Runtime, which
    every learned module needs."""
    folder = Path(folder).expanduser()
    if not (folder / "manifest.json").exists() and (folder / sub).is_dir():
        folder = folder / sub
    if not (folder / "manifest.json").exists():
        raise InvalidOptionError(f"{spec!r}: {folder} is not a {what} folder")
    from hearth.learn.planner import ensure_runtime

    ensure_runtime()
    return folder


def module_digest(folder: Path, files: Sequence[str]) -> str:
    """The sha256 of a module folder's manifest and its ONNX `files` (what a run records,
    so that its numbers name the exact weights)."""
    h = hashlib.sha256((folder / "manifest.json").read_bytes())
    for name in files:
        h.update((folder / name).read_bytes())
    return h.hexdigest()
