"""Planners: the descent of −∇U and the methods built on it.

``plan(scenario)`` runs the scenario's ``method`` from the registry. A method takes a
Scenario and returns a PlanResult; new ones register with ``@method(name, description)``.

Every descent goes through :func:`descend_scenario`, which runs the compiled kernel
(``planners/kernel.py``) when it covers every term of the field, else the readable
reference (``planners/descent.py``). ``plan(..., engine=...)`` picks: ``"auto"`` (the
default), ``"kernel"`` (the kernel or an error) or ``"reference"``. The engine is how a
plan is computed, not what is planned, so it is no scenario key; ``plan`` sets it for
the methods it runs (a context variable), so a method built on ``descend_scenario``
needs no engine argument of its own.
"""

from __future__ import annotations

import contextvars
import difflib
import math
from collections.abc import Callable
from contextlib import contextmanager
from dataclasses import dataclass

from pfnav.errors import ScenarioError
from pfnav.planners.descent import Descent, descend
from pfnav.planners.minima import DEFAULT_DETECTOR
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
    """A PlanResult with the path's length and clearance (measured here unless the
    descent measured them already)."""
    if descent.clearance is None:
        clearance = min_clearance(scenario.world(), descent.path)
    else:
        clearance = None if math.isinf(descent.clearance) else float(descent.clearance)
    return PlanResult(
        outcome=descent.outcome,
        path=descent.path,
        length=(path_length(descent.path) if descent.length is None
                else float(descent.length)),
        min_clearance=clearance,
        scenario=scenario.name,
        method=method_name,
        minimum=descent.minimum,
        hit=descent.hit,
        diagnostics=diagnostics,
    )


ENGINES = ("auto", "kernel", "reference")
_ENGINE: contextvars.ContextVar[str] = contextvars.ContextVar("pfnav_engine", default="auto")


def check_engine(engine: str) -> str:
    if engine not in ENGINES:
        close = difflib.get_close_matches(str(engine), ENGINES, n=1, cutoff=0.5)
        hint = f"did you mean '{close[0]}'? " if close else ""
        raise ValueError(f"unknown engine '{engine}'; {hint}allowed: {', '.join(ENGINES)}")
    return engine


def current_engine() -> str:
    """The engine ``plan`` was given ("auto" outside a plan)."""
    return _ENGINE.get()


@contextmanager
def using_engine(engine: str):
    """Run the enclosed plans with ``engine`` (what ``plan(..., engine=...)`` does)."""
    token = _ENGINE.set(check_engine(engine))
    try:
        yield
    finally:
        _ENGINE.reset(token)


def descend_scenario(scenario: Scenario, goal=None, start=None, *, field=None,
                     engine: str | None = None) -> Descent:
    """The paper's descent from ``start`` to ``goal`` (the scenario's by default) on
    ``field`` (by default the scenario's own, ``scenario.potential(goal)``), in the
    scenario's world.

    ``engine`` (default: the one ``plan`` was given, else ``"auto"``) picks the compiled
    kernel or the reference; with ``"auto"`` a field the kernel does not cover (a term
    of another type) runs on the reference.
    """
    engine = check_engine(_ENGINE.get() if engine is None else engine)
    start = scenario.start if start is None else start
    goal = scenario.goal if goal is None else goal
    if engine != "reference":
        kernel = _kernel()

        if field is None:
            problem = kernel.pack_scenario(scenario, goal, start)
        else:
            problem = kernel.pack_field(
                field, start, goal, delta=scenario.params.delta,
                tolerance=scenario.tolerance, max_steps=scenario.max_steps,
                world=scenario.world(), detector=DEFAULT_DETECTOR)
        if problem is not None:
            return kernel_descent(problem)
        if engine == "kernel":
            names = ", ".join(type(t).__name__ for t in field.terms())
            raise ValueError(f"engine 'kernel' cannot run this field ({names}); "
                             "it covers Attractive, Repulsive and Walls terms")
    return descend(
        scenario.potential(goal) if field is None else field,
        start,
        goal,
        delta=scenario.params.delta,
        tolerance=scenario.tolerance,
        max_steps=scenario.max_steps,
        world=scenario.world(),
    )


_OUTCOMES = (Outcome.REACHED, Outcome.LOCAL_MINIMUM, Outcome.COLLISION, Outcome.STEP_LIMIT)


_KERNEL = []


def _kernel():
    """The kernel module, imported on first use (it imports numba)."""
    if not _KERNEL:
        from pfnav.planners import kernel

        _KERNEL.append(kernel)
    return _KERNEL[0]


def kernel_descent(problem) -> Descent:
    """Run a packed problem on the compiled kernel, as a Descent."""
    path, code, minimum, hit, clearance, length = _kernel().run_problem(problem)
    return Descent(path, _OUTCOMES[code], minimum, hit, length, clearance)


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


def plan(scenario, *, engine: str = "auto", **overrides) -> PlanResult:
    """Plan a scenario (a Scenario, built-in name, path or mapping) with its method.

    Keyword overrides change scenario keys for this plan: ``plan("paper-1", d0=0.2)``,
    ``plan("paper-3", method="navfn")``. ``engine`` is ``"auto"``, ``"kernel"`` or
    ``"reference"`` (see the module's docstring). Not reaching the goal is an outcome,
    never an exception; bad input raises ScenarioError.
    """
    check_engine(engine)
    scenario = with_overrides(load_scenario(scenario), overrides)
    chosen = METHODS.get(scenario.method)
    if chosen is None:
        close = difflib.get_close_matches(scenario.method, list(METHODS), n=1, cutoff=0.5)
        hint = f"did you mean '{close[0]}'? " if close else ""
        raise ScenarioError(f"unknown method '{scenario.method}'; {hint}allowed: "
                            f"{', '.join(METHODS)}", source=scenario.source, key="method")
    token = _ENGINE.set(engine)  # what using_engine does, without its generator
    try:
        return chosen.run(scenario)
    finally:
        _ENGINE.reset(token)


def plan_many(scenarios, *, engine: str = "auto") -> list[PlanResult]:
    """Plan every scenario; the results are those of ``plan`` one by one, in order.

    Scenarios of the paper's method run on the compiled kernel in parallel on every
    core (``engine="reference"`` turns that off); the others are planned one by one.
    """
    from pfnav.planners.batch import plan_many as run

    return run(scenarios, engine=check_engine(engine))


# The methods register themselves on import; they import ``method`` and
# ``descend_scenario`` from this module, so these imports come last.
from pfnav.planners import escape, navfn, subgoals  # noqa: E402,F401

__all__ = ["ENGINES", "METHODS", "Method", "Outcome", "PlanResult", "descend",
           "descend_scenario", "method", "plan", "plan_many", "result_from", "using_engine"]
