"""pfnav: mobile robot navigation with artificial potential fields.

Starts from Soares & Alsina, "Mobile robot navigation based on potential field" (UFRN):
a parabolic attraction to the goal, repulsive barriers around obstacles, and normalised
steepest descent along the force.

    >>> import pfnav
    >>> result = pfnav.plan("paper-1")
    >>> result.outcome.value
    'reached'
"""

from pfnav.errors import ScenarioError
from pfnav.planners import METHODS, Outcome, PlanResult, plan, plan_many
from pfnav.scenarios import BUILTINS, Scenario, load_scenario, load_scenarios

__version__ = "0.1.0"

__all__ = [
    "BUILTINS", "METHODS", "Outcome", "PlanResult", "Scenario", "ScenarioError",
    "load_scenario", "load_scenarios", "plan", "plan_many", "__version__",
]
