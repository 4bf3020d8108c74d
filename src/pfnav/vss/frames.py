"""FIRASim's frame and a team's view in pfnav's, both ways; its wheels and its clock.

FIRASim puts the origin at the field's centre, x along the 1.5 m side, metres and
radians; blue defends the goal at −x. pfnav's field frame puts the origin at a corner
(x + 0.75, y + 0.65). A strategy sees its team's own view (``soccer.strategy``): blue's is
the field frame, yellow's the field turned half round, (0.75 − x, 0.65 − y, θ + π), which
leaves wheel speeds as they are.

Wheel speeds go to FIRASim in rad/s: m/s over the wheel's radius, a setting of the client
and the fake simulator (``--wheel-radius``): FIRASim's robot (``config/Parsian.ini``, both
teams' default since 2021-02) has 0.02 m, ``FIRASIM_WHEEL_RADIUS``, the default; rSoccer's
robot has 0.026 m, ``RSOCCER_WHEEL_RADIUS`` (docs/references.md#firasim).
``Environment.step`` is FIRASim's simulated time in milliseconds, not a frame count.
"""

from __future__ import annotations

import math

from pfnav.errors import PfnavError
from pfnav.soccer.field import CENTRE
from pfnav.units import wrap

#: The wheel radii (m): FIRASim's default robot's and rSoccer's.
FIRASIM_WHEEL_RADIUS = 0.02
RSOCCER_WHEEL_RADIUS = 0.026
#: The radii ``--wheel-radius`` takes by name.
WHEEL_RADII = {"firasim": FIRASIM_WHEEL_RADIUS, "rsoccer": RSOCCER_WHEEL_RADIUS}
#: The radii taken as a number (m): a VSSS robot is a 7.5 cm cube.
MIN_WHEEL_RADIUS, MAX_WHEEL_RADIUS = 0.005, 0.05
#: The ball's radius (m): FIRASim reports its centre at this height on the floor.
BALL_RADIUS = 0.0215
#: ``Environment.step``'s unit: milliseconds of simulated time.
STEP_S = 1e-3


def wheel_radius(value: object, option: str = "--wheel-radius") -> float:
    """A wheel radius (m) from a number or a name (``firasim``, ``rsoccer``); a PfnavError
    naming ``option`` where it is neither a name nor a number from 0.005 to 0.05 m."""
    if isinstance(value, str):
        name = value.strip().lower()
        if name in WHEEL_RADII:
            return WHEEL_RADII[name]
        try:
            value = float(name)
        except ValueError:
            value = None
    allowed = (f"expected a wheel radius in metres from {MIN_WHEEL_RADIUS} to "
               f"{MAX_WHEEL_RADIUS}, or firasim ({FIRASIM_WHEEL_RADIUS}) or rsoccer "
               f"({RSOCCER_WHEEL_RADIUS})")
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise PfnavError(f"{option}: {allowed}")
    radius = float(value)
    # Written so that NaN fails the comparison.
    if not MIN_WHEEL_RADIUS <= radius <= MAX_WHEEL_RADIUS:
        raise PfnavError(f"{option}: {allowed} (got {radius:g})")
    return radius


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


def to_rad_s(speed: float, radius: float) -> float:
    """A wheel's speed, m/s → rad/s, on a wheel of ``radius`` (m)."""
    return speed / radius


def to_m_s(rate: float, radius: float) -> float:
    """A wheel's speed, rad/s → m/s, on a wheel of ``radius`` (m)."""
    return rate * radius


def step_ms(ticks: int, rate_hz: float) -> int:
    """FIRASim's ``Environment.step`` after ``ticks`` frames at ``rate_hz``: the simulated
    time in whole milliseconds (rounded; FIRASim truncates its own, a millisecond at
    most apart)."""
    return int(round(ticks * 1000.0 / rate_hz))
