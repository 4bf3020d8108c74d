"""A safe command among robots that move blindly: a dynamic window over the wheel speeds.

The field steers toward the ball; it does not know that the robot beside ours, moving at
0.8 m/s, will be where ours is in a third of a second. Each frame where the robots'
velocities are known, the Navigator checks its own command: it rolls ours forward over
``horizon`` seconds (the wheels ramping from their present speeds at the robot's
acceleration) and every other robot at its velocity (bouncing off the field's edges, as
they do), and where they would come within ``contact`` of each other, or ours would leave
the field within ``walls`` seconds, it takes instead the best of a grid of wheel-speed
pairs (a dynamic window, Fox, Burgard & Thrun 1997): the safe pair that makes the most
progress the way the field leads, or, where none is safe, the one that puts the contact
off longest.

The ball ends a rollout where the robot may meet it (no approach asked, or lined up
behind it); else it is one more body to keep clear of (``ball`` = x, y, vx, vy, the
centre distance that counts as touching it, and whether that is a meeting).

Plain float arithmetic on flat lists: this is the readable reference of the compiled
twin (``planners/compiled/window.py``), which the Navigator runs and the tests hold
equal to it. A robot is taken as the disc that holds its body (the camera gives no
heading); the walls are kept by the robot's own square at each heading. A robot already
beyond a wall's line (in a goal's pocket, which the field's rectangle leaves out) is held
only from going further out: else every pair would touch the wall at once, and the window
would pin it there.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from pfnav import checks
from pfnav.errors import ScenarioError
from pfnav.planners import window_slots as slot
from pfnav.planners.engine import check_engine, compiled

#: Wheel speeds tried, as fractions of the top speed (each wheel; 49 pairs).
LEVELS = (-1.0, -0.6, -0.25, 0.0, 0.25, 0.6, 1.0)
#: The room to the nearest robot (m) weighs in a choice up to this much.
ROOM_CAP = 0.5
#: A rollout's end: no contact; the walls, later than ``walls`` s (a turn may still keep
#: the robot in); a contact.
NONE, SOFT, HARD = 0, 1, 2


def _fold(p: float, lo: float, hi: float) -> float:
    """A coordinate moved on past an edge, reflected back inside [lo, hi]."""
    if p < lo:
        p = 2.0 * lo - p
    elif p > hi:
        p = 2.0 * hi - p
    return min(max(p, lo), hi)


def rollout(x: float, y: float, theta: float, left: float, right: float, goal_left: float,
            goal_right: float, others: list[float], speeds: list[float], params,
            ball) -> tuple[float, int, float, float, float]:
    """Ours driven toward the wheel speeds (goal_left, goal_right) from (left, right), the
    others (flat centres, flat velocities) at theirs: (the time of the first contact, or
    inf; its kind, NONE, SOFT or HARD; the smallest centre distance to the others; the
    end point x, y).

    ``params`` as ``planners.window_slots`` names its slots: the bounds of the others'
    centres (x_lo … y_hi), the field's size, the distance beyond which an obstacle is left
    out (``reach``) and how much room counts in a choice (``room_cap``)."""
    horizon, steps, accel, track, _, contact, half, walls, x_lo, x_hi, y_lo, y_hi, \
        length, width, _, _ = params
    steps = int(steps)
    dt = horizon / steps
    bx, by, bvx, bvy, touch, meet = ball
    touch2 = touch * touch
    contact2 = contact * contact
    change = accel * dt
    nearest = math.inf
    # Already beyond a wall line (in a goal's pocket): only going further out counts.
    e0 = half * (abs(math.cos(theta)) + abs(math.sin(theta)))
    out0 = max(0.0, e0 - x, e0 - y, x - length + e0, y - width + e0)
    for i in range(1, steps + 1):
        dl, dr = goal_left - left, goal_right - right
        big = max(abs(dl), abs(dr))
        if big > change:
            dl, dr = dl * change / big, dr * change / big
        left += dl
        right += dr
        v = 0.5 * (left + right)
        theta += (right - left) / track * dt
        c, s = math.cos(theta), math.sin(theta)
        x += v * dt * c
        y += v * dt * s
        t = i * dt
        extent = half * (abs(c) + abs(s))
        if max(extent - x, extent - y, x - length + extent, y - width + extent) > out0:
            # Out of the field: soon, a contact; later, one that a turn may still avoid.
            return t, (HARD if t <= walls else SOFT), math.sqrt(nearest), x, y
        ex, ey = bx + bvx * t - x, by + bvy * t - y
        if ex * ex + ey * ey <= touch2:  # at the ball: the run's end, or a contact
            return (math.inf, NONE, math.sqrt(nearest), x, y) if meet else \
                (t, HARD, math.sqrt(nearest), x, y)
        for k in range(0, len(others), 2):
            ox = _fold(others[k] + speeds[k] * t, x_lo, x_hi)
            oy = _fold(others[k + 1] + speeds[k + 1] * t, y_lo, y_hi)
            d2 = (ox - x) * (ox - x) + (oy - y) * (oy - y)
            if d2 < nearest:
                nearest = d2
            if d2 < contact2:
                return t, HARD, math.sqrt(nearest), x, y
    return math.inf, NONE, math.sqrt(nearest), x, y


def safe_wheels(x: float, y: float, theta: float, left: float, right: float,
                want_left: float, want_right: float, dx: float, dy: float,
                centres: list[float], velocities: list[float], params, ball,
                levels=LEVELS) -> tuple[int, float, float]:
    """(0, the wanted wheels) where they are safe over the horizon; else (1, the pair of
    the grid to drive instead). (dx, dy) is the way the field leads; ``centres`` and
    ``velocities`` the other robots' (flat); the ones farther than ``params``' reach on
    either axis are left out."""
    reach = params[slot.REACH]
    others: list[float] = []
    speeds: list[float] = []
    for k in range(0, len(centres), 2):
        if abs(centres[k] - x) < reach and abs(centres[k + 1] - y) < reach:
            others += (centres[k], centres[k + 1])
            speeds += (velocities[k], velocities[k + 1])
    _, kind, _, _, _ = rollout(x, y, theta, left, right, want_left, want_right, others,
                               speeds, params, ball)
    if kind != HARD:
        return 0, want_left, want_right
    norm = math.hypot(dx, dy)
    ux, uy = (dx / norm, dy / norm) if norm > 0.0 else (0.0, 0.0)
    top, first = params[slot.TOP], 1.5 * params[slot.HORIZON] / params[slot.STEPS]
    length, width = params[slot.LENGTH], params[slot.WIDTH]
    reach_self = params[slot.HALF] * math.sqrt(2.0)
    best = (0.0, 0.0)
    best_key = (-1, -math.inf, -math.inf)
    for a in levels:
        for b in levels:
            gl, gr = a * top, b * top
            t, kind, near, ex, ey = rollout(x, y, theta, left, right, gl, gr, others,
                                            speeds, params, ball)
            room = min(near, params[slot.ROOM_CAP])
            # Safe first, then the walls far off, by the most progress; else the latest
            # contact, then room; a wall's at the first step, which no pair puts off (a
            # robot held against it), by progress: off the wall the way the field leads,
            # not on into it.
            score = (ex - x) * ux + (ey - y) * uy + 0.1 * room
            wall = min(ex, ey, length - ex, width - ey) < reach_self
            key = ((2 - kind, -math.inf, score) if kind != HARD
                   else (0, t, score) if t <= first and wall else (0, t + 0.01 * room, 0.0))
            if key > best_key:
                best, best_key = (gl, gr), key
    return 1, best[0], best[1]


class Window:
    """The dynamic window of one Navigator: its settings, checked and packed once, and
    the call a frame (the compiled twin, or this reference with ``engine="reference"``).

    ``horizon`` (s) and ``steps`` the rollouts'; ``margin`` (m) added to the contact of
    two robots' discs; ``walls`` (s) how soon leaving the field is a contact.
    """

    def __init__(self, robot, field_size: Sequence[float], *, horizon: float = 0.6,
                 steps: int = 24, margin: float = 0.01, walls: float = 0.2,
                 engine: str = "auto"):
        self.horizon = checks.number(horizon, "safety_s", gt=0.0, le=10.0)
        count = checks.number(steps, "safety_steps", ge=1, le=1000)
        if count != int(count):
            raise ScenarioError(f"expected a whole number of steps (got {checks.show(steps)})",
                                key="safety_steps")
        self.steps = int(count)
        self.margin = checks.number(margin, "safety_margin", ge=0.0, le=1.0)
        self.walls = checks.number(walls, "safety_walls_s", ge=0.0, le=10.0)
        self.engine = "reference" if check_engine(engine) == "reference" else "kernel"
        contact = 2.0 * robot.reach + self.margin
        length, width = field_size
        # An obstacle farther than this cannot come within contact inside the horizon.
        reach = contact + 2.0 * robot.max_speed * self.horizon
        self.params = (self.horizon, float(self.steps), robot.max_accel, robot.track,
                       robot.max_speed, contact, robot.half, self.walls, robot.half,
                       length - robot.half, robot.half, width - robot.half, length, width,
                       reach, ROOM_CAP)
        self._kernel: Callable | None = None

    def wheels(self, x: float, y: float, theta: float, left: float, right: float,
               want_left: float, want_right: float, dx: float, dy: float,
               centres: list[float], velocities: list[float], ball) -> tuple[float, float]:
        """The wanted wheels, or the window's safe pair where they would run into a robot
        or the walls (``safe_wheels``); (left, right) are the present ones."""
        if self.engine == "reference":
            _, want_left, want_right = safe_wheels(x, y, theta, left, right, want_left,
                                                   want_right, dx, dy, centres, velocities,
                                                   self.params, ball)
            return want_left, want_right
        kernel = self._kernel
        if kernel is None:
            kernel = self._kernel = compiled("window").safe_wheels
            self._params = np.array(self.params, dtype=np.float64)
            self._levels = np.array(LEVELS, dtype=np.float64)
        _, want_left, want_right = kernel(
            x, y, theta, left, right, want_left, want_right, dx, dy,
            np.array(centres, dtype=np.float64).reshape(-1, 2),
            np.array(velocities, dtype=np.float64).reshape(-1, 2), self._params,
            np.array(ball, dtype=np.float64), self._levels)
        return want_left, want_right
