"""Planners: the descent of −∇U and the methods built on it.

``plan(scenario)`` runs the scenario's ``method`` from the registry. A method takes a
Scenario and returns a PlanResult; new ones register with ``@method(name, description)``.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable
from dataclasses import dataclass

from pfnav.errors import ScenarioError
from pfnav.planners.descent import Descent, descend
from pfnav.planners.result import Outcome, PlanResult, min_clearance, path_length
from pfnav.scenarios import Scenario, load_scenario
from pfnav.scenarios.schema import ParamsModel, ScenarioModel, validate


@dataclass(frozen=True)
class Method:
    name: str
    description: str
    run: Callable[[Scenario], PlanResult]


METHODS: dict[str, Method] = {}


def method(name: str, description: str):
    """Register a planning method under ``name``."""

    def register(run: Callable[[Scenario], PlanResult]):
        METHODS[name] = Method(name, description, run)
        return run

    return register


def result_from(scenario: Scenario, descent: Descent, method_name: str, **diagnostics) -> PlanResult:
    """A PlanResult with the path's length and clearance measured."""
    return PlanResult(
        outcome=descent.outcome,
        path=descent.path,
        length=path_length(descent.path),
        min_clearance=min_clearance(scenario.world(), descent.path),
        scenario=scenario.name,
        method=method_name,
        minimum=descent.minimum,
        hit=descent.hit,
        diagnostics=diagnostics,
    )


def descend_scenario(scenario: Scenario, goal=None, start=None) -> Descent:
    """The paper's descent on a scenario's own field, from its start to its goal."""
    return descend(
        scenario.potential(goal),
        scenario.start if start is None else start,
        scenario.goal if goal is None else goal,
        delta=scenario.params.delta,
        tolerance=scenario.tolerance,
        max_steps=scenario.max_steps,
        world=scenario.world(),
    )


@method("paper", "the paper's method as it is: normalised steepest descent on U_at + U_rep")
def plan_paper(scenario: Scenario) -> PlanResult:
    return result_from(scenario, descend_scenario(scenario), "paper")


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
            close = difflib.get_close_matches(key, allowed, n=1, cutoff=0.5)
            hint = f"did you mean '{close[0]}'? " if close else ""
            raise ScenarioError(f"unknown override; {hint}allowed: {', '.join(allowed)}",
                                source=scenario.source, key=key)
    return validate(mapping, source=scenario.source, name=scenario.name)


def plan(scenario, **overrides) -> PlanResult:
    """Plan a scenario (a Scenario, built-in name, path or mapping) with its method.

    Keyword overrides change scenario keys for this plan: ``plan("paper-1", d0=0.2)``,
    ``plan("paper-3", method="navfn")``. Not reaching the goal is an outcome, never an
    exception; bad input raises ScenarioError.
    """
    scenario = with_overrides(load_scenario(scenario), overrides)
    chosen = METHODS.get(scenario.method)
    if chosen is None:
        close = difflib.get_close_matches(scenario.method, list(METHODS), n=1, cutoff=0.5)
        hint = f"did you mean '{close[0]}'? " if close else ""
        raise ScenarioError(f"unknown method '{scenario.method}'; {hint}allowed: "
                            f"{', '.join(METHODS)}", source=scenario.source, key="method")
    return chosen.run(scenario)


# The methods register themselves on import; they import ``method`` and
# ``descend_scenario`` from this module, so these imports come last.
from pfnav.planners import escape, navfn, subgoals  # noqa: E402,F401

__all__ = ["METHODS", "Method", "Outcome", "PlanResult", "descend", "descend_scenario",
           "method", "plan", "result_from"]
