"""The differential drive: pure, typed functions of floats, and the robot's constants.

A differential-drive robot with wheel speeds v_L, v_R (m/s) a track W apart moves as

    v = (v_R + v_L) / 2,   ω = (v_R − v_L) / W,
    ẋ = v cos θ,   ẏ = v sin θ,   θ̇ = ω.

For wheel speeds held constant over dt the motion is an exact arc of radius R = v / ω
(a straight line where ω = 0):

    x' = x + R (sin(θ + ω dt) − sin θ),   y' = y − R (cos(θ + ω dt) − cos θ),
    θ' = θ + ω dt.

That is what :func:`arc` computes (not an Euler step, whose error grows with ω dt).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from pfnav import checks
from pfnav.scenarios.model import MAX_WHEEL_ACCEL, MAX_WHEEL_SPEED, ROBOT_SIZE, WHEEL_TRACK

#: Below this |ω dt| the arc is computed by its limit, the chord at the mid heading
#: (the exact arc's formula loses its digits to cancellation there).
STRAIGHT = 1e-9


@dataclass(frozen=True)
class DiffDrive:
    """An IEEE Very Small Size Soccer robot, by default.

    - ``size``: the body's side, 0.075 m (the league's 7.5 cm cube).
    - ``track``: the distance between the wheels, 0.075 m (rSoccer's VSS robot: an
      effective 0.075–0.0775 m).
    - ``wheel_radius``: 0.026 m (rSoccer's VSS robot; FIRASim's is 0.02 m, and its rad/s
      are converted over ``vss``'s ``--wheel-radius``, not this).
    - ``max_speed``: the top speed of a wheel, 1.2 m/s (rSoccer: 440 rpm on a 0.026 m
      wheel, 1.198 m/s).
    - ``max_accel``: the largest change of a wheel's speed, 7.6 m/s² (measured in rSoccer).

    The camera and the control loop run at 60 Hz in FIRASim and the league's referee, at
    40 Hz in the rSoccer gym. Checked at construction: a ScenarioError names the key.
    """

    size: float = ROBOT_SIZE
    track: float = WHEEL_TRACK
    wheel_radius: float = 0.026
    max_speed: float = MAX_WHEEL_SPEED
    max_accel: float = MAX_WHEEL_ACCEL

    def __post_init__(self):
        set_ = object.__setattr__
        for key in ("size", "track", "wheel_radius", "max_speed", "max_accel"):
            set_(self, key, checks.number(getattr(self, key), f"robot.{key}", gt=0.0,
                                          le=checks.MAX_LENGTH))

    @property
    def half(self) -> float:
        """Half the body's side."""
        return 0.5 * self.size

    @property
    def reach(self) -> float:
        """The radius of the disc that holds the body at any heading."""
        return self.half * math.sqrt(2.0)


def arc(x: float, y: float, theta: float, left: float, right: float, track: float,
        dt: float) -> tuple[float, float, float]:
    """The pose after ``dt`` seconds at constant wheel speeds ``left``, ``right`` (m/s)."""
    v = 0.5 * (right + left)
    turn = (right - left) / track * dt
    if abs(turn) < STRAIGHT:
        mid = theta + 0.5 * turn
        return x + v * dt * math.cos(mid), y + v * dt * math.sin(mid), theta + turn
    radius = v * dt / turn
    end = theta + turn
    return (x + radius * (math.sin(end) - math.sin(theta)),
            y - radius * (math.cos(end) - math.cos(theta)), end)


def wheels(v: float, omega: float, track: float) -> tuple[float, float]:
    """The wheel speeds (left, right) that give a forward speed ``v`` and a turn rate
    ``omega``: v ∓ ω W / 2."""
    half = 0.5 * omega * track
    return v - half, v + half


def held(left: float, right: float, top: float) -> tuple[float, float]:
    """Wheel speeds of at most ``top`` each: both scaled by one factor where one is
    over, so that the arc's curvature is kept."""
    most, other = abs(left), abs(right)
    if other > most:  # max(most, other), written out: this runs a dozen times a tick
        most = other
    if most > top:
        scale = top / most
        return left * scale, right * scale
    return left, right


def limit(left: float, right: float, last_left: float, last_right: float,
          robot: DiffDrive, dt: float) -> tuple[float, float]:
    """Wheel speeds within the robot's limits: at most ``max_speed`` each (``held``), and
    changed from the last command by at most ``max_accel · dt`` each (both by one factor
    too)."""
    left, right = held(left, right, robot.max_speed)
    step = robot.max_accel * dt
    dl = left - last_left
    dr = right - last_right
    biggest, other = abs(dl), abs(dr)
    if other > biggest:
        biggest = other
    if biggest > step:
        scale = step / biggest
        left = last_left + dl * scale
        right = last_right + dr * scale
    return left, right
