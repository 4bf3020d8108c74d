"""Degrees at the edges, radians inside: the one place where they meet."""

from __future__ import annotations

import math


def to_radians(degrees: float) -> float:
    """Radians of an angle in degrees."""
    return math.radians(degrees)


def to_degrees(radians: float) -> float:
    """Degrees in (−180, 180]."""
    d = math.degrees(math.atan2(math.sin(radians), math.cos(radians)))
    return 180.0 if d == -180.0 else d
