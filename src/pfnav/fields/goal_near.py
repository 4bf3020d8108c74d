"""The repulsion that keeps the goal the global minimum when it lies near an obstacle.

The paper's barrier, eq. (3), stops the robot short of a ball inside an obstacle's
influence distance: the attraction there is weaker than the barrier's slope (GNRON, "goal
nonreachable with obstacles nearby"). Ge & Cui (IEEE TRA 16(5), 2000) scale the barrier
by the distance to the goal, so that it vanishes at the goal:

    U_rep(q) = ½ η (1/ρ − 1/ρ0)² ρgⁿ   for ρ ≤ ρ0, else 0,

ρ the distance to the obstacle (as the paper's: centre to centre, or from the body),
ρg = ‖q − q_goal‖, n = 1 or 2 (0 < n < 1 is singular at the goal). Its force is

    F = F1 n_OR + F2 n_RG,   F1 = η (1/ρ − 1/ρ0) ρgⁿ / ρ²,
                             F2 = (n/2) η (1/ρ − 1/ρ0)² ρg^(n−1),

n_OR the unit vector from the obstacle to the robot, n_RG the one from the robot to the
goal: away from the obstacle, and toward the goal.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from pfnav import checks
from pfnav.errors import ScenarioError
from pfnav.fields.base import Field
from pfnav.fields.repulsive import Distance, Repulsive, barrier_excess
from pfnav.geometry import ObstacleArrays


@dataclass(frozen=True, eq=False)
class GoalNearRepulsive(Field):
    """Ge & Cui's goal-scaled barrier about each obstacle (the module's formula)."""

    obstacles: ObstacleArrays
    goal: tuple[float, float]
    eta: float = 2.82
    d0: float = 0.14
    n: int = 2
    distance: Distance = "center"
    offset: float = 0.0
    _barrier: Repulsive = field(init=False, repr=False)

    def __post_init__(self):
        if self.n not in (1, 2):
            raise ScenarioError(f"input should be 1 or 2 (got {checks.show(self.n)})", key="n")
        # ρ and ∇ρ are the paper's barrier's own (which checks the distance mode).
        object.__setattr__(self, "_barrier", Repulsive(self.obstacles, self.eta, self.d0,
                                                       self.distance, self.offset))

    def _parts(self, q):
        q = np.asarray(q, dtype=float)
        d, grad_d = self._barrier.distances(q)
        d, excess = barrier_excess(d, self.d0)  # (..., M)
        to_goal = q - np.asarray(self.goal, dtype=float)  # (..., 2)
        rho_g = np.linalg.norm(to_goal, axis=-1)[..., None]  # (..., 1)
        return d, grad_d, excess, to_goal, rho_g

    def value(self, q) -> np.ndarray:
        """U(q), summed over the obstacles."""
        _, _, excess, _, rho_g = self._parts(q)
        return 0.5 * self.eta * np.sum(excess * excess * rho_g ** self.n, axis=-1)

    def gradient(self, q) -> np.ndarray:
        """∇U(q) = −(F1 n_OR + F2 n_RG), summed over the obstacles."""
        d, grad_d, excess, to_goal, rho_g = self._parts(q)
        f1 = self.eta * excess * rho_g ** self.n / (d * d)  # (..., M)
        f2 = 0.5 * self.n * self.eta * excess * excess * rho_g ** (self.n - 1)  # (..., M)
        safe = np.where(rho_g > 0.0, rho_g, 1.0)
        toward_goal = -to_goal / safe  # n_RG, (..., 2); zero at the goal itself
        toward_goal = np.where(rho_g > 0.0, toward_goal, 0.0)
        force = (np.sum(f1[..., None] * grad_d, axis=-2)
                 + np.sum(f2, axis=-1)[..., None] * toward_goal)
        return -force
