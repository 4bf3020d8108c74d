"""A Scenario's own descent is packed once and reused; the reuse changes no result."""

import gc

import numpy as np

import pfnav
from pfnav.planners.compiled import problem as packing
from pfnav.planners.compiled.descent import run_problem
from pfnav.scenarios.random import random_soccer_scenes


def _same(a, b):
    for x, y in zip(a.arguments, b.arguments):
        assert x.dtype == y.dtype and np.array_equal(x, y)


def test_a_scenario_is_packed_once_and_as_pack_scenario_packs_it():
    s = random_soccer_scenes(1, seed=11)[0]
    first = packing.scenario_problem(s)
    assert packing.scenario_problem(s) is first  # reused
    _same(first, packing.pack_scenario(s))
    moved = s.replace(goal=(0.4, 0.5))  # another Scenario: its own packing
    assert packing.scenario_problem(moved) is not first
    _same(packing.scenario_problem(moved), packing.pack_scenario(moved))


def test_a_plan_reads_the_packing_and_leaves_it_unchanged():
    s = pfnav.load_scenario("paper-2")
    a = pfnav.plan(s)
    problem = packing.scenario_problem(s)
    before = [x.copy() for x in problem.arguments]
    b = pfnav.plan(s)
    assert all(np.array_equal(x, y) for x, y in zip(before, problem.arguments))
    assert np.array_equal(a.path, b.path)
    path, *_ = run_problem(packing.pack_scenario(s))
    assert np.array_equal(path, b.path)


def test_the_entry_goes_with_its_scenario():
    s = random_soccer_scenes(1, seed=12)[0]
    packing.scenario_problem(s)
    key = id(s)
    assert key in packing._PACKED
    del s
    gc.collect()
    assert key not in packing._PACKED
