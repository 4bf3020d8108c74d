"""The paper's method as it is: normalised steepest descent on U_at + U_rep (eq. 1–6)."""

from __future__ import annotations

from pfnav.planners.engine import descend_scenario
from pfnav.planners.registry import method
from pfnav.planners.result import PlanResult, result_from


@method("paper", "the paper's method as it is: normalised steepest descent on U_at + U_rep")
def plan_paper(scenario) -> PlanResult:
    """The scenario's own descent, from its start to its ball."""
    return result_from(scenario, descend_scenario(scenario), "paper")
