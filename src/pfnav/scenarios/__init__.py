"""Scenarios: the schema, the built-ins and the loaders."""

from pfnav.scenarios.builtin import BUILTINS
from pfnav.scenarios.io import load_scenario, load_scenarios
from pfnav.scenarios.model import Params, Scenario, WallParams

__all__ = ["BUILTINS", "Params", "Scenario", "WallParams", "load_scenario", "load_scenarios"]
