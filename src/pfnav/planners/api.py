"""The planning API: ``plan`` and ``plan_many``.

``plan(scenario)`` runs the scenario's ``method`` from the registry on the engine asked
(``planners/engine.py``). Not reaching the goal is an outcome, never an exception; bad
input raises ScenarioError.
"""

from __future__ import annotations

from collections.abc import Iterable

from pfnav.errors import ScenarioError, suggest

# isort: off
# The built-in methods register themselves when their modules load, in this order:
# "paper" heads `pfnav methods`.
from pfnav.planners import steepest
from pfnav.planners import escape, navfn, subgoals  # noqa: F401
# isort: on
from pfnav.planners.batch import paper_descents
from pfnav.planners.engine import check_engine, reset_engine, set_engine
from pfnav.planners.registry import METHODS, lookup
from pfnav.planners.result import PlanResult
from pfnav.scenarios.io import load_scenario
from pfnav.scenarios.model import Scenario
from pfnav.scenarios.schema import ParamsModel, ScenarioModel, validate

PARAM_KEYS = tuple(ParamsModel.model_fields)
TOP_KEYS = tuple(k for k in ScenarioModel.model_fields if k != "params")


def with_overrides(scenario: Scenario, overrides: dict) -> Scenario:
    """The scenario with some keys changed (``d0=0.2`` goes into params), checked again."""
    if not overrides:
        return scenario
    mapping = scenario.to_mapping()
    for key, value in overrides.items():
        if key in PARAM_KEYS:
            mapping["params"][key] = value
        elif key in TOP_KEYS:
            mapping[key] = value
        else:
            allowed = PARAM_KEYS + TOP_KEYS
            raise ScenarioError(f"unknown override; {suggest(key, allowed)}allowed: "
                                f"{', '.join(allowed)}", source=scenario.source, key=key)
    return validate(mapping, source=scenario.source, name=scenario.name)


def plan(scenario, *, engine: str = "auto", **overrides) -> PlanResult:
    """Plan a scenario (a Scenario, built-in name, path or mapping) with its method.

    Keyword overrides change scenario keys for this plan: ``plan("paper-1", d0=0.2)``,
    ``plan("paper-3", method="navfn")``. ``engine`` is ``"auto"``, ``"kernel"`` or
    ``"reference"`` (see ``planners/engine.py``). Not reaching the goal is an outcome,
    never an exception; bad input raises ScenarioError.
    """
    token = set_engine(check_engine(engine))
    try:
        scenario = with_overrides(load_scenario(scenario), overrides)
        return lookup(scenario.method, source=scenario.source).run(scenario)
    finally:
        reset_engine(token)


def plan_many(scenarios: Iterable, *, engine: str = "auto") -> list[PlanResult]:
    """Plan every scenario; the results are those of ``plan`` one by one, in order.

    Scenarios of the paper's method run on the compiled kernel in parallel on every
    core (``engine="reference"`` turns that off); the others are planned one by one.
    """
    check_engine(engine)
    loaded = [load_scenario(s) for s in scenarios]
    results: list[PlanResult | None] = [None] * len(loaded)
    paper = METHODS.get("paper")
    batch = [k for k, s in enumerate(loaded)
             if engine != "reference" and s.method == "paper" and s.barrier == "paper"
             and paper is not None and paper.run is steepest.plan_paper]
    if batch:
        for k, d in zip(batch, paper_descents([loaded[k] for k in batch])):
            results[k] = steepest.paper_result(loaded[k], d)
    return [r if r is not None else plan(s, engine=engine) for r, s in zip(results, loaded)]
