"""Planners: the descent of −∇U and the methods built on it.

The package is split by role; this module only re-exports:

* ``step``: the step API (one step of eq. 6, the goal test, the chord heading, the
  progress window), which every loop is made of;
* ``descent``: the readable reference loop; ``compiled/``: its numba twin and the other
  compiled twins;
* ``engine``: the engine choice (compiled or reference) and ``descend_scenario``;
* ``registry``: the methods by name; ``steepest``, ``escape``, ``navfn``, ``subgoals``:
  the built-in methods; ``chain``: paths made of legs; ``shortest``: the exact reference;
* ``api``: ``plan`` and ``plan_many``; ``batch``: the parallel kernel behind plan_many;
* ``result``: PlanResult, Outcome, Descent.
"""

from pfnav.planners.api import plan, plan_many, with_overrides
from pfnav.planners.descent import descend
from pfnav.planners.engine import (
    ENGINES,
    Engine,
    check_engine,
    current_engine,
    descend_scenario,
    twin,
    using_engine,
)
from pfnav.planners.registry import METHODS, BuiltinMethod, Method, lookup, method
from pfnav.planners.result import Descent, Outcome, PlanResult, result_from
from pfnav.planners.step import (
    DEFAULT_DETECTOR,
    ChordHeading,
    Goal,
    Progress,
    ProgressWindow,
    step,
)

__all__ = [
    "DEFAULT_DETECTOR", "ENGINES", "METHODS", "BuiltinMethod", "ChordHeading", "Descent",
    "Engine", "Goal", "Method", "Outcome", "PlanResult", "Progress", "ProgressWindow",
    "check_engine", "current_engine", "descend", "descend_scenario", "lookup", "method",
    "plan", "plan_many", "result_from", "step", "twin", "using_engine", "with_overrides",
]
