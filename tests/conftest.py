"""Shared fixtures."""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import pytest

import hearth
from hearth import data

#: One floorplan of each room type.
FLOORPLANS = (1, 201, 301, 401)


def make_sim(floorplan: int = 1, seed: int = 0) -> hearth.Sim:
    """A new Sim."""
    return hearth.Sim(floorplan, seed)


def render(sim: hearth.Sim, width: int = 300, height: int = 300) -> dict:
    """``sim.render`` at a resolution."""
    return sim.render(width, height)


@pytest.fixture
def sim() -> hearth.Sim:
    """A kitchen (floorplan 1, seed 0)."""
    return make_sim(1, 0)


#: The small shared dataset: one game per family in each validation split, a few in train.
DATASET_SIZES = {"train": 4, "valid_seen": 12, "valid_unseen": 12}


@pytest.fixture(scope="session")
def dataset(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A small generated dataset (seed 3), shared by the whole session; do not modify it."""
    root = tmp_path_factory.mktemp("data") / "ds"
    data.generate(root, sizes=DATASET_SIZES, seed=3, progress=False)
    return root


@pytest.fixture(scope="session", autouse=True)
def _default_dataset(dataset: Path) -> Iterator[None]:
    """Points ``HEARTH_DATA`` (the default dataset of the benchmark envs and
    ``hearth.data.load``) at the small dataset, so no test writes to the user's cache."""
    old = os.environ.get("HEARTH_DATA")
    os.environ["HEARTH_DATA"] = str(dataset)
    yield
    if old is None:
        os.environ.pop("HEARTH_DATA", None)
    else:
        os.environ["HEARTH_DATA"] = old
