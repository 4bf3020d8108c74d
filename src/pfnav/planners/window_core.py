"""The dynamic window's rollout and choice (``robot/safety.py``), written once.

One source for both engines: plain Python in the subset numba compiles (scalars, arrays
indexed by the slot names of ``planners/window_slots.py``, module-level integers and
floats that numba takes as constants). ``robot/safety.py`` runs these functions as they
are under ``engine="reference"``; ``compiled/window.py`` compiles these very functions
(``compiled.window.safe_wheels.py_func is safe_wheels``), so the two engines cannot drift
apart, and a test holds the compiled code to the Python's bits.

Here, below both, as the slot names are: the robot layer runs it and the compiled
package compiles it, and the compiled package imports nothing from ``robot``. Nothing
here imports numba.

``params`` is a Window's (``safety.Window.params``, as an array or a tuple); ``ball`` is
(x, y, vx, vy, touch, meet); the other robots come as (M, 2) arrays of centres and
velocities, of which a rollout looks at the first ``n``.
"""

from __future__ import annotations

import math

import numpy as np

from pfnav.planners.window_slots import (
    ACCEL,
    CONTACT,
    HALF,
    HORIZON,
    LENGTH,
    REACH,
    ROOM_CAP,
    STEPS,
    TOP,
    TRACK,
    WALLS,
    WIDTH,
    X_HI,
    X_LO,
    Y_HI,
    Y_LO,
)

#: A rollout's end: no contact; the walls, later than ``walls`` s (a turn may still keep
#: the robot in); a contact.
NONE, SOFT, HARD = 0, 1, 2
#: How much the room to the nearest robot (m, up to ``room_cap``) weighs in a pair's
#: progress, and, among pairs that all meet a contact, in how late it comes (s per m).
ROOM_WEIGHT = 0.1
ROOM_TIEBREAK = 0.01
#: A contact within this many rollout steps that a pair cannot put off (every pair's is
#: that early) ranks by progress where the robot is held against a wall.
FIRST_STEPS = 1.5


def fold(p, lo, hi):
    """A coordinate moved on past an edge, reflected back inside [lo, hi]."""
    if p < lo:
        p = 2.0 * lo - p
    elif p > hi:
        p = 2.0 * hi - p
    return min(max(p, lo), hi)


def rollout(x, y, theta, left, right, goal_left, goal_right, others, speeds, n, params,
            ball):
    """Ours driven toward the wheel speeds (goal_left, goal_right) from (left, right), the
    first ``n`` others (rows of ``others``, at the velocities in ``speeds``) at theirs:
    (the time of the first contact, or inf; its kind, NONE, SOFT or HARD; the smallest
    centre distance to the others; the end point x, y).

    Each of ``params``' ``steps`` steps over the ``horizon``: the wheels ramp toward the
    goal at ``accel``, ours moves along its heading; out of the field (the square at its
    heading, unless it was already out: then only further out counts) is a contact,
    HARD within ``walls`` s, SOFT later; the ball within ``touch`` ends the run (``meet``)
    or is a contact; another robot (moved on at its velocity, bouncing off the bounds
    ``x_lo`` … ``y_hi``) within ``contact`` is a contact.
    """
    steps = int(params[STEPS])
    dt = params[HORIZON] / steps
    change = params[ACCEL] * dt
    track = params[TRACK]
    contact = params[CONTACT]
    half = params[HALF]
    walls = params[WALLS]
    x_lo = params[X_LO]
    x_hi = params[X_HI]
    y_lo = params[Y_LO]
    y_hi = params[Y_HI]
    length = params[LENGTH]
    width = params[WIDTH]
    bx, by, bvx, bvy, touch, meet = ball[0], ball[1], ball[2], ball[3], ball[4], ball[5]
    touch2 = touch * touch
    contact2 = contact * contact
    nearest = math.inf
    # Already beyond a wall line (in a goal's pocket): only going further out counts.
    e0 = half * (abs(math.cos(theta)) + abs(math.sin(theta)))
    out0 = max(0.0, e0 - x, e0 - y, x - length + e0, y - width + e0)
    for i in range(1, steps + 1):
        dl = goal_left - left
        dr = goal_right - right
        big = max(abs(dl), abs(dr))
        if big > change:
            dl = dl * change / big
            dr = dr * change / big
        left += dl
        right += dr
        v = 0.5 * (left + right)
        theta += (right - left) / track * dt
        c = math.cos(theta)
        s = math.sin(theta)
        x += v * dt * c
        y += v * dt * s
        t = i * dt
        extent = half * (abs(c) + abs(s))
        if max(extent - x, extent - y, x - length + extent, y - width + extent) > out0:
            # Out of the field: soon, a contact; later, one that a turn may still avoid.
            return t, (HARD if t <= walls else SOFT), math.sqrt(nearest), x, y
        ex = bx + bvx * t - x
        ey = by + bvy * t - y
        if ex * ex + ey * ey <= touch2:  # at the ball: the run's end, or a contact
            if meet > 0.0:
                return math.inf, NONE, math.sqrt(nearest), x, y
            return t, HARD, math.sqrt(nearest), x, y
        for k in range(n):
            ox = fold(others[k, 0] + speeds[k, 0] * t, x_lo, x_hi)
            oy = fold(others[k, 1] + speeds[k, 1] * t, y_lo, y_hi)
            d2 = (ox - x) * (ox - x) + (oy - y) * (oy - y)
            if d2 < nearest:
                nearest = d2
            if d2 < contact2:
                return t, HARD, math.sqrt(nearest), x, y
    return math.inf, NONE, math.sqrt(nearest), x, y


