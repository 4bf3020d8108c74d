"""The geometry of ``pfnav/geometry.py`` compiled, one point at a time.

The scalar forms of ``box_sdf``, ``footprint_gaps`` and ``wall_gap`` for the compiled
loops, and two array twins: :func:`pose_gaps` (``geometry.pose_gaps``) and
:func:`grid_body_distances` (``geometry.grid_body_distances``), equal to their
references (to rounding, and to the bit where said).

Why two sources remain: the references (``pfnav/geometry.py``) are NumPy broadcasts over
every pose and body at once, the readable geometry that the fields and ``World`` use in
production; these loops are another algorithm (the separating-axis test from the
centres, a vertex search), not those broadcasts compiled, so a ``py_func`` of them would
neither read as the geometry nor give the reference's bits where they differ by an ulp.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from pfnav.geometry import SQUARE
from pfnav.planners.compiled.layout import COS, CX, CY, HALF, KIND, SIN, array_rows

# Geometry, one point at a time (the scalar forms of geometry.py). Helpers take scalars
# only: an array passed into a helper costs an atomic reference count in the hot loop.


@numba.njit(cache=True, error_model="numpy", inline="always")
def box_sdf(px, py, half):
    """Signed distance from (px, py), in the box's frame, to the box [−h, h]², and ∇."""
    ax = abs(px) - half
    ay = abs(py) - half
    ox = max(ax, 0.0)
    oy = max(ay, 0.0)
    outside = math.hypot(ox, oy)
    inside = min(max(ax, ay), 0.0)
    sx = -1.0 if px < 0.0 else 1.0
    sy = -1.0 if py < 0.0 else 1.0
    if outside > 0.0:
        gx = ox * sx / outside
        gy = oy * sy / outside
    elif ax >= ay:
        gx, gy = sx, 0.0
    else:
        gx, gy = 0.0, sy
    return outside + inside, gx, gy


@numba.njit(cache=True, error_model="numpy", inline="always")
def box_value(px, py, half):
    """The value of ``box_sdf`` alone (√(ox² + oy²) for NumPy's hypot: equal to an ulp,
    and several times cheaper than libm's)."""
    ax = abs(px) - half
    ay = abs(py) - half
    ox = max(ax, 0.0)
    oy = max(ay, 0.0)
    return math.sqrt(ox * ox + oy * oy) + min(max(ax, ay), 0.0)


@numba.njit(cache=True, error_model="numpy", inline="always")
def box_gap2(px, py, half):
    """The squared distance from (px, py), outside the box [−h, h]² of its frame, to it."""
    ox = max(abs(px) - half, 0.0)
    oy = max(abs(py) - half, 0.0)
    return ox * ox + oy * oy


@numba.njit(cache=True, error_model="numpy", inline="always")
def square_frames(vx, vy, rc, rs, rh, h, oc, os_):
    """For the robot's square (half side rh, heading (rc, rs)) and a square body (half side
    h, axes (oc, os_)) whose centre is (vx, vy) from the robot's: the separating-axis
    value (the distance apart along the best of the four axes, or minus the overlap),
    the body's centre in the robot's frame, the robot's centre in the body's, and the
    robot's heading in the body's frame (cos and sin of θ − φ)."""
    lx = rc * vx + rs * vy
    ly = -rs * vx + rc * vy
    cr = rc * oc + rs * os_
    sr = rs * oc - rc * os_
    bx = -(oc * vx + os_ * vy)
    by = os_ * vx - oc * vy
    spread = abs(cr) + abs(sr)
    sep = max(abs(lx) - rh - h * spread, abs(ly) - rh - h * spread)
    sep = max(sep, abs(bx) - h - rh * spread, abs(by) - h - rh * spread)
    return sep, lx, ly, bx, by, cr, sr


@numba.njit(cache=True, error_model="numpy", inline="always")
def square_apart(sep, lx, ly, bx, by, cr, sr, rh, h):
    """The gap of two squares from ``square_frames``: where they are apart, the nearest
    vertex of either to the other (each square's vertices in the other's frame are its
    centre ± a ± b, a and b its turned half sides); else ``sep``. No branch."""
    ax = rh * cr
    ay = rh * sr
    d2 = min(box_gap2(bx + ax - ay, by + ay + ax, h), box_gap2(bx - ax - ay, by - ay + ax, h),
             box_gap2(bx - ax + ay, by - ay - ax, h), box_gap2(bx + ax + ay, by + ay - ax, h))
    ax = h * cr
    ay = -h * sr
    d2 = min(d2, box_gap2(lx + ax - ay, ly + ay + ax, rh),
             box_gap2(lx - ax - ay, ly - ay + ax, rh),
             box_gap2(lx - ax + ay, ly - ay - ax, rh),
             box_gap2(lx + ax + ay, ly + ay - ax, rh))
    return math.sqrt(d2) if sep > 0.0 else sep


