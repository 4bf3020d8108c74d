"""The attractive "valley" toward the goal."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pfnav.fields.base import Field


@dataclass(frozen=True)
class Attractive(Field):
    """Parabolic attraction, eq. (2): U_at(q) = ½ ξ ‖q − q_goal‖², ∇U_at = ξ (q − q_goal)."""

    goal: tuple[float, float]
    xi: float = 1.0

    def value(self, q) -> np.ndarray:
        """U_at(q)."""
        v = np.asarray(q, dtype=float) - np.asarray(self.goal)
        return 0.5 * self.xi * np.sum(v * v, axis=-1)

    def gradient(self, q) -> np.ndarray:
        """∇U_at(q)."""
        return self.xi * (np.asarray(q, dtype=float) - np.asarray(self.goal))
