"""The univector field's move-to-goal direction (Kim et al., IEEE SMC-B 31(3), 2001).

In the goal's frame (x along the direction the robot should arrive in), a hyperbolic
spiral about (0, +de), anticlockwise, holds the points above it and one about (0, −de),
clockwise, those below; both arrive at the origin along +x, and between them the two
directions are blended by height. About its centre a spiral's direction is

    φ = θ ± (π/2)(2 − (de + kr)/(ρ + kr))   for ρ > de,
    φ = θ ± (π/2)√(ρ/de)                     within,

θ and ρ the point's angle and distance from the centre. Lim, Choi, Kim & Kim (IFAC 2008)
evolved de = 5.37 cm and kr = 4.15 cm for VSS robots.

Any approach direction may run into a wall: :func:`feasible_approach` turns it until the
run-up fits, and :class:`Fit` is the Navigator's use of it, with one retry.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

#: A direction the walls do not allow is turned by this much at a time (rad, 10°), either
#: way, until one fits (:func:`feasible_approach`).
TURN_STEP = math.radians(10.0)
#: The ball counts as met, and a retried approach is tried afresh, within √this robot
#: reaches of it (4: two reaches, squared).
BALL_MET = 4.0


def spiral(px: float, py: float, sign: float, de: float, kr: float) -> float:
    """A hyperbolic spiral's direction at (px, py) from its centre: sign +1
    anticlockwise, −1 clockwise."""
    rho = math.hypot(px, py)
    theta = math.atan2(py, px)
    if rho > de:
        return theta + sign * 0.5 * math.pi * (2.0 - (de + kr) / (rho + kr))
    return theta + sign * 0.5 * math.pi * math.sqrt(rho / de)


def move_to_goal(px: float, py: float, de: float, kr: float) -> float:
    """The direction (radians, in the goal's frame) at (px, py) that arrives at the
    origin moving along +x."""
    if py >= de:
        return spiral(px, py - de, 1.0, de, kr)
    if py < -de:
        return spiral(px, py + de, -1.0, de, kr)
    up = spiral(px, py - de, 1.0, de, kr)
    down = spiral(px, py + de, -1.0, de, kr)
    w = (py + de) / (2.0 * de)
    return math.atan2(w * math.sin(up) + (1 - w) * math.sin(down),
                      w * math.cos(up) + (1 - w) * math.cos(down))


def feasible_approach(bx: float, by: float, approach: float, back: float, run_up: float,
                      half: float, length: float, width: float,
                      turn: float = TURN_STEP) -> float | None:
    """The approach direction nearest ``approach`` that the field's walls allow.

    To meet the ball at (bx, by) moving along a direction u, the robot's centre runs up
    along the line behind it, from ``back`` + ``run_up`` to ``back`` behind the ball,
    its square (``half`` its side) heading along u, so its corners reach
    half (|u_x| + |u_y|) about the centre. Against a wall that line may lie outside the
    field: then the direction is turned by ``turn`` at a time, either way, until it fits;
    None where no direction does (the ball deep in a corner)."""
    far = back + run_up
    room = far + half * math.sqrt(2.0)
    if room <= bx <= length - room and room <= by <= width - room:
        return approach  # far enough from every wall for any direction
    for k in range(int(math.pi / turn) + 1):
        for sign in ((1.0,) if k == 0 else (1.0, -1.0)):
            a = approach + sign * k * turn
            ux, uy = math.cos(a), math.sin(a)
            e = half * (abs(ux) + abs(uy))
            if (e <= bx - far * ux <= length - e and e <= by - far * uy <= width - e
                    and e <= bx - back * ux <= length - e and e <= by - back * uy <= width - e):
                return a
    return None


class Fit:
    """The approach a Navigator takes: the one the walls allow nearest the one asked
    (:func:`feasible_approach`) for a robot of ``reach`` whose centre meets the ball
    ``back`` behind it, after ``run_up``; held on it, once (``retried``), the one they
    allow after the ``retry`` run-up (None: no retry), until the ball is met. Not
    ``enabled``: the one asked, as it is."""

    def __init__(self, *, enabled: bool, back: float, reach: float,
                 field_size: Sequence[float], run_up: float, retry: float | None):
        self.enabled, self.back, self.reach = enabled, back, reach
        self.length, self.width = field_size
        self.run_up, self.retry_run_up = run_up, retry
        self.retried = False

    def reset(self) -> None:
        """No retry taken: a new run."""
        self.retried = False

    def allowed(self, x: float, y: float, gx: float, gy: float,
                asked: float | None) -> float | None:
        """The approach to take from (x, y) to the ball (gx, gy), ``asked`` fitted to the
        walls (None: none asked, or none fits); the ball met, a retry is forgotten."""
        if self.retried and (gx - x) ** 2 + (gy - y) ** 2 < self.reach ** 2 * BALL_MET:
            self.retried = False
        if asked is None or not self.enabled:
            return asked
        run_up = self.retry_run_up if self.retried and self.retry_run_up is not None \
            else self.run_up
        return feasible_approach(gx, gy, float(asked), self.back, run_up, self.reach,
                                 self.length, self.width)

    def retry(self, gx: float, gy: float, asked: float | None,
              approach: float | None) -> float | None:
        """Held on ``approach``: the retry's, where it is another (then ``retried``), else
        ``approach``."""
        if (asked is None or not self.enabled or self.retried
                or self.retry_run_up is None):
            return approach
        again = feasible_approach(gx, gy, float(asked), self.back, self.retry_run_up,
                                  self.reach, self.length, self.width)
        if again != approach:
            self.retried = True
        return again
