"""Degrees at the edges, radians inside: the one place where they meet, and where an angle
is wrapped into (−π, π]."""

from __future__ import annotations

import math

import numpy as np


def wrap(angle: float) -> float:
    """An angle in [−π, π]: ``atan2(sin a, cos a)``, the one formula every per-tick wrap
    uses, so the same bits wherever it is called (−π itself comes back as −π, and an angle
    a rounding away from ±π may too).

    >>> round(wrap(2.5 * math.pi), 12)
    1.570796326795
    """
    return _atan2(_sin(angle), _cos(angle))


# ``wrap`` runs some twenty times a match tick: its three functions bound once.
_atan2, _sin, _cos = math.atan2, math.sin, math.cos


def wrap_array(angles) -> np.ndarray:
    """Angles (any shape) in (−π, π], as an array: the angle of ``exp(i a)``, NumPy's
    complex route, which the benchmarks' metrics have always used (its last bit may
    differ from :func:`wrap`'s, so the two are not swapped for one another)."""
    return np.angle(np.exp(1j * np.asarray(angles, dtype=float)))


def to_radians(degrees: float) -> float:
    """Radians of an angle in degrees."""
    return math.radians(degrees)


def to_degrees(radians: float) -> float:
    """Degrees in (−180, 180]."""
    d = math.degrees(wrap(radians))
    return 180.0 if d == -180.0 else d