@numba.njit(cache=True, error_model="numpy")
def footprint_gap(x, y, rc, rs, rh, cx, cy, kind, h, oc, os_, best):
    """``footprint_gaps`` for one pose (x, y, cos θ, sin θ, half side rh) and one body
    (centre, kind, half size, cos φ, sin φ): the distance apart, or minus the overlap.
    For a square body, a value of at least ``best`` may be the separating-axis distance,
    a lower bound of the gap, instead of the gap; ``best = 0`` still tells an overlap
    from none."""
    vx = cx - x
    vy = cy - y
    if kind != SQUARE:
        return box_value(rc * vx + rs * vy, -rs * vx + rc * vy, rh) - h
    sep, lx, ly, bx, by, cr, sr = square_frames(vx, vy, rc, rs, rh, h, oc, os_)
    if sep >= best:  # the bound is enough
        return sep
    return square_apart(sep, lx, ly, bx, by, cr, sr, rh, h)


@numba.njit(cache=True, error_model="numpy")
def wall_gap(x, y, rc, rs, rh, length, width):
    """How far inside the field the footprint at (x, y, heading (rc, rs)) stays."""
    best = math.inf
    for k in range(4):
        ux = rh if k == 0 or k == 3 else -rh
        uy = rh if k < 2 else -rh
        px = x + rc * ux - rs * uy
        py = y + rs * ux + rc * uy
        best = min(best, px, length - px, py, width - py)
    return best


@numba.njit(cache=True, error_model="numpy")
def _pose_min_gaps(poses, wob, rh, smallest, first):
    """For each pose, the smallest gap to a body of ``wob`` and the first body overlapped
    (-1: none), into ``smallest`` and ``first``: memory grows with the poses only."""
    for i in range(poses.shape[0]):
        rc = math.cos(poses[i, 2])
        rs = math.sin(poses[i, 2])
        best = math.inf
        hit = -1
        for j in range(wob.shape[0]):
            g = footprint_gap(poses[i, 0], poses[i, 1], rc, rs, rh, wob[j, CX], wob[j, CY],
                              wob[j, KIND], wob[j, HALF], wob[j, COS], wob[j, SIN], math.inf)
            if g < best:
                best = g
            if hit < 0 and g < 0.0:
                hit = j
        smallest[i] = best
        first[i] = hit


def pose_gaps(poses: np.ndarray, robot_half: float, obstacles) -> tuple[np.ndarray, np.ndarray]:
    """What ``geometry.pose_gaps`` gives, compiled: per pose the smallest gap and the first
    body overlapped (-1: none)."""
    poses = np.ascontiguousarray(poses, dtype=float).reshape(-1, 3)
    smallest = np.full(len(poses), np.inf)
    first = np.full(len(poses), -1, dtype=np.int64)
    if len(obstacles):
        _pose_min_gaps(poses, array_rows(obstacles, -1), float(robot_half), smallest, first)
    return smallest, first


@numba.njit(cache=True, error_model="numpy")
def _grid_body_distances(x, y, wob, out):
    """``geometry.body_distance``'s distances at the nodes (x[i], y[j]) to each body (rows
    of ``wob``), into ``out`` ``(nx, ny, M)``: the same operations (hypot for a box's
    outside, as NumPy's), so the same bits."""
    for i in range(x.shape[0]):
        for j in range(y.shape[0]):
            for k in range(wob.shape[0]):
                vx = x[i] - wob[k, CX]
                vy = y[j] - wob[k, CY]
                half = wob[k, HALF]
                if wob[k, KIND] == SQUARE:
                    oc = wob[k, COS]
                    os_ = wob[k, SIN]
                    ax = abs(oc * vx + os_ * vy) - half
                    ay = abs(-os_ * vx + oc * vy) - half
                    out[i, j, k] = (math.hypot(max(ax, 0.0), max(ay, 0.0))
                                    + min(max(ax, ay), 0.0))
                else:
                    out[i, j, k] = math.sqrt(vx * vx + vy * vy) - half


def grid_body_distances(obstacles, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """What ``geometry.body_distance(obstacles, xy)[0]`` gives on the grid of nodes
    ``xy[i, j] = (x[i], y[j])``, ``(nx, ny, M)``, compiled and without the gradients."""
    out = np.empty((len(x), len(y), len(obstacles)))
    _grid_body_distances(np.asarray(x, dtype=float), np.asarray(y, dtype=float),
                         array_rows(obstacles, -1), out)
    return out
