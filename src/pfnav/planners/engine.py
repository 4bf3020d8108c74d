"""How a plan is computed: the compiled kernel or the readable reference.

The engine is how a plan is computed, not what is planned, so it is no scenario key.
``plan(..., engine=...)`` sets it for the methods it runs (a context variable), so a
method built on :func:`descend_scenario` or :func:`twin` needs no engine argument:

* ``"auto"`` (the default): the compiled twin where there is one and it covers the
  input (every term of the field), else the reference;
* ``"kernel"``: the compiled twin, or an error where it cannot run the input;
* ``"reference"``: the readable NumPy code, which the compiled code is tested against.

Where a kernel is written once (the dynamic window, eq. (6)'s step, a grid field's
gradient, eq. (3)'s slope: numba-compatible Python that ``compiled/`` compiles), the
reference is that Python itself, the compiled function's ``py_func``; elsewhere the
reference and its compiled twin are two sources, and each compiled module says why.

The compiled package (``planners/compiled/``, numba) is imported here, on first use, and
nowhere else outside it: planning loads numba, listing methods or reading scenarios does
not.
"""

from __future__ import annotations

import contextvars
import importlib
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from types import ModuleType
from typing import Literal, TypeVar, cast, get_args

from pfnav.errors import ScenarioError, unknown
from pfnav.planners.descent import descend
from pfnav.planners.result import Descent
from pfnav.planners.step import DEFAULT_DETECTOR

Engine = Literal["auto", "kernel", "reference"]
ENGINES: tuple[str, ...] = get_args(Engine)
_ENGINE: contextvars.ContextVar[str] = contextvars.ContextVar("pfnav_engine", default="auto")

F = TypeVar("F", bound=Callable)


def check_engine(engine: object, *, key: str | None = "engine") -> Engine:
    """``engine`` if it is one of ENGINES, else a one-line ScenarioError."""
    if engine not in ENGINES:
        raise unknown("engine", engine, ENGINES, key=key)
    return engine  # type: ignore[return-value]  # (a cast() would cost a call a plan)


def current_engine() -> Engine:
    """The engine ``plan`` was given ("auto" outside a plan)."""
    return cast(Engine, _ENGINE.get())


def set_engine(engine: Engine) -> contextvars.Token:
    """Make ``engine`` the current one; returns the token that :func:`reset_engine` takes
    (``using_engine`` without a generator's cost, for ``plan``'s own overhead)."""
    return _ENGINE.set(engine)


def reset_engine(token: contextvars.Token) -> None:
    """Put back the engine that was current before :func:`set_engine`."""
    _ENGINE.reset(token)


@contextmanager
def using_engine(engine: str) -> Iterator[None]:
    """Run the enclosed plans with ``engine`` (what ``plan(..., engine=...)`` does)."""
    token = _ENGINE.set(check_engine(engine))
    try:
        yield
    finally:
        _ENGINE.reset(token)


_LOADED: dict[str, ModuleType] = {}


def compiled(module: str) -> ModuleType:
    """``pfnav.planners.compiled.<module>``, imported on first use (it imports numba)."""
    found = _LOADED.get(module)
    if found is None:
        found = _LOADED[module] = importlib.import_module(f"pfnav.planners.compiled.{module}")
    return found


def twin(reference: F, compiled_name: str) -> F:
    """The function to call for ``reference`` under the current engine.

    ``reference`` itself under ``"reference"``; else its compiled twin
    ``compiled_name`` (``"module:function"`` in ``planners/compiled/``), which takes the
    same arguments and gives the same results. The one place where the engine switch is
    decided for a twin.
    """
    if current_engine() == "reference":
        return reference
    module, name = compiled_name.split(":")
    return cast(F, getattr(compiled(module), name))


def descend_scenario(scenario, goal=None, start=None, *, field=None,
                     engine: str | None = None) -> Descent:
    """The paper's descent from ``start`` to ``goal`` (the scenario's by default).

    On ``field`` (by default the scenario's own, ``scenario.potential(goal)``), in the
    scenario's world. ``engine`` (default: the one ``plan`` was given, else ``"auto"``)
    picks the compiled kernel or the reference; with ``"auto"`` a field the kernel does
    not cover (a term of another type) runs on the reference.
    """
    engine = check_engine(_ENGINE.get() if engine is None else engine)
    start = scenario.start if start is None else start
    goal = scenario.goal if goal is None else goal
    if field is None and scenario.barrier != "paper":
        field = scenario.potential(goal)  # a term the kernel does not pack from a scenario
    if engine != "reference":
        problem_module = compiled("problem")
        if field is None and goal is scenario.goal and start is scenario.start:
            problem = problem_module.scenario_problem(scenario)  # packed once a Scenario
        elif field is None:
            problem = problem_module.pack_scenario(scenario, goal, start)
        else:
            problem = problem_module.pack_field(
                field, start, goal, delta=scenario.params.delta,
                tolerance=scenario.tolerance, max_steps=scenario.max_steps,
                world=scenario.world(), detector=DEFAULT_DETECTOR)
        if problem is not None:
            return compiled("descent").descend_problem(problem)
        if engine == "kernel":
            names = ", ".join(type(t).__name__ for t in field.terms())
            raise ScenarioError(f"engine 'kernel' cannot run this field ({names}); it "
                                "covers Attractive, Repulsive and Walls terms", key="engine")
    return descend(
        scenario.potential(goal) if field is None else field,
        start,
        goal,
        delta=scenario.params.delta,
        tolerance=scenario.tolerance,
        max_steps=scenario.max_steps,
        world=scenario.world(),
    )
