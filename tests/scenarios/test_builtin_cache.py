"""Built-in scenarios are validated once and shared; the shared one cannot be changed."""

import dataclasses

import numpy as np
import pytest

import pfnav
from pfnav.scenarios import io
from pfnav.scenarios.builtin import BUILTINS
from pfnav.scenarios.schema import validate


def _same_plan(a, b):
    assert a.outcome is b.outcome and a.steps == b.steps
    assert np.array_equal(a.path, b.path)
    assert (a.length, a.min_clearance, a.minimum, a.hit) == \
        (b.length, b.min_clearance, b.minimum, b.hit)


@pytest.mark.parametrize("name", list(BUILTINS))
def test_a_builtin_is_validated_once_and_is_what_a_fresh_validation_gives(name, monkeypatch):
    fresh = validate(dict(BUILTINS[name]), source=name)
    io._BUILTIN_CACHE.pop(name, None)
    calls = []
    real = io.validate
    monkeypatch.setattr(io, "validate", lambda *a, **k: calls.append(a) or real(*a, **k))
    first = pfnav.load_scenario(name)
    second = pfnav.load_scenario(name)
    assert len(calls) == 1  # the second load validated nothing
    assert second is first and first == fresh
    _same_plan(pfnav.plan(name), pfnav.plan(fresh))


def test_the_shared_builtin_cannot_be_changed_through_the_public_api():
    before = pfnav.plan("paper-1")
    s = pfnav.load_scenario("paper-1")
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.goal = (0.5, 0.5)  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.params.d0 = 0.3  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.obstacles[0].center = (0.7, 0.2)  # type: ignore[misc]
    with pytest.raises(TypeError):
        s.obstacles[0] = s.obstacles[1]  # type: ignore[index]
    # What a plan or a replace hands back is the caller's own: changing it, or planning
    # with overrides, leaves the shared scenario as it was.
    before.path[:] = 0.0
    before.diagnostics["x"] = 1
    s.replace(goal=(0.5, 0.5))
    pfnav.plan("paper-1", d0=0.2)
    s.to_mapping()["goal"][0] = 0.5
    assert pfnav.load_scenario("paper-1") == validate(dict(BUILTINS["paper-1"]),
                                                      source="paper-1")
    _same_plan(pfnav.plan("paper-1"), pfnav.plan(validate(dict(BUILTINS["paper-1"]),
                                                          source="paper-1")))


def test_a_change_to_builtins_itself_is_validated_again(monkeypatch):
    pfnav.load_scenario("paper-1")
    raw = dict(BUILTINS["paper-1"], goal=[0.2, 1.1])
    monkeypatch.setitem(BUILTINS, "paper-1", raw)
    assert pfnav.load_scenario("paper-1").goal == (0.2, 1.1)
    raw["goal"][0] = 0.3  # changed in place: seen too
    assert pfnav.load_scenario("paper-1").goal == (0.3, 1.1)
    monkeypatch.undo()
    assert pfnav.load_scenario("paper-1").goal == (0.1, 1.2)
