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
from pfnav.robot import (
    Approach,
    Control,
    DiffDrive,
    Escape,
    Navigator,
    Potential,
    Prediction,
    Safety,
    Settings,
    WheelCommand,
    simulate,
)
from pfnav.scenarios.builtin import BUILTINS
from pfnav.scenarios.io import load_scenario, load_scenarios
from pfnav.scenarios.model import Params, Scenario, WallParams

#: Subpackages loaded on first use (``pfnav.viz`` imports matplotlib, ``pfnav.bench`` the
#: benchmarks): ``import pfnav`` stays light, and ``pfnav.viz.plot_plan`` still works.
_LAZY = {"viz", "bench", "paper", "report", "cli", "planners", "scenarios", "fields",
         "geometry", "robot", "soccer"}


def __getattr__(name: str):
    import importlib

    if name == "__version__":  # the package metadata's, read once, on first use
        return importlib.import_module("pfnav.version").__version__
    if name in _LAZY:
        return importlib.import_module(f"pfnav.{name}")
    raise AttributeError(f"module 'pfnav' has no attribute '{name}'")

__all__ = [
    "BUILTINS", "METHODS", "Approach", "Control", "DiffDrive", "Escape", "Navigator",
    "Outcome", "Params", "PfnavError", "PlanResult", "Potential", "Prediction", "Safety",
    "Scenario", "ScenarioError", "Settings", "WallParams", "WheelCommand", "load_scenario",
    "load_scenarios", "method", "plan", "plan_many", "simulate", "__version__",
]
