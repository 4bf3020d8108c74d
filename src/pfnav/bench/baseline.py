"""The honest baseline of the speed benchmark: the paper's planner as a plain pure-Python
scalar loop (the ``math`` module only, no NumPy), doing the work the compiled kernel
does, with the step API's pieces (``planners/step.py``: plain floats and ``math``).

Each step: the goal test, F = −∇U with U = ½ ξ ‖q − q_g‖² + Σ ½ η (1/d − 1/d0)² (eq. 2–4;
the centre or body distance, the MIN_DISTANCE floor, walls when on), the normalised step
q += δ F/‖F‖ (eq. 6), the chord heading, the collision test (the footprint's corners
against the walls, the footprint against each body past a bounding-disc broad phase),
the stuck window, and the path's length and smallest footprint gap (measured exactly
where a bounding-disc bound says it may set a new minimum). It is written for clarity and
checked against the NumPy reference in the tests; the benchmark times it beside the
reference and the kernel.
"""

from __future__ import annotations

import math

from pfnav.fields.repulsive import barrier_slope
from pfnav.planners.step import DEFAULT_DETECTOR, ChordHeading, Goal, step

_OUTCOMES = ("reached", "local_minimum", "collision", "step_limit")


def _bodies(scenario):
    out = []
    for o in scenario.obstacles:
        half = 0.0 if o.shape == "point" else 0.5 * o.size
        square = o.shape == "square"
        out.append((o.center[0], o.center[1], square, half, math.cos(o.angle),
                    math.sin(o.angle), half * math.sqrt(2.0) if square else half))
    return out


def _box(px, py, half):
    ax = abs(px) - half
    ay = abs(py) - half
    return math.hypot(max(ax, 0.0), max(ay, 0.0)) + min(max(ax, ay), 0.0)


def _box_grad(px, py, half):
    ax = abs(px) - half
    ay = abs(py) - half
    ox, oy = max(ax, 0.0), max(ay, 0.0)
    outside = math.hypot(ox, oy)
    sx = -1.0 if px < 0.0 else 1.0
    sy = -1.0 if py < 0.0 else 1.0
    if outside > 0.0:
        return outside + min(max(ax, ay), 0.0), ox * sx / outside, oy * sy / outside
    if ax >= ay:
        return min(max(ax, ay), 0.0), sx, 0.0
    return min(max(ax, ay), 0.0), 0.0, sy


def _gap(x, y, rc, rs, rh, body):
    cx, cy, square, h, oc, os_, _ = body
    vx, vy = cx - x, cy - y
    if not square:
        return _box(rc * vx + rs * vy, -rs * vx + rc * vy, rh) - h
    ca = abs(rc * oc + rs * os_)
    sa = abs(rs * oc - rc * os_)
    sep = max(abs(rc * vx + rs * vy) - rh - h * (ca + sa),
              abs(-rs * vx + rc * vy) - rh - h * (sa + ca),
              abs(oc * vx + os_ * vy) - h - rh * (ca + sa),
              abs(-os_ * vx + oc * vy) - h - rh * (sa + ca))
    if not sep > 0.0:
        return sep
    best = math.inf
    for ux, uy in ((1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)):
        px = x + rh * (rc * ux - rs * uy) - cx
        py = y + rh * (rs * ux + rc * uy) - cy
        best = min(best, _box(oc * px + os_ * py, -os_ * px + oc * py, h))
        px = cx + h * (oc * ux - os_ * uy) - x
        py = cy + h * (os_ * ux + oc * uy) - y
        best = min(best, _box(rc * px + rs * py, -rs * px + rc * py, rh))
    return best


def descend_python(scenario) -> tuple[list, str, float, float]:
    """The scenario's descent. Returns (poses [(x, y, θ), ...], outcome, length,
    smallest footprint gap (inf without obstacles))."""
    p = scenario.params
    bodies = _bodies(scenario)
    body = scenario.distance == "body"
    offset = scenario.robot_reach if body else 0.0
    walls = scenario.walls
    length_f, width_f = scenario.field_size
    rh = 0.5 * scenario.robot_size
    reach = rh * math.sqrt(2.0)
    xi, eta, d0, delta = p.xi, p.eta, p.d0, p.delta
    gx_, gy_ = scenario.goal
    goal = Goal(gx_, gy_, scenario.tolerance)

    x, y, th = scenario.start
    heading = ChordHeading(x, y, th, delta, capacity=None)
    progress = DEFAULT_DETECTOR.tracker(x, y, delta)
    path = [(x, y, th)]
    rc, rs = math.cos(th), math.sin(th)
    best = math.inf
    outcome = "step_limit"
    length = 0.0
    i = 0
    while True:
        hit = None
        if min(x, length_f - x, y, width_f - y) <= reach * (1.0 + 1e-9):
            for ux, uy in ((1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)):
                px = x + rh * (rc * ux - rs * uy)
                py = y + rh * (rs * ux + rc * uy)
                if min(px, length_f - px, py, width_f - py) < 0.0:
                    hit = -1
        for j, b in enumerate(bodies):
            r = math.hypot(b[0] - x, b[1] - y)
            broad = r < b[6] + reach
            if broad or r - b[6] - reach < best:
                g = _gap(x, y, rc, rs, rh, b)
                best = min(best, g)
                if broad and g < 0.0 and hit is None:
                    hit = j
        if i > 0:
            if hit is not None:
                outcome = "collision"
                break
            if progress.push(x, y):
                outcome = "local_minimum"
                break
        if goal.reached(x, y):
            outcome = "reached"
            break
        if i == scenario.max_steps:
            break
        gx = xi * (x - gx_)
        gy = xi * (y - gy_)
        sx = sy = 0.0
        for cx, cy, square, h, oc, os_, _ in bodies:
            vx, vy = x - cx, y - cy
            if body and square:
                d, lx, ly = _box_grad(oc * vx + os_ * vy, -os_ * vx + oc * vy, h)
                ux, uy = oc * lx - os_ * ly, os_ * lx + oc * ly
            else:
                r = math.sqrt(vx * vx + vy * vy)  # as NumPy's norm rounds it
                ux, uy = (vx / r, vy / r) if r > 0.0 else (0.0, 0.0)
                d = r - h if body else r
            s = barrier_slope(d - offset, eta, d0)
            sx += s * ux
            sy += s * uy
        gx, gy = gx + sx, gy + sy
        if walls is not None:
            gx += barrier_slope(x - offset, walls.eta, walls.d0) \
                - barrier_slope(length_f - x - offset, walls.eta, walls.d0)
            gy += barrier_slope(y - offset, walls.eta, walls.d0) \
                - barrier_slope(width_f - y - offset, walls.eta, walls.d0)
        moved = step(x, y, -gx, -gy, delta)
        if moved is None:
            outcome = "local_minimum"
            break
        nx, ny = moved
        length += math.hypot(nx - x, ny - y)
        x, y = nx, ny
        i += 1
        turned = heading.push(x, y)
        if turned != th:
            th = turned
            rc, rs = math.cos(th), math.sin(th)
        path.append((x, y, th))
    return path, outcome, length, best
