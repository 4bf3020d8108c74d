"""Potential terms. Each has a value U(q) and its analytic gradient ∇U(q) on ``(..., 2)``
points, and terms add up (``a + b``), eq. (1): U = U_at + U_rep."""

from pfnav.fields.attractive import Attractive
from pfnav.fields.base import Field, Sum
from pfnav.fields.goal_near import GoalNearRepulsive
from pfnav.fields.repulsive import Repulsive, Walls

__all__ = ["Field", "Sum", "Attractive", "GoalNearRepulsive", "Repulsive", "Walls"]
