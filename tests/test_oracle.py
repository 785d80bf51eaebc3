"""The commander's oracle calls on a running Sim (ProgressCheck, SelectOid, SearchObject)."""

from __future__ import annotations

import pytest

import hearth


def _types(sim: hearth.Sim) -> dict[int, str]:
    return {o["id"]: o["type"] for o in sim.state()["objects"]}


def test_progress_check_lists_subgoals_steps_and_failure_texts() -> None:
    sim = hearth.Sim(1, 0)
    p = hearth.progress_check(sim, "Coffee", [])
    assert p["description"] == hearth.task_description("Coffee", [])
    assert p["success"] is False
    assert p["subgoals"]
    steps = [s for g in p["subgoals"] for s in g["steps"]]
    assert steps and all(isinstance(s["done"], bool) for s in steps)
    types = _types(sim)
    undone = [s for s in steps if not s["done"]]
    assert undone and all(s["failure"] for s in undone)
    for s in steps:
        if s["object_id"] is not None:
            assert types[s["object_id"]] == s["object_type"]
    # Read-only: the world is unchanged by the call.
    before = sim.state_bytes()
    hearth.progress_check(sim, "Coffee", [])
    assert sim.state_bytes() == before


def test_select_oid_and_search_object_locate_the_nearest_match() -> None:
    sim = hearth.Sim(1, 0)
    types = _types(sim)
    mug = hearth.search_object(sim, "mug")
    assert types[mug["requested"]] == "Mug"
    # A hidden mug is located through its closed container.
    assert mug["object_type"] == types[mug["object_id"]]
    hidden = {o["id"]: not o["visible"] for o in sim.state()["objects"]}
    assert (mug["object_id"] != mug["requested"]) == hidden[mug["requested"]]
    again = hearth.select_oid(sim, mug["requested"])
    assert again["object_id"] == mug["object_id"] and again["pose"] == mug["pose"]
    assert set(again["pose"]) == {"cell", "heading", "pitch"}
    assert again["pose"]["heading"] in (0, 90, 180, 270)
    assert all(0 <= x <= 1 and 0 <= y <= 1 for x, y in again["hotspots"])
    # Fuzzy: a misspelt, lower-case name still finds the type.
    found = hearth.search_object(sim, "coffe machine")
    assert types[found["requested"]] == "CoffeeMachine"
    before = sim.state_bytes()
    hearth.select_oid(sim, mug["requested"])
    assert sim.state_bytes() == before


def test_oracle_errors_are_hearth_errors_naming_the_problem() -> None:
    sim = hearth.Sim(1, 0)
    with pytest.raises(hearth.OracleError, match="unknown object id 99999"):
        hearth.select_oid(sim, 99999)
    with pytest.raises(hearth.OracleError, match="unknown object id -1"):
        hearth.select_oid(sim, -1)
    with pytest.raises(LookupError, match="did you mean"):
        hearth.search_object(sim, "zzzqqq")
    with pytest.raises(hearth.InvalidTaskError, match="Water Plant"):
        hearth.progress_check(sim, "Fly", [])
