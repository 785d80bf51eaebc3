"""Observation arrays: shapes, dtypes, freshness, and the symbolic state view."""

from __future__ import annotations

import numpy as np
import pytest

import hearth

from .conftest import render


@pytest.mark.parametrize("width,height", [(300, 300), (128, 128), (64, 48), (1, 1)])
def test_shapes_and_dtypes(sim: hearth.Sim, width: int, height: int) -> None:
    frame = render(sim, width, height)
    assert set(frame) == {"rgb", "depth", "instance"}
    assert frame["rgb"].shape == (height, width, 3) and frame["rgb"].dtype == np.uint8
    assert frame["depth"].shape == (height, width) and frame["depth"].dtype == np.float32
    assert frame["instance"].shape == (height, width) and frame["instance"].dtype == np.uint32
    for a in frame.values():
        assert a.flags.c_contiguous and a.flags.writeable


def test_default_resolution_is_300(sim: hearth.Sim) -> None:
    try:
        frame = sim.render()
    except hearth.InternalError:
        raise
    assert frame["rgb"].shape == (300, 300, 3)
    assert sim.render(96)["depth"].shape == (96, 96)
    assert sim.render(96, 64)["instance"].shape == (64, 96)


def test_renders_are_fresh_arrays(sim: hearth.Sim) -> None:
    a, b = render(sim), render(sim)
    for key in a:
        assert not np.shares_memory(a[key], b[key]), key
        assert np.array_equal(a[key], b[key]), key
    expected = b["rgb"].copy()
    a["rgb"][:] = 7
    a["instance"][:] = 12345
    c = render(sim)
    assert np.array_equal(c["rgb"], expected)
    assert not np.any(c["instance"] == 12345)


def test_instance_ids_name_objects(sim: hearth.Sim) -> None:
    frame = render(sim)
    objects = sim.state()["objects"]
    ids = np.unique(frame["instance"])
    assert ids.size > 1, "an egocentric view shows at least a floor or a wall and one object"
    for v in ids[ids > 0]:
        obj = objects[int(v) - 1]
        assert obj["alive"] and obj["visible"]
    depth = frame["depth"]
    hit = frame["instance"] > 0
    assert np.all(depth[hit] > 0) and np.all(np.isfinite(depth[hit]))


def test_state_view(sim: hearth.Sim) -> None:
    s = sim.state()
    assert s["floorplan"] == 1 and s["seed"] == 0 and s["steps"] == 0 and not s["done"]
    assert s["room"]["type"] == "kitchen"
    assert s["room"]["width"] > 0 and s["room"]["depth"] > 0
    agent = s["agent"]
    assert agent["heading"] in (0, 90, 180, 270)
    assert agent["held"] is None
    assert agent["x"] == pytest.approx(agent["gx"] * 0.25)
    assert 0 < agent["x"] < s["room"]["width"] and 0 < agent["z"] < s["room"]["depth"]
    types = {t["name"] for t in hearth.object_types()}
    keys = {
        "id", "type", "type_id", "position", "size", "yaw", "parent", "link", "alive",
        "visible", "picked_up", "open", "on", "cooked", "boiled", "dirty", "liquid",
        "used_up", "broken",
    }  # fmt: skip
    assert s["objects"], "a kitchen has objects"
    for i, o in enumerate(s["objects"]):
        assert set(o) == keys
        assert o["id"] == i and o["type"] in types
        assert len(o["position"]) == 3 and len(o["size"]) == 3
        assert o["parent"] is None or 0 <= o["parent"] < len(s["objects"])
        assert o["liquid"] in (None, "Water", "Coffee", "Wine")
        assert not o["picked_up"]
    assert any(o["type"] == "Fridge" for o in s["objects"])


def test_top_down_map(sim: hearth.Sim) -> None:
    room = sim.state()["room"]
    img = sim.top_down(40.0)
    assert img.dtype == np.uint8 and img.ndim == 3 and img.shape[2] == 3
    assert abs(img.shape[1] - room["width"] * 40) <= 2
    assert abs(img.shape[0] - room["depth"] * 40) <= 2
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 3
    assert not np.shares_memory(img, sim.top_down(40.0))
    small = sim.top_down(10.0)
    assert small.shape[0] < img.shape[0]


def test_visible_objects_match_the_instance_buffer(sim: hearth.Sim) -> None:
    inst = render(sim, hearth.TARGET_RES, hearth.TARGET_RES)["instance"]
    ids, counts = np.unique(inst[inst > 0], return_counts=True)
    expected = [(int(i) - 1, int(n)) for i, n in zip(ids, counts, strict=True)]
    assert sim.visible_objects() == expected
