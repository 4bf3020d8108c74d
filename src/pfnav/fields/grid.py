"""Fields sampled on a regular grid over the field, for figures and grid planners."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pfnav.fields.base import Field


@dataclass(frozen=True, eq=False)
class Grid:
    """Cell centres of a regular grid over ``[0, L] × [0, W]``: ``points`` is (ny, nx, 2)."""

    x: np.ndarray  # (nx,)
    y: np.ndarray  # (ny,)

    @classmethod
    def over(cls, size: tuple[float, float], resolution: float) -> Grid:
        """Cells about ``resolution`` wide over a field of ``size``."""
        length, width = size
        nx = max(2, int(round(length / resolution)))
        ny = max(2, int(round(width / resolution)))
        return cls((np.arange(nx) + 0.5) * length / nx, (np.arange(ny) + 0.5) * width / ny)

    @property
    def points(self) -> np.ndarray:
        """The cell centres, ``(ny, nx, 2)``."""
        xx, yy = np.meshgrid(self.x, self.y)
        return np.stack([xx, yy], axis=-1)

    def values(self, field: Field) -> np.ndarray:
        """U on the grid, shape (ny, nx)."""
        return field.value(self.points)

    def forces(self, field: Field) -> np.ndarray:
        """F = −∇U on the grid, shape (ny, nx, 2)."""
        return field.force(self.points)
