"""The planning methods, by name: a method takes a Scenario and returns a PlanResult.

New methods register with ``@method(name, description)``; ``pfnav methods`` lists them
in the order they registered. The built-in ones live in their own modules
(``steepest``, ``escape``, ``navfn``, ``subgoals``) and register when ``planners/api.py``
imports them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

from pfnav.errors import unknown
from pfnav.planners.result import PlanResult

#: The built-in methods' names (the registry is open: a team may register more).
BuiltinMethod = Literal["paper", "random-walk", "virtual-obstacle", "navfn", "harmonic",
                        "subgoals"]


@dataclass(frozen=True)
class Method:
    """A registered method: its name, a line on what it does, and the function."""

    name: str
    description: str
    run: Callable[..., PlanResult]


METHODS: dict[str, Method] = {}


def method(name: str, description: str):
    """Register a planning method under ``name`` (a decorator)."""

    def register(run: Callable[..., PlanResult]):
        METHODS[name] = Method(name, description, run)
        return run

    return register


def lookup(name: str, *, source: str | None = None, key: str | None = "method") -> Method:
    """The method registered as ``name``, or a one-line ScenarioError naming the allowed."""
    found = METHODS.get(name)
    if found is None:
        raise unknown("method", name, METHODS, source=source, key=key)
    return found
