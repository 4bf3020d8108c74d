"""FIRASim's frame and a team's view in pfnav's, both ways.

FIRASim puts the origin at the field's centre, x along the 1.5 m side, metres and
radians; blue defends the goal at −x. pfnav's field frame puts the origin at a corner
(x + 0.75, y + 0.65). A strategy sees its team's own view (``soccer.strategy``): blue's is
the field frame, yellow's the field turned half round, (0.75 − x, 0.65 − y, θ + π), which
leaves wheel speeds as they are. Wheel speeds go to FIRASim in rad/s: m/s over the
0.026 m wheel radius.
"""

from __future__ import annotations

import math

from pfnav.soccer.field import CENTRE
from pfnav.units import wrap

WHEEL_RADIUS = 0.026


def to_view(x: float, y: float, theta: float, yellow: bool) -> tuple[float, float, float]:
    """A FIRASim pose in the team's view."""
    if yellow:
        return CENTRE[0] - x, CENTRE[1] - y, wrap(theta + math.pi)
    return x + CENTRE[0], y + CENTRE[1], wrap(theta)


def velocity_to_view(vx: float, vy: float, yellow: bool) -> tuple[float, float]:
    """A FIRASim velocity in the team's view."""
    return (-vx, -vy) if yellow else (vx, vy)


def from_field(x: float, y: float, theta: float) -> tuple[float, float, float]:
    """A pose in pfnav's field frame in FIRASim's."""
    return x - CENTRE[0], y - CENTRE[1], theta


def to_rad_s(speed: float) -> float:
    """A wheel's speed, m/s → rad/s."""
    return speed / WHEEL_RADIUS


def to_m_s(rate: float) -> float:
    """A wheel's speed, rad/s → m/s."""
    return rate * WHEEL_RADIUS
