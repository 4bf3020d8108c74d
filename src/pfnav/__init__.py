"""pfnav: mobile robot navigation with artificial potential fields.

Starts from Soares & Alsina, "Mobile robot navigation based on potential field" (UFRN):
a parabolic attraction to the goal, repulsive barriers around obstacles, and normalised
steepest descent along the force.

    >>> import pfnav
    >>> result = pfnav.plan("paper-1")
    >>> result.outcome.value
    'reached'
"""

from pfnav.errors import PfnavError, ScenarioError
from pfnav.planners.api import plan, plan_many
from pfnav.planners.registry import METHODS, method
from pfnav.planners.result import Outcome, PlanResult
from pfnav.scenarios.builtin import BUILTINS
from pfnav.scenarios.io import load_scenario, load_scenarios
from pfnav.scenarios.model import Params, Scenario, WallParams

__version__ = "0.1.0"

__all__ = [
    "BUILTINS", "METHODS", "Outcome", "Params", "PfnavError", "PlanResult", "Scenario",
    "ScenarioError", "WallParams", "load_scenario", "load_scenarios", "method", "plan",
    "plan_many", "__version__",
]
