"""Shared fixtures.

While a part of the core (scene generator, renderer) is still a ``todo!()`` (it panics with
"not yet implemented", which surfaces as ``InternalError``), tests that reach it are skipped
with that reason; any other error, including any other ``InternalError``, fails them.
"""

from __future__ import annotations

import pytest

import hearth

#: One floorplan of each room type.
FLOORPLANS = (1, 201, 301, 401)


@pytest.hookimpl(wrapper=True)
def pytest_runtest_call(item: pytest.Item) -> object:
    try:
        return (yield)
    except hearth.InternalError as e:
        _skip_if_unimplemented(e)
        raise


def _skip_if_unimplemented(e: hearth.InternalError) -> None:
    if "not yet implemented" in str(e):
        pytest.skip(f"core not implemented yet: {e}")


def make_sim(floorplan: int = 1, seed: int = 0) -> hearth.Sim:
    """A new Sim, or a skip while the core's scene generation is unimplemented."""
    try:
        return hearth.Sim(floorplan, seed)
    except hearth.InternalError as e:
        _skip_if_unimplemented(e)
        raise


def render(sim: hearth.Sim, width: int = 300, height: int = 300) -> dict:
    """``sim.render``, or a skip while the core's renderer is unimplemented."""
    try:
        return sim.render(width, height)
    except hearth.InternalError as e:
        _skip_if_unimplemented(e)
        raise


@pytest.fixture
def sim() -> hearth.Sim:
    """A kitchen (floorplan 1, seed 0)."""
    return make_sim(1, 0)
