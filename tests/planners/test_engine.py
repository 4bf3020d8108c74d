"""The engine switch: "reference" never touches compiled code, "kernel" and "auto" do."""

import numpy as np
import pytest

import pfnav
from pfnav.planners import batch, engine
from pfnav.planners.compiled import descent, geometry, gridfield, problem, visibility
from pfnav.planners.registry import METHODS, Method

#: Every compiled entry point the planners reach through the engine module.
TWINS = [
    (problem, "pack_scenario"), (problem, "pack_field"), (problem, "pack_scenarios"),
    (descent, "descend_problem"), (geometry, "pose_gaps"),
    (geometry, "grid_body_distances"), (gridfield, "descend_grid"), (visibility, "visible"),
]


class CompiledCodeReached(Exception):
    pass


@pytest.fixture
def no_compiled_code(monkeypatch):
    """Every compiled twin made to raise when called."""

    def refuse(*args, **kwargs):
        raise CompiledCodeReached

    for module, name in TWINS:
        monkeypatch.setattr(module, name, refuse)


@pytest.mark.parametrize("method", list(METHODS))
def test_reference_never_reaches_compiled_code(no_compiled_code, method):
    s = pfnav.load_scenario("paper-3")
    r = pfnav.plan(s, method=method, engine="reference")
    assert r.method == method and r.steps > 0
    # paper-3 is the paper's trap, and every other method gets out of it.
    assert r.reached is (method != "paper")


def test_plan_many_on_the_reference_never_reaches_compiled_code(no_compiled_code, monkeypatch):
    monkeypatch.setattr(batch, "PARALLEL_FROM", 1)  # the parallel path, were it taken
    scenes = [pfnav.load_scenario(f"paper-{i}") for i in (3, 2)]
    outcomes = [r.outcome.value for r in pfnav.plan_many(scenes, engine="reference")]
    assert outcomes == ["local_minimum", "reached"]
    with pytest.raises(CompiledCodeReached):
        pfnav.plan_many(scenes)


@pytest.mark.parametrize("chosen", ["auto", "kernel"])
@pytest.mark.parametrize("method", list(METHODS))
def test_auto_and_kernel_do_reach_compiled_code(no_compiled_code, method, chosen):
    # The switch is real: the same plans under the other engines call the twins.
    with pytest.raises(CompiledCodeReached):
        pfnav.plan("paper-3", method=method, engine=chosen)


def test_the_engine_plan_was_given_is_the_one_a_method_sees(monkeypatch):
    seen = []

    def record(scenario):
        seen.append(engine.current_engine())
        return METHODS["paper"].run(scenario)

    monkeypatch.setitem(METHODS, "recorder", Method("recorder", "records", record))
    for chosen in ("reference", "kernel", "auto"):
        pfnav.plan("paper-1", method="recorder", engine=chosen)
    assert seen == ["reference", "kernel", "auto"]
    assert engine.current_engine() == "auto"


def test_using_engine_sets_and_restores():
    assert engine.current_engine() == "auto"
    with engine.using_engine("reference"):
        assert engine.current_engine() == "reference"
        with engine.using_engine("kernel"):
            assert engine.current_engine() == "kernel"
        assert engine.current_engine() == "reference"
    assert engine.current_engine() == "auto"


def test_twin_picks_by_engine():
    assert engine.twin(np.hypot, "geometry:pose_gaps") is geometry.pose_gaps
    with engine.using_engine("reference"):
        assert engine.twin(np.hypot, "geometry:pose_gaps") is np.hypot


@pytest.mark.parametrize("call", [
    lambda: pfnav.plan("paper-1", engine="fast"),
    lambda: pfnav.plan_many(["paper-1"], engine="refrence"),
    lambda: engine.using_engine("KERNEL").__enter__(),
])
def test_an_unknown_engine_is_refused_with_the_allowed(call):
    with pytest.raises(pfnav.ScenarioError, match="unknown engine .*allowed: auto, kernel, "
                                                  "reference") as info:
        call()
    assert info.value.key == "engine"


def test_a_misspelt_engine_gets_a_suggestion():
    with pytest.raises(pfnav.ScenarioError, match="did you mean 'reference'"):
        pfnav.plan("paper-1", engine="refrence")
