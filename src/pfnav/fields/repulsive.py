"""Repulsive barriers around obstacles and, when asked, along the field's walls."""

from __future__ import annotations

from abc import abstractmethod
from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np

from pfnav import checks
from pfnav.fields.base import Field
from pfnav.geometry import ObstacleArrays, body_distance, center_distance

#: How d is measured: between the centres (the paper's), or from the body.
Distance = Literal["center", "body"]
DISTANCES: tuple[str, ...] = get_args(Distance)

#: Distances are floored here so that U and ∇U stay finite even inside a body.
MIN_DISTANCE = 1e-6


def barrier_slope(d: float, eta: float, d0: float) -> float:
    """Eq. (3)'s derivative in one distance: ∂U/∂d = −η (1/d − 1/d0) / d² for d ≤ d0 (d
    floored at MIN_DISTANCE), else 0. The push away is its negation, η (1/d − 1/d0) / d².

    The scalar form, said once: the compiled kernels run it through ``numba.njit``
    (``planners/compiled/fields.py``) and the Python loops call it as it is, so every
    scalar copy gives the same bits. :func:`barrier` is its vectorised form.

    >>> barrier_slope(0.5, 1.0, 1.0)  # −1 · (2 − 1) / 0.25
    -4.0
    >>> barrier_slope(0.3, 2.0, 0.2)  # beyond d0
    0.0
    """
    d = max(d, MIN_DISTANCE)
    if d <= d0:
        return -eta * (1.0 / d - 1.0 / d0) / (d * d)
    return 0.0


def barrier_excess(d, d0: float):
    """The distances floored at MIN_DISTANCE and eq. (3)'s excess 1/d − 1/d0 where d ≤ d0,
    else 0, elementwise: ``(d, excess)``, the arrays every vectorised barrier starts from
    (:func:`barrier`, the goal-near field, the grid planner's clearance cost)."""
    d = np.maximum(d, MIN_DISTANCE)
    return d, np.where(d <= d0, 1.0 / d - 1.0 / d0, 0.0)


def barrier(d, grad_d, eta: float, d0: float):
    """Eq. (3) summed over the last axis, eq. (4), with its gradient.

    U_B = ½ η (1/d − 1/d0)² for d ≤ d0, else 0;
    ∇U_B = −η (1/d − 1/d0) (1/d²) ∇d for d ≤ d0, else 0.
    ``d`` is ``(..., K)`` and ``grad_d`` ``(..., K, 2)``; returns ``(...)`` and ``(..., 2)``.
    """
    d, excess = barrier_excess(d, d0)
    value = 0.5 * eta * np.sum(excess * excess, axis=-1)
    slope = -eta * excess / (d * d)
    return value, np.sum(slope[..., None] * grad_d, axis=-2)


class Barrier(Field):
    """A sum of eq. (3) barriers over distances ``d (..., K)`` given by ``distances(q)``."""

    eta: float
    d0: float

    @abstractmethod
    def distances(self, q):
        """``d`` of shape ``(..., K)`` and ``∇d`` of shape ``(..., K, 2)``."""

    def value(self, q) -> np.ndarray:
        """U(q), eq. (4)."""
        d, grad_d = self.distances(q)
        return barrier(d, grad_d, self.eta, self.d0)[0]

    def gradient(self, q) -> np.ndarray:
        """∇U(q)."""
        d, grad_d = self.distances(q)
        return barrier(d, grad_d, self.eta, self.d0)[1]


@dataclass(frozen=True, eq=False)
class Repulsive(Barrier):
    """The obstacles' potential barrier, eq. (3)–(4).

    ``distance="center"`` measures d from the robot's centre to the obstacle's centre (the
    paper's). ``distance="body"`` measures the gap between the obstacle's body and the disc
    of radius ``offset`` about the robot's centre (the disc that holds the robot's
    footprint at any heading): d = distance(q, body) − offset.
    """

    obstacles: ObstacleArrays
    eta: float = 2.82
    d0: float = 0.14
    distance: Distance = "center"
    offset: float = 0.0

    def __post_init__(self):
        checks.one_of(self.distance, DISTANCES, "distance")

    def distances(self, q):
        """D and ∇d to each obstacle, by the term's distance."""
        if self.distance == "center":
            return center_distance(self.obstacles, q)
        d, g = body_distance(self.obstacles, q)
        return d - self.offset, g


@dataclass(frozen=True)
class Walls(Barrier):
    """The four walls of the field ``[0, L] × [0, W]`` as repulsive sources, eq. (3).

    d is the distance from q to each wall, less ``offset`` (the robot's reach).
    """

    size: tuple[float, float]
    eta: float = 2.82
    d0: float = 0.14
    offset: float = 0.0

    def distances(self, q):
        """D and ∇d to each of the four walls."""
        q = np.asarray(q, dtype=float)
        length, width = self.size
        x, y = q[..., 0], q[..., 1]
        d = np.stack([x, length - x, y, width - y], axis=-1) - self.offset
        normals = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])
        return d, np.broadcast_to(normals, d.shape + (2,))
