"""Shared fixtures."""

from __future__ import annotations

import pytest

import hearth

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