def rank(kind, t, progress, room, first, wall):
    """A rollout's rank, compared as (safe, when, score), the greater the better.

    Safe first (no contact over soft), the walls far off, by the most progress; else
    the latest contact, then room. A contact at the first step (within ``first`` s),
    which no pair puts off (a robot held against a wall), ranks by progress: off the
    wall the way the field leads, not on into it.
    """
    if kind != HARD:
        return 2 - kind, -math.inf, progress
    if t <= first and wall:
        return 0, t, progress
    return 0, t + ROOM_TIEBREAK * room, 0.0


def safe_wheels(x, y, theta, left, right, want_left, want_right, dx, dy, centres, velocities,
                params, ball, levels):
    """(0, the wanted wheels) where they are safe over the horizon; else (1, the pair of
    the grid (``levels`` × ``levels`` of the top speed) to drive instead). (dx, dy) is
    the way the field leads; ``centres`` and ``velocities`` the other robots' ((M, 2));
    the ones farther than ``params``' reach on either axis are left out, the rest kept
    in order."""
    m = centres.shape[0]
    others = np.empty((m, 2))
    speeds = np.empty((m, 2))
    reach = params[REACH]
    n = 0
    for k in range(m):
        if abs(centres[k, 0] - x) < reach and abs(centres[k, 1] - y) < reach:
            others[n, 0] = centres[k, 0]
            others[n, 1] = centres[k, 1]
            speeds[n, 0] = velocities[k, 0]
            speeds[n, 1] = velocities[k, 1]
            n += 1
    _, kind, _, _, _ = rollout(x, y, theta, left, right, want_left, want_right, others,
                               speeds, n, params, ball)
    if kind != HARD:
        return 0, want_left, want_right
    norm = math.sqrt(dx * dx + dy * dy)
    ux = dx / norm if norm > 0.0 else 0.0
    uy = dy / norm if norm > 0.0 else 0.0
    top = params[TOP]
    first = FIRST_STEPS * params[HORIZON] / params[STEPS]
    length = params[LENGTH]
    width = params[WIDTH]
    reach_self = params[HALF] * math.sqrt(2.0)
    best_l = 0.0
    best_r = 0.0
    best_safe = -1
    best_t = -math.inf
    best_score = -math.inf
    for a in levels:
        for b in levels:
            gl = a * top
            gr = b * top
            t, kind, near, ex, ey = rollout(x, y, theta, left, right, gl, gr, others,
                                            speeds, n, params, ball)
            room = min(near, params[ROOM_CAP])
            progress = (ex - x) * ux + (ey - y) * uy + ROOM_WEIGHT * room
            wall = min(ex, ey, length - ex, width - ey) < reach_self
            safe, when, score = rank(kind, t, progress, room, first, wall)
            if safe > best_safe or (safe == best_safe and (
                    when > best_t or (when == best_t and score > best_score))):
                best_safe, best_t, best_score, best_l, best_r = safe, when, score, gl, gr
    return 1, best_l, best_r
