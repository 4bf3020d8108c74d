"""The dynamic window's twin (``robot/safety.py``): the same rollouts and the same choice,
compiled, so that a Navigator among moving robots stays cheap enough for a team at 60 Hz.

``params`` packs what a Navigator fixes at construction, read by the slot names of
``planners/window_slots.py`` (as ``safety.rollout`` reads it); ``ball`` is (x, y, vx, vy,
touch, meet); the obstacles come as (M, 2) arrays.
"""

from __future__ import annotations

import math

import numba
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


@numba.njit(cache=True, error_model="numpy", inline="always")
def _fold(p, lo, hi):
    if p < lo:
        p = 2.0 * lo - p
    elif p > hi:
        p = 2.0 * hi - p
    return min(max(p, lo), hi)


@numba.njit(cache=True, error_model="numpy")
def rollout(x, y, theta, left, right, goal_left, goal_right, others, speeds, n, params,
            ball):
    """``safety.rollout`` on the first ``n`` obstacles of ``others``/``speeds`` ((M, 2))."""
    steps = int(params[STEPS])
    dt = params[HORIZON] / steps
    change = params[ACCEL] * dt
    track, contact, half, walls = params[TRACK], params[CONTACT], params[HALF], params[WALLS]
    x_lo, x_hi, y_lo, y_hi = params[X_LO], params[X_HI], params[Y_LO], params[Y_HI]
    length, width = params[LENGTH], params[WIDTH]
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
            return t, (2 if t <= walls else 1), math.sqrt(nearest), x, y
        ex = bx + bvx * t - x
        ey = by + bvy * t - y
        if ex * ex + ey * ey <= touch2:
            if meet > 0.0:
                return math.inf, 0, math.sqrt(nearest), x, y
            return t, 2, math.sqrt(nearest), x, y
        for k in range(n):
            ox = _fold(others[k, 0] + speeds[k, 0] * t, x_lo, x_hi)
            oy = _fold(others[k, 1] + speeds[k, 1] * t, y_lo, y_hi)
            d2 = (ox - x) * (ox - x) + (oy - y) * (oy - y)
            if d2 < nearest:
                nearest = d2
            if d2 < contact2:
                return t, 2, math.sqrt(nearest), x, y
    return math.inf, 0, math.sqrt(nearest), x, y


@numba.njit(cache=True, error_model="numpy")
def safe_wheels(x, y, theta, left, right, want_left, want_right, dx, dy, centres, velocities,
                params, ball, levels):
    """``safety.safe_wheels`` (the obstacles within ``params``' reach kept, in order):
    (changed, left, right); changed 0 where the wanted wheels are safe."""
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
    if kind != 2:
        return 0, want_left, want_right
    norm = math.sqrt(dx * dx + dy * dy)
    ux = dx / norm if norm > 0.0 else 0.0
    uy = dy / norm if norm > 0.0 else 0.0
    top = params[TOP]
    first = 1.5 * params[HORIZON] / params[STEPS]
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
            score = (ex - x) * ux + (ey - y) * uy + 0.1 * room
            safe = 2 - kind if kind != 2 else 0
            when = -math.inf
            if kind == 2:
                when = t
                if t > first or min(ex, ey, length - ex, width - ey) >= reach_self:
                    when = t + 0.01 * room
                    score = 0.0
            if safe > best_safe or (safe == best_safe and (
                    when > best_t or (when == best_t and score > best_score))):
                best_safe, best_t, best_score, best_l, best_r = safe, when, score, gl, gr
    return 1, best_l, best_r
