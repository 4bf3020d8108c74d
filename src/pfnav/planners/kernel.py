"""The compiled descent: the reference loop of ``descent.py`` in numba, for the built-in terms.

It does what :func:`pfnav.planners.descent.descend` does, step for step,

    q_{i+1} = q_i + δ · F(q_i) / ‖F(q_i)‖,   F = −∇U,   U = Σ_terms U_t     (eq. 1, 5, 6)

with the same goal test, the same chord heading (a chord of fixed length), the same
collision test and the same stuck window, for fields that are sums of :class:`Attractive`
(eq. 2), :class:`Repulsive` (eq. 3–4, ``center`` or ``body`` distance, point / disc /
square bodies, the ``MIN_DISTANCE`` floor) and :class:`Walls` terms, in any order and
number. It also measures the path's length and its smallest footprint-to-obstacle gap,
equal to ``World.clearance(path).min()``, after the loop: it skips the poses too far
from each body to matter and measures the rest in vectorised runs.

Same path, not merely a close one: where the path chatters along a d0 boundary the descent
is chaotic, and a last-bit difference in the force grows to millimetres within a hundred
steps. So the force is computed with the reference's own operations in its order (the
same square roots and divisions, obstacles summed in index order); the geometry
of collisions and clearance, which does not feed back into the path, is free to be
cheaper (the separating-axis test from the centres, the heading's cos and sin from the
chord, θ itself by one vectorised atan2 after the loop).

Cost. A term only feels obstacles within its influence radius R (``center``: d0 about the
centre; ``body``: d0 + offset + the body's bounding radius), and a collision is only
possible within the broad-phase radius (the two bounding radii). Past a few dozen
obstacles both queries read neighbour lists: the obstacles within R + margin of where
the list was gathered, from a uniform grid built once per plan, and gathered again once
the robot has moved the margin away (every few dozen steps), so a step costs what the
obstacles near the robot cost. Wherever every body and wall is out of reach by a slack
s, the next s / δ poses skip the collision test.

A scenario is first packed into flat arrays (:class:`Problem`); the kernel reads nothing
else. Anything it cannot represent is refused by :func:`pack_field` (returns None), and
the caller falls back to the reference.
"""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass

import numba
import numpy as np

from pfnav.fields import Attractive, Repulsive, Walls
from pfnav.fields.repulsive import MIN_DISTANCE
from pfnav.geometry import POINT, SHAPES, SQUARE
from pfnav.planners.descent import HEADING_CHORD
from pfnav.planners.minima import DEFAULT_DETECTOR, ProgressWindow

#: Term codes in ``Problem.term_kind``.
ATTRACTIVE, REPULSIVE, WALLS = 0, 1, 2
#: Outcome codes the kernel returns; OVERFLOW only when a fixed buffer (batch) is full.
REACHED, LOCAL_MINIMUM, COLLISION, STEP_LIMIT, OVERFLOW = 0, 1, 2, 3, 4
#: No collision.
NO_HIT = -2
#: Up to this many obstacles a plain loop beats a grid.
GRID_MIN_OBSTACLES = 32
#: Obstacles per grid cell, on average, at most (cells are queried only to gather the
#: neighbour lists, every few dozen steps).
GRID_LOAD = 4.0
#: Extra radius, beyond the collision broad phase, the clearance query looks at; a
#: clearance found below it is exact, one above it is checked against every obstacle.
CLEARANCE_MARGIN = 0.15

# Columns of the obstacle rows.
_CX, _CY, _KIND, _HALF, _COS, _SIN, _BOUND, _TERM = range(8)
# Entries of Problem.scalars that Python reads.
THETA, MAX_STEPS = 6, 11
SCALARS = 14


@dataclass(frozen=True, eq=False)
class Problem:
    """A descent as flat arrays, the kernel's only input.

    ``terms`` is ``(T, 6)``: attractive ``[ξ, gx, gy, 0, 0, 0]``; repulsive
    ``[η, d0, distance (0 centre, 1 body), offset, first, end]`` (a range of rows of
    ``field_obstacles``); walls ``[η, d0, L, W, offset, 0]``. Obstacle rows are
    ``[cx, cy, kind, half, cos, sin, bounding radius, term]`` (the kernel reads the term
    of the field's rows only; where the field's obstacles are the world's, one array is
    both). ``scalars`` is
    ``[L, W, robot half side, 1 if the field's obstacles are the world's, start x, y, θ,
    goal x, y, δ, tolerance, max_steps, window, ratio]``.
    """

    term_kind: np.ndarray  # (T,) int64
    terms: np.ndarray  # (T, 6)
    field_obstacles: np.ndarray  # (M, 8)
    world_obstacles: np.ndarray  # (K, 8)
    scalars: np.ndarray  # (14,)

    def args(self):
        return (self.term_kind, self.terms, self.field_obstacles, self.world_obstacles,
                self.scalars)

    @property
    def max_steps(self) -> int:
        return int(self.scalars[MAX_STEPS])

    @property
    def start_theta(self) -> float:
        return float(self.scalars[THETA])


# ---------------------------------------------------------------------------------------
# Packing


def _array_rows(arrays, term: int) -> np.ndarray:
    m = len(arrays)
    out = np.empty((m, 8))
    out[:, 0:2] = arrays.centers
    out[:, _KIND] = arrays.kinds
    out[:, _HALF] = arrays.half
    out[:, _COS] = arrays.cos
    out[:, _SIN] = arrays.sin
    out[:, _BOUND] = arrays.bounding_radius
    out[:, _TERM] = term
    return out


_ROOT2 = math.sqrt(2.0)


def _obstacle_rows(obstacles, term: float, flat: list | None = None) -> np.ndarray | None:
    """Rows ``(M, 8)`` for a sequence of Obstacles (the same ``math`` calls for one
    scenario and for many, so that plan and plan_many see the same bits). With ``flat``,
    the values are appended to it instead, row after row, and None is returned."""
    out = [] if flat is None else flat
    extend = out.extend
    cos, sin = math.cos, math.sin
    for o in obstacles:
        kind = SHAPES[o.shape]
        half = 0.0 if kind == POINT else 0.5 * o.size
        c = o.center
        extend((c[0], c[1], kind, half, cos(o.angle), sin(o.angle),
                half * _ROOT2 if kind == SQUARE else half, term))
    if flat is None:
        return np.array(out, dtype=float).reshape(-1, 8)
    return None


def _terms(s, goal):
    """The scenario's terms in ``Scenario.potential``'s order: kinds and parameter rows."""
    p = s.params
    body = s.distance == "body"
    offset = s.robot_reach if body else 0.0
    kinds = [ATTRACTIVE]
    terms = [(p.xi, goal[0], goal[1], 0.0, 0.0, 0.0)]
    if s.obstacles:
        kinds.append(REPULSIVE)
        terms.append((p.eta, p.d0, 1.0 if body else 0.0, offset, 0.0, float(len(s.obstacles))))
    if s.walls is not None:
        kinds.append(WALLS)
        terms.append((s.walls.eta, s.walls.d0, s.field_size[0], s.field_size[1], offset, 0.0))
    return kinds, terms


def _scalars(s, start, goal, detector) -> tuple:
    # The field's obstacles are the world's (1.0: one grid serves both).
    return (s.field_size[0], s.field_size[1], 0.5 * s.robot_size, 1.0, start[0], start[1],
            start[2], goal[0], goal[1], s.params.delta, s.tolerance, s.max_steps,
            detector.window, detector.ratio)


def pack_scenarios(scenarios, detector: ProgressWindow | None = None):
    """Every scenario's own descent (``scenario.potential()`` in ``scenario.world()``),
    packed straight from its obstacles, without building the NumPy field objects, and
    concatenated. Returns ``(offsets, arrays)``: scenario k owns rows
    ``offsets[k, 0]:offsets[k, 1]`` of the term arrays, ``offsets[k, 2]:offsets[k, 3]`` of
    the field obstacles, ``offsets[k, 4]:offsets[k, 5]`` of the world's, and row k of the
    others; term ranges and term indices count from its own first row.

    It must stay what :func:`pack_field` gives for ``scenario.potential()`` and
    ``scenario.world()``; a test holds the two together.
    """
    detector = detector or DEFAULT_DETECTOR
    n = len(scenarios)
    counts = np.array([len(s.obstacles) for s in scenarios], dtype=np.int64)
    # The repulsive term follows the attractive one (term 1), and the field's obstacles
    # are the world's: one array serves both.
    flat: list = []
    for s in scenarios:
        _obstacle_rows(s.obstacles, 1.0, flat)
    rows = np.array(flat, dtype=float).reshape(-1, 8)
    kinds, terms, per = [], [], np.zeros(n, dtype=np.int64)
    scal = []
    for k, s in enumerate(scenarios):
        kk, tt = _terms(s, s.goal)
        kinds += kk
        terms += tt
        per[k] = len(kk)
        scal.append(_scalars(s, s.start, s.goal, detector))
    scal = np.array(scal, dtype=float).reshape(-1, SCALARS)
    offsets = np.empty((n, 6), dtype=np.int64)
    t_end = np.cumsum(per)
    o_end = np.cumsum(counts)
    offsets[:, 1] = t_end
    offsets[:, 0] = t_end - per
    offsets[:, 3] = offsets[:, 5] = o_end
    offsets[:, 2] = offsets[:, 4] = o_end - counts
    arrays = (np.array(kinds, dtype=np.int64), np.array(terms, dtype=float).reshape(-1, 6),
              rows, rows, scal)
    return offsets, arrays


def pack_scenario(scenario, goal=None, start=None, detector: ProgressWindow | None = None
                  ) -> Problem:
    """One scenario's descent (to ``goal`` from ``start``, its own by default), packed as
    :func:`pack_scenarios` packs many (a test holds the two together), with fewer NumPy
    calls: this is most of ``plan``'s own overhead."""
    goal = scenario.goal if goal is None else goal
    start = scenario.start if start is None else start
    kinds, terms = _terms(scenario, goal)
    rows = _obstacle_rows(scenario.obstacles, 1.0)  # the field's are the world's
    return Problem(np.array(kinds, dtype=np.int64), np.array(terms, dtype=float), rows, rows,
                   np.array(_scalars(scenario, start, goal, detector or DEFAULT_DETECTOR)))


def pack_field(field, start, goal, *, delta, tolerance, max_steps, world,
               detector: ProgressWindow) -> Problem | None:
    """The arguments of ``descend()`` packed for the kernel, or None where it cannot run
    them: a term of another type (a subclass counts as another type: it may change the
    gradient), an unknown distance mode, or a detector that is not a ProgressWindow."""
    if type(detector) is not ProgressWindow:
        return None
    kinds, terms, blocks = [], [], []
    first = 0
    for t, term in enumerate(field.terms()):
        kind = type(term)
        if kind is Attractive:
            kinds.append(ATTRACTIVE)
            terms.append((term.xi, term.goal[0], term.goal[1], 0.0, 0.0, 0.0))
        elif kind is Repulsive:
            if term.distance not in ("center", "body"):
                return None
            rows = _array_rows(term.obstacles, t)
            kinds.append(REPULSIVE)
            terms.append((term.eta, term.d0, 1.0 if term.distance == "body" else 0.0,
                          term.offset, float(first), float(first + len(rows))))
            blocks.append(rows)
            first += len(rows)
        elif kind is Walls:
            kinds.append(WALLS)
            terms.append((term.eta, term.d0, term.size[0], term.size[1], term.offset, 0.0))
        else:
            return None
    field_rows = np.concatenate(blocks) if blocks else np.empty((0, 8))
    world_rows = _array_rows(world.obstacles, -1)
    shared = (len(field_rows) == len(world_rows)
              and np.array_equal(field_rows[:, :_TERM], world_rows[:, :_TERM]))
    if shared:  # one array for both, as pack_scenario gives
        world_rows = field_rows
    return Problem(
        np.array(kinds, dtype=np.int64), np.array(terms, dtype=float).reshape(-1, 6),
        field_rows, world_rows,
        np.array([world.size[0], world.size[1], world.robot_half, float(shared), start[0],
                  start[1], start[2], goal[0], goal[1], delta, tolerance, max_steps,
                  detector.window, detector.ratio], dtype=float))


# ---------------------------------------------------------------------------------------
# Geometry, one point at a time (the scalar forms of geometry.py). Helpers take scalars
# only: an array passed into a helper costs an atomic reference count in the hot loop.


@numba.njit(cache=True, error_model="numpy", inline="always")
def _box_sdf(px, py, half):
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
def _box_value(px, py, half):
    """The value of ``_box_sdf`` alone (√(ox² + oy²) for NumPy's hypot: equal to an ulp,
    and several times cheaper than libm's)."""
    ax = abs(px) - half
    ay = abs(py) - half
    ox = max(ax, 0.0)
    oy = max(ay, 0.0)
    return math.sqrt(ox * ox + oy * oy) + min(max(ax, ay), 0.0)


@numba.njit(cache=True, error_model="numpy", inline="always")
def _box_gap2(px, py, half):
    """The squared distance from (px, py), outside the box [−h, h]² of its frame, to it."""
    ox = max(abs(px) - half, 0.0)
    oy = max(abs(py) - half, 0.0)
    return ox * ox + oy * oy


@numba.njit(cache=True, error_model="numpy", inline="always")
def _square_frames(vx, vy, rc, rs, rh, h, oc, os_):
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
def _square_apart(sep, lx, ly, bx, by, cr, sr, rh, h):
    """The gap of two squares from ``_square_frames``: where they are apart, the nearest
    vertex of either to the other (each square's vertices in the other's frame are its
    centre ± a ± b, a and b its turned half sides); else ``sep``. No branch."""
    ax = rh * cr
    ay = rh * sr
    d2 = min(_box_gap2(bx + ax - ay, by + ay + ax, h), _box_gap2(bx - ax - ay, by - ay + ax, h),
             _box_gap2(bx - ax + ay, by - ay - ax, h), _box_gap2(bx + ax + ay, by + ay - ax, h))
    ax = h * cr
    ay = -h * sr
    d2 = min(d2, _box_gap2(lx + ax - ay, ly + ay + ax, rh),
             _box_gap2(lx - ax - ay, ly - ay + ax, rh),
             _box_gap2(lx - ax + ay, ly - ay - ax, rh),
             _box_gap2(lx + ax + ay, ly + ay - ax, rh))
    return math.sqrt(d2) if sep > 0.0 else sep


@numba.njit(cache=True, error_model="numpy")
def _footprint_gap(x, y, rc, rs, rh, cx, cy, kind, h, oc, os_, best):
    """``footprint_gaps`` for one pose (x, y, cos θ, sin θ, half side rh) and one body
    (centre, kind, half size, cos φ, sin φ): the distance apart, or minus the overlap.
    For a square body, a value of at least ``best`` may be the separating-axis distance,
    a lower bound of the gap, instead of the gap; ``best = 0`` still tells an overlap
    from none."""
    vx = cx - x
    vy = cy - y
    if kind != SQUARE:
        return _box_value(rc * vx + rs * vy, -rs * vx + rc * vy, rh) - h
    sep, lx, ly, bx, by, cr, sr = _square_frames(vx, vy, rc, rs, rh, h, oc, os_)
    if sep >= best:  # the bound is enough
        return sep
    return _square_apart(sep, lx, ly, bx, by, cr, sr, rh, h)


@numba.njit(cache=True, error_model="numpy")
def _wall_gap(x, y, rc, rs, rh, length, width):
    best = math.inf
    for k in range(4):
        ux = rh if k == 0 or k == 3 else -rh
        uy = rh if k < 2 else -rh
        px = x + rc * ux - rs * uy
        py = y + rs * ux + rc * uy
        best = min(best, px, length - px, py, width - py)
    return best


# ---------------------------------------------------------------------------------------
# The grid: obstacles bucketed by cell, built once per plan


@numba.njit(cache=True, error_model="numpy")
def _grid(ob, radius, use_grid):
    """Cells at least ``radius`` wide (and no more of them than one per GRID_LOAD
    obstacles) over the obstacle centres. Returns (x0, y0, 1 / cell width, nx, ny, the
    largest bounding radius), cell starts, items (obstacle indices, cell by cell).
    Without ``use_grid``: one cell that holds every obstacle in order, which the queries
    always visit."""
    m = ob.shape[0]
    widest = 0.0
    for j in range(m if m <= GRID_MIN_OBSTACLES or not use_grid else 0):
        widest = max(widest, ob[j, _BOUND])
    if m == 0 or not use_grid:
        starts = np.zeros(2, dtype=np.int64)
        starts[1] = m
        return np.array([0.0, 0.0, 1.0 / max(radius, 1e-9), 1.0, 1.0, widest]), starts, \
            np.arange(m).astype(np.int64)
    x0 = ob[0, _CX]
    y0 = ob[0, _CY]
    x1 = x0
    y1 = y0
    for j in range(m):  # one pass over the rows: they are many
        cx = ob[j, _CX]
        cy = ob[j, _CY]
        if cx < x0:
            x0 = cx
        if cx > x1:
            x1 = cx
        if cy < y0:
            y0 = cy
        if cy > y1:
            y1 = cy
        if ob[j, _BOUND] > widest:
            widest = ob[j, _BOUND]
    h = max(radius, 1e-9)
    area = max(x1 - x0, h) * max(y1 - y0, h)
    h = max(h, math.sqrt(area * GRID_LOAD / m))
    inv = 1.0 / h
    nx = int((x1 - x0) * inv) + 1
    ny = int((y1 - y0) * inv) + 1
    cell = np.empty(m, dtype=np.int64)
    starts = np.zeros(nx * ny + 1, dtype=np.int64)
    for j in range(m):
        # Offsets from the lower corner are ≥ 0: truncation is _span's floor.
        ix = min(int((ob[j, _CX] - x0) * inv), nx - 1)
        iy = min(int((ob[j, _CY] - y0) * inv), ny - 1)
        cell[j] = iy * nx + ix
        starts[cell[j] + 1] += 1
    for c in range(nx * ny):
        starts[c + 1] += starts[c]
    fill = starts[:-1].copy()
    items = np.empty(m, dtype=np.int64)
    for j in range(m):
        items[fill[cell[j]]] = j
        fill[cell[j]] += 1
    return np.array([x0, y0, inv, nx, ny, widest]), starts, items


@numba.njit(cache=True, error_model="numpy", inline="always")
def _span(v, v0, inv, n, radius, use_grid):
    """The cells [lo, hi] along one axis that meet [v − radius, v + radius] (``inv``: one
    over the cell width; the same rounding as the build, so no centre is missed)."""
    if not use_grid:
        return 0, 0
    lo = max(math.floor((v - radius - v0) * inv), 0.0)
    hi = min(math.floor((v + radius - v0) * inv), n - 1.0)
    return int(lo), int(hi)


# ---------------------------------------------------------------------------------------
# The field


@numba.njit(cache=True, error_model="numpy", inline="always")
def _barrier_slope(d, eta, d0):
    """Eq. (3)'s derivative in d: −η (1/d − 1/d0) / d² for d ≤ d0 (d floored), else 0."""
    d = max(d, MIN_DISTANCE)
    if d <= d0:
        return -eta * (1.0 / d - 1.0 / d0) / (d * d)
    return 0.0


@numba.njit(cache=True, error_model="numpy", inline="always")
def _repulse(qx, qy, cx, cy, kind, half, oc, os_, bound, eta, d0, inv_d0, body, offset):
    """∇ of eq. (3) for one obstacle at q; (0, 0) beyond its influence radius.

    −η (1/d − 1/d0) (1/d²) ∇d, with ∇d = v/r for the centre distance (v = q − c).
    """
    vx = qx - cx
    vy = qy - cy
    r2 = vx * vx + vy * vy
    # d ≥ r − bound − offset (body) or d = r (centre): no contribution past this radius.
    reach = d0 + offset + bound if body else d0
    if r2 > reach * reach * (1.0 + 1e-12):
        return 0.0, 0.0
    if not body:
        # The reference's operations in its order: the path is chaotic where it chatters
        # along a d0 boundary, so a last-bit difference here can grow to millimetres.
        r = math.sqrt(r2)
        d = max(r, MIN_DISTANCE)
        if not d <= d0:
            return 0.0, 0.0
        if r > 0.0:
            gx = vx / r
            gy = vy / r
        else:
            gx = 0.0
            gy = 0.0
        slope = -eta * (1.0 / d - inv_d0) / (d * d)
        return slope * gx, slope * gy
    if kind == SQUARE:
        d, glx, gly = _box_sdf(oc * vx + os_ * vy, -os_ * vx + oc * vy, half)
        gx = oc * glx - os_ * gly
        gy = os_ * glx + oc * gly
    else:
        r = math.sqrt(r2)
        if r > 0.0:
            gx = vx / r
            gy = vy / r
        else:
            gx = 0.0
            gy = 0.0
        d = r - half
    slope = _barrier_slope(d - offset, eta, d0)
    return slope * gx, slope * gy


@numba.njit(cache=True, error_model="numpy")
def _field_radius(kinds, terms, fob):
    """The largest influence radius of the repulsive terms (see the module's docstring)."""
    radius = 0.0
    for t in range(kinds.shape[0]):
        if kinds[t] != REPULSIVE:
            continue
        r = terms[t, 1]
        if terms[t, 2] > 0.5:
            bound = 0.0
            for j in range(int(terms[t, 4]), int(terms[t, 5])):
                bound = max(bound, fob[j, _BOUND])
            r = terms[t, 1] + terms[t, 3] + bound
        radius = max(radius, r)
    return radius


# ---------------------------------------------------------------------------------------
# The loop


@numba.njit(cache=True, error_model="numpy", inline="always")
def _unit_at(track, i):
    """The heading's unit vector at pose i: its chord (``track[2:4, i]``) normalised."""
    dx = track[2, i]
    dy = track[3, i]
    inv = 1.0 / math.sqrt(dx * dx + dy * dy)
    return dx * inv, dy * inv


@numba.njit(cache=True, error_model="numpy")
def _run_gaps(track, a, b, cx, cy, kind, h, oc, os_, rh, out):
    """The smallest exact gap of poses a … b − 1 to one body. The loops have no branch,
    so that they are vectorised."""
    if kind == SQUARE:
        for i in range(a, b):
            rc, rs = _unit_at(track, i)
            sep, lx, ly, bx, by, cr, sr = _square_frames(cx - track[0, i], cy - track[1, i],
                                                         rc, rs, rh, h, oc, os_)
            out[i - a] = _square_apart(sep, lx, ly, bx, by, cr, sr, rh, h)
    else:
        for i in range(a, b):
            rc, rs = _unit_at(track, i)
            vx = cx - track[0, i]
            vy = cy - track[1, i]
            out[i - a] = _box_value(rc * vx + rs * vy, -rs * vx + rc * vy, rh) - h
    best = math.inf
    for k in range(b - a):
        if out[k] < best:
            best = out[k]
    return best


#: Every how many poses the clearance pass looks for a first, rough minimum.
CLEARANCE_SAMPLE = 8


@numba.njit(cache=True, error_model="numpy")
def _path_clearance(track, n, wob, rh, stride, bodies, count):
    """The smallest footprint-to-body gap over poses 0 … n − 1 (headings from their chords)
    and the bodies ``bodies[:count]`` (rows of ``wob``), exact; ``stride`` bounds the
    distance between successive poses.

    A first estimate (the gap at each body's nearest pose among every
    CLEARANCE_SAMPLE-th) sets the bar; then, body by body, the poses whose centre
    distance r exceeds (bound + reach + best) cannot beat the best (the bounding discs
    are apart by more) and are skipped, (r − that) / stride at a time, and the runs of
    poses left are measured exactly, in one vectorised pass each."""
    best = math.inf
    if count == 0:
        return best
    reach = rh * math.sqrt(2.0)
    for jj in range(count):
        j = bodies[jj]
        cx = wob[j, _CX]
        cy = wob[j, _CY]
        near = 0
        near2 = math.inf
        for i in range(0, n, CLEARANCE_SAMPLE):
            vx = cx - track[0, i]
            vy = cy - track[1, i]
            r2 = vx * vx + vy * vy
            if r2 < near2:
                near2 = r2
                near = i
        rc, rs = _unit_at(track, near)
        best = min(best, _footprint_gap(track[0, near], track[1, near], rc, rs, rh, cx, cy,
                                        wob[j, _KIND], wob[j, _HALF], wob[j, _COS],
                                        wob[j, _SIN], math.inf))
    out = np.empty(n)
    for jj in range(count):
        j = bodies[jj]
        cx = wob[j, _CX]
        cy = wob[j, _CY]
        bound = wob[j, _BOUND]
        i = 0
        while i < n:
            limit = (bound + reach + max(best, 0.0)) * (1.0 + 1e-12)
            vx = cx - track[0, i]
            vy = cy - track[1, i]
            r2 = vx * vx + vy * vy
            if r2 > limit * limit:
                i += max(1, int((math.sqrt(r2) - limit) / stride))
                continue
            a = i
            i += 1
            while i < n:
                vx = cx - track[0, i]
                vy = cy - track[1, i]
                if vx * vx + vy * vy > limit * limit:
                    break
                i += 1
            best = min(best, _run_gaps(track, a, i, cx, cy, wob[j, _KIND],
                                       wob[j, _HALF], wob[j, _COS], wob[j, _SIN], rh, out))
    return best


@numba.njit(cache=True, error_model="numpy")
def _pose_gaps(poses, wob, rh, out):
    """``geometry.footprint_gaps`` compiled: the gap between the footprint at each pose
    of ``poses`` ``(N, 3)`` and each body (rows of ``wob``), into ``out`` ``(N, M)``."""
    for i in range(poses.shape[0]):
        rc = math.cos(poses[i, 2])
        rs = math.sin(poses[i, 2])
        for j in range(wob.shape[0]):
            out[i, j] = _footprint_gap(poses[i, 0], poses[i, 1], rc, rs, rh, wob[j, _CX],
                                       wob[j, _CY], wob[j, _KIND], wob[j, _HALF],
                                       wob[j, _COS], wob[j, _SIN], math.inf)


def footprint_gaps(poses: np.ndarray, robot_half: float, obstacles) -> np.ndarray:
    """What ``geometry.footprint_gaps`` gives for poses ``(N, 3)`` and ObstacleArrays,
    compiled (equal to it up to rounding)."""
    poses = np.ascontiguousarray(poses, dtype=float).reshape(-1, 3)
    out = np.empty((len(poses), len(obstacles)))
    _pose_gaps(poses, _array_rows(obstacles, -1), float(robot_half), out)
    return out


@numba.njit(cache=True, error_model="numpy")
def _grid_body_distances(x, y, wob, out):
    """``geometry.body_distance``'s distances at the nodes (x[i], y[j]) to each body (rows
    of ``wob``), into ``out`` ``(nx, ny, M)``: the same operations (hypot for a box's
    outside, as NumPy's), so the same bits."""
    for i in range(x.shape[0]):
        for j in range(y.shape[0]):
            for k in range(wob.shape[0]):
                vx = x[i] - wob[k, _CX]
                vy = y[j] - wob[k, _CY]
                half = wob[k, _HALF]
                if wob[k, _KIND] == SQUARE:
                    oc = wob[k, _COS]
                    os_ = wob[k, _SIN]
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
                         _array_rows(obstacles, -1), out)
    return out


@numba.njit(cache=True, error_model="numpy")
def _visible(p, q, verts, starts, eps, ok):
    """``shortest.roadmap``'s visibility test compiled: segment k (p[k] → q[k]) stays
    visible (``ok[k]``) unless a polygon (``verts[starts[m]:starts[m + 1]]``, convex,
    CCW) blocks it, by the same separating-axis tests as ``shortest._segments_blocked``,
    the same arithmetic in the same order, after the same box test."""
    npoly = starts.shape[0] - 1
    box = np.empty((npoly, 4))
    for m in range(npoly):
        box[m, 0] = box[m, 2] = verts[starts[m], 0]
        box[m, 1] = box[m, 3] = verts[starts[m], 1]
        for e in range(starts[m], starts[m + 1]):
            box[m, 0] = min(box[m, 0], verts[e, 0])
            box[m, 1] = min(box[m, 1], verts[e, 1])
            box[m, 2] = max(box[m, 2], verts[e, 0])
            box[m, 3] = max(box[m, 3], verts[e, 1])
    for k in range(p.shape[0]):
        px = p[k, 0]
        py = p[k, 1]
        qx = q[k, 0]
        qy = q[k, 1]
        for m in range(npoly):
            if not ok[k]:
                break
            if (max(px, qx) < box[m, 0] or min(px, qx) > box[m, 2]
                    or max(py, qy) < box[m, 1] or min(py, qy) > box[m, 3]):
                continue
            a0 = starts[m]
            a1 = starts[m + 1]
            clear = False
            for e in range(a0, a1):  # the polygon's edges as axes
                ax = verts[e, 0]
                ay = verts[e, 1]
                nxt = e + 1 if e + 1 < a1 else a0
                ex = verts[nxt, 0] - ax
                ey = verts[nxt, 1] - ay
                if (ex * (py - ay) - ey * (px - ax) <= eps
                        and ex * (qy - ay) - ey * (qx - ax) <= eps):
                    clear = True
                    break
            if not clear:  # the segment's normal as axis
                dx = qx - px
                dy = qy - py
                scale = math.sqrt(dx * dx + dy * dy) + 1e-300
                above = True
                below = True
                for e in range(a0, a1):
                    cr = (dx * (verts[e, 1] - py) - dy * (verts[e, 0] - px)) / scale
                    above = above and cr >= -eps
                    below = below and cr <= eps
                clear = above or below
            if not clear:
                ok[k] = False


def visible(p: np.ndarray, q: np.ndarray, polygons: list, eps: float, ok: np.ndarray) -> None:
    """Clear ``ok[k]`` for each segment p[k] → q[k] that a polygon blocks (see
    ``_visible``)."""
    starts = np.zeros(len(polygons) + 1, dtype=np.int64)
    starts[1:] = np.cumsum([len(poly) for poly in polygons])
    verts = np.concatenate(polygons) if polygons else np.empty((0, 2))
    _visible(np.ascontiguousarray(p), np.ascontiguousarray(q),
             np.ascontiguousarray(verts, dtype=float), starts, eps, ok)


@numba.njit(cache=True, error_model="numpy")
def _clearance_all(track, n, wob, rh, stride, best):
    """The path's smallest gap over every body, at most ``best`` (a check of a clearance
    the grid's neighbour lists could not vouch for): the bodies farther from the path's
    bounding box than best (less their bounds and the reach) are skipped, the others go
    to ``_path_clearance``."""
    reach = rh * math.sqrt(2.0)
    x0 = track[0, 0]
    x1 = x0
    y0 = track[1, 0]
    y1 = y0
    for i in range(n):
        x0 = min(x0, track[0, i])
        x1 = max(x1, track[0, i])
        y0 = min(y0, track[1, i])
        y1 = max(y1, track[1, i])
    near = np.empty(wob.shape[0], dtype=np.int64)
    count = 0
    for j in range(wob.shape[0]):
        bx = max(x0 - wob[j, _CX], 0.0, wob[j, _CX] - x1)
        by = max(y0 - wob[j, _CY], 0.0, wob[j, _CY] - y1)
        if math.sqrt(bx * bx + by * by) - wob[j, _BOUND] - reach < best:
            near[count] = j
            count += 1
    return min(best, _path_clearance(track, n, wob, rh, stride, near, count))


#: How far the robot may move from where a neighbour list was gathered before it is
#: gathered again (at least 8 steps of δ).
LIST_MARGIN = 0.05


@numba.njit(cache=True, error_model="numpy")
def _gather(ob, geo, starts, items, x, y, terms, world_base, widest, margin, out):
    """The neighbour list at (x, y), into ``out`` in index order: the rows j of ``ob``
    within margin + their radius: world_base + bound for the world's bodies (``terms``
    empty), the influence radius of their term for the field's obstacles. ``widest`` is
    at least every radius. Returns how many."""
    reach = widest + margin
    ix0, ix1 = _span(x, geo[0], geo[2], geo[3], reach, True)
    iy0, iy1 = _span(y, geo[1], geo[2], geo[4], reach, True)
    count = 0
    for iy in range(iy0, iy1 + 1):
        for ix in range(ix0, ix1 + 1):
            c = iy * int(geo[3]) + ix
            for kk in range(starts[c], starts[c + 1]):
                j = items[kk]
                vx = ob[j, _CX] - x
                vy = ob[j, _CY] - y
                if terms.shape[0] == 0:
                    r = world_base + ob[j, _BOUND]
                else:
                    t = int(ob[j, _TERM])
                    r = terms[t, 1] + (terms[t, 3] + ob[j, _BOUND] if terms[t, 2] > 0.5
                                       else 0.0)
                r += margin
                if vx * vx + vy * vy <= r * r * (1.0 + 1e-12):
                    out[count] = j
                    count += 1
    out[:count].sort()
    return count


@numba.njit(cache=True, error_model="numpy", inline="always")
def _unit(dx, dy, rc, rs, done):
    """(dx, dy) normalised, unless ``done`` (then (rc, rs) as they are)."""
    if done:
        return rc, rs, True
    inv = 1.0 / math.sqrt(dx * dx + dy * dy)
    return dx * inv, dy * inv, True


@numba.njit(cache=True, error_model="numpy", inline="always")
def _step(x, y, fx, fy, delta):
    """Eq. (6): q + δ F/‖F‖ (‖F‖ = √(Fx² + Fy²), as the reference computes it). Returns
    (moved, x, y); not moved, and q as it was, where ‖F‖ is zero or not finite."""
    norm = math.sqrt(fx * fx + fy * fy)
    if not (norm > 0.0 and math.isfinite(norm)):
        return False, x, y
    return True, x + delta * fx / norm, y + delta * fy / norm


@numba.njit(cache=True, error_model="numpy", inline="always")
def _chord(track, i, x, y, tail, cdx, cdy, first_chord, chord2, half_delta2):
    """``chord_heading`` for pose i = (x, y): the chord back to the latest point at least
    HEADING_CHORD·δ away, into ``track[2:4, i]``; θ_i = atan2 of it (or of the last one,
    where this one is too short to turn the heading), computed after the loop in one
    vectorised pass. Returns (tail, cdx, cdy, first chord)."""
    while tail + 1 < i and ((x - track[0, tail + 1]) ** 2
                            + (y - track[1, tail + 1]) ** 2) >= chord2:
        tail += 1
    dx = x - track[0, tail]
    dy = y - track[1, tail]
    if dx * dx + dy * dy >= half_delta2:
        cdx = dx
        cdy = dy
        if first_chord < 0:
            first_chord = i
    track[2, i] = cdx
    track[3, i] = cdy
    return tail, cdx, cdy, first_chord


@numba.njit(cache=True, error_model="numpy", inline="always")
def _stuck(track, i, window, stuck2):
    """The ProgressWindow test at pose i: moved less than the threshold in a window."""
    if i < window:
        return False
    dx = track[0, i] - track[0, i - window]
    dy = track[1, i] - track[1, i - window]
    return dx * dx + dy * dy < stuck2


@numba.njit(cache=True, error_model="numpy", inline="always")
def _trap(track, i, window):
    """``ProgressWindow.trap_location``: the mean of the window's last quarter."""
    tail_n = min(max(1, window // 4), i + 1)
    sx = 0.0
    sy = 0.0
    for k in range(i + 1 - tail_n, i + 1):
        sx += track[0, k]
        sy += track[1, k]
    return sx / tail_n, sy / tail_n


@numba.njit(cache=True, error_model="numpy")
def descend_core(kinds, terms, fob, wob, scalars, track, use_grid):
    """The descent into ``track`` (``(4, capacity)``: x, y and the heading's chord dx, dy
    of each pose; a full track ends the run with OVERFLOW). ``use_grid`` (a compile-time
    constant: each value is its own machine code) sends the obstacle queries through
    grids; else every obstacle is looked at. ``scalars`` is ``Problem.scalars``.

    Each step: the collision test of ``World.collision``, the stuck window, the goal
    test, F = −∇U (eq. 5, the terms summed in their order, as ``Sum.gradient`` does),
    q += δ F/‖F‖ (eq. 6) and the chord heading. Returns (steps, outcome, minimum x,
    minimum y, hit, clearance, length, first chord).

    Collisions: a body can only be hit within the broad-phase radius (bound + reach).
    Where every body and wall is beyond it by a slack s, the next s / δ poses cannot
    collide and skip the test altogether; the heading's unit vector is normalised only
    for a pose tested closely.

    Clearance: after the loop, by ``_path_clearance``, over every body (plain) or over
    the bodies the world's neighbour lists ever held (grid: no other comes within
    CLEARANCE_MARGIN of the path; past that, ``_clearance_all`` looks at them all).
    """
    numba.literally(use_grid)
    length_f = scalars[0]
    width_f = scalars[1]
    rh = scalars[2]
    shared = scalars[3] > 0.5
    delta = scalars[9]
    tolerance = scalars[10]
    max_steps = int(scalars[11])
    window = int(scalars[12])
    stuck_below = scalars[13] * window * delta
    stuck2 = stuck_below * stuck_below
    tol2 = tolerance * tolerance
    chord2 = (HEADING_CHORD * delta) ** 2
    half_delta2 = (0.5 * delta) ** 2
    # No pose is farther than this from the one before (‖Δq‖ = δ up to rounding).
    stride = delta * (1.0 + 1e-6)
    reach = rh * math.sqrt(2.0)
    wall_reach = reach * (1.0 + 1e-9)
    gx_ = scalars[7]
    gy_ = scalars[8]
    nterms = kinds.shape[0]
    acc = np.zeros((nterms, 2))
    inv_d0 = np.ones(nterms)
    for t in range(nterms):
        if kinds[t] == REPULSIVE:
            inv_d0[t] = 1.0 / terms[t, 1]
    fradius = _field_radius(kinds, terms, fob)
    # Plain: each obstacle's influence radius, squared (no contribution beyond it).
    freach2 = np.empty(0 if use_grid else fob.shape[0])
    for t in range(nterms):
        if kinds[t] == REPULSIVE and not use_grid:
            body = terms[t, 2] > 0.5
            for j in range(int(terms[t, 4]), int(terms[t, 5])):
                rr = terms[t, 1] + terms[t, 3] + fob[j, _BOUND] if body else terms[t, 1]
                freach2[j] = rr * rr * (1.0 + 1e-12)
    nw = wob.shape[0]
    # Grid: neighbour lists, gathered from the grids and again once the robot has moved
    # ``margin`` from where they were gathered. The field's holds the obstacles within
    # their influence radius + margin; the world's the bodies within bound + reach +
    # CLEARANCE_MARGIN + margin, and every body it ever holds is marked ``seen``: no
    # other can come within CLEARANCE_MARGIN of the path.
    margin = max(LIST_MARGIN, 8.0 * delta)
    margin2 = margin * margin
    # (Any cell width gives the same lists; about the radii asked makes a gather cheap.)
    wgeo, wstarts, witems = _grid(wob, reach + max(CLEARANCE_MARGIN, fradius), use_grid)
    max_bound = wgeo[5]
    if shared:  # the same obstacles: the world's grid
        fgeo, fstarts, fitems = wgeo, wstarts, witems
    else:
        fgeo, fstarts, fitems = _grid(fob, fradius, use_grid)
    nlist = fob.shape[0] if use_grid else 0
    flist = np.empty(nlist, dtype=np.int64)
    nf = 0
    fpx = math.inf
    fpy = math.inf
    wlist = np.empty(nw if use_grid else 0, dtype=np.int64)
    nwl = 0
    no_terms = np.empty((0, 6))
    wpx = math.inf
    wpy = math.inf
    seen = np.zeros(nw if use_grid else 0, dtype=np.bool_)
    seen_list = np.empty(nw if use_grid else 0, dtype=np.int64)
    nseen = 0

    x = scalars[4]
    y = scalars[5]
    track[0, 0] = x
    track[1, 0] = y
    # The heading: the chord (cdx, cdy) once there is one, else the start's θ.
    # Before the first chord, (cos θ0, sin θ0) stands in for it.
    rc = math.cos(scalars[6])
    rs = math.sin(scalars[6])
    cdx = rc
    cdy = rs
    track[2, 0] = cdx
    track[3, 0] = cdy
    first_chord = -1
    best = math.inf
    outcome = STEP_LIMIT
    mx = math.nan
    my = math.nan
    hit = NO_HIT
    length = 0.0
    i = 0
    tail = 0
    quiet = 0
    while True:
        # The pose i: its collision test (not at the start) and its gaps, where
        # they may set a new best.
        if quiet > 0:
            quiet -= 1
        else:
            # (rc, rs), the heading's unit vector, is set on first use.
            normalised = first_chord < 0
            edge = min(x, length_f - x, y, width_f - y)
            slack = edge - wall_reach
            if not slack > 0.0:
                slack = 0.0
                rc, rs, normalised = _unit(cdx, cdy, rc, rs, normalised)
                if _wall_gap(x, y, rc, rs, rh, length_f, width_f) < 0.0:
                    hit = -1
            first = nw
            if use_grid:
                d2 = (x - wpx) * (x - wpx) + (y - wpy) * (y - wpy)
                if d2 > margin2:
                    wpx = x
                    wpy = y
                    d2 = 0.0
                    nwl = _gather(wob, wgeo, wstarts, witems, x, y, no_terms,
                                  reach + CLEARANCE_MARGIN,
                                  max_bound + reach + CLEARANCE_MARGIN, margin, wlist)
                    for kk in range(nwl):
                        if not seen[wlist[kk]]:
                            seen[wlist[kk]] = True
                            seen_list[nseen] = wlist[kk]
                            nseen += 1
                # A body off the list is farther than its limit by at least this.
                slack = min(slack, margin - math.sqrt(d2))
                count = nwl
            else:
                count = nw
            for kk in range(count):
                j = wlist[kk] if use_grid else kk
                vx = wob[j, _CX] - x
                vy = wob[j, _CY] - y
                bound = wob[j, _BOUND]
                # The broad phase (the clearance is measured after the loop).
                limit = (bound + reach) * (1.0 + 1e-12)
                r2 = vx * vx + vy * vy
                if r2 > limit * limit:
                    if slack > 0.0:
                        slack = min(slack, math.sqrt(r2) - limit)
                    continue
                slack = 0.0
                rc, rs, normalised = _unit(cdx, cdy, rc, rs, normalised)
                if j < first and r2 < (bound + reach) * (bound + reach) and _footprint_gap(
                        x, y, rc, rs, rh, wob[j, _CX], wob[j, _CY], wob[j, _KIND],
                        wob[j, _HALF], wob[j, _COS], wob[j, _SIN], 0.0) < 0.0:
                    first = j
            if hit == NO_HIT and first < nw:
                hit = first
            if slack > 0.0:
                quiet = int(slack / stride)
        if i > 0:
            if hit != NO_HIT:
                outcome = COLLISION
                break
            if _stuck(track, i, window, stuck2):
                outcome = LOCAL_MINIMUM
                mx, my = _trap(track, i, window)
                break
        hit = NO_HIT

        # The goal test, then the step.
        ex = x - gx_
        ey = y - gy_
        if ex * ex + ey * ey <= tol2:
            outcome = REACHED
            break
        if i == max_steps:
            break
        # The sum starts at −0.0, which adds nothing (x + −0.0 is x, to the bit), so the
        # compiler drops that addition from the chain each step waits on; and a term
        # with no obstacle in reach adds nothing. Either way only the sign of a zero
        # force could differ from the reference's sum, and it cannot move the robot.
        gx = -0.0
        gy = -0.0
        if use_grid:
            # The neighbour list, in index order: contributions add as the reference's.
            if (x - fpx) * (x - fpx) + (y - fpy) * (y - fpy) > margin2:
                fpx = x
                fpy = y
                nf = _gather(fob, fgeo, fstarts, fitems, x, y, terms, 0.0, fradius, margin,
                             flist)
            for t in range(nterms):
                acc[t, 0] = 0.0
                acc[t, 1] = 0.0
            for k in range(nf):
                j = flist[k]
                t = int(fob[j, _TERM])
                ax, ay = _repulse(x, y, fob[j, _CX], fob[j, _CY], fob[j, _KIND],
                                  fob[j, _HALF], fob[j, _COS], fob[j, _SIN], fob[j, _BOUND],
                                  terms[t, 0], terms[t, 1], inv_d0[t], terms[t, 2] > 0.5,
                                  terms[t, 3])
                acc[t, 0] += ax
                acc[t, 1] += ay
        for t in range(nterms):
            kind = kinds[t]
            if kind == ATTRACTIVE:
                gx += terms[t, 0] * (x - terms[t, 1])
                gy += terms[t, 0] * (y - terms[t, 2])
            elif kind == REPULSIVE:
                if use_grid:
                    gx += acc[t, 0]
                    gy += acc[t, 1]
                    continue
                # The term's obstacles in index order, summed from zero as NumPy does.
                eta = terms[t, 0]
                d0 = terms[t, 1]
                idt = inv_d0[t]
                body = terms[t, 2] > 0.5
                offset = terms[t, 3]
                sx = -0.0
                sy = -0.0
                near = False
                for j in range(int(terms[t, 4]), int(terms[t, 5])):
                    vx = x - fob[j, _CX]
                    vy = y - fob[j, _CY]
                    if vx * vx + vy * vy > freach2[j]:
                        continue
                    ax, ay = _repulse(x, y, fob[j, _CX], fob[j, _CY], fob[j, _KIND],
                                      fob[j, _HALF], fob[j, _COS], fob[j, _SIN],
                                      fob[j, _BOUND], eta, d0, idt, body, offset)
                    sx += ax
                    sy += ay
                    near = True
                if near:
                    gx += sx
                    gy += sy
            else:
                eta = terms[t, 0]
                d0 = terms[t, 1]
                off = terms[t, 4]
                gx += _barrier_slope(x - off, eta, d0) - _barrier_slope(
                    terms[t, 2] - x - off, eta, d0)
                gy += _barrier_slope(y - off, eta, d0) - _barrier_slope(
                    terms[t, 3] - y - off, eta, d0)
        px = x
        py = y
        moved, x, y = _step(px, py, -gx, -gy, delta)
        if not moved:
            outcome = LOCAL_MINIMUM
            mx = x
            my = y
            break
        i += 1
        if i == track.shape[1]:
            outcome = OVERFLOW
            i -= 1
            break
        track[0, i] = x
        track[1, i] = y
        length += math.sqrt((x - px) * (x - px) + (y - py) * (y - py))
        tail, cdx, cdy, first_chord = _chord(track, i, x, y, tail, cdx, cdy, first_chord,
                                             chord2, half_delta2)
    if not use_grid:
        best = _path_clearance(track, i + 1, wob, rh, stride, np.arange(nw), nw)
    else:
        best = _path_clearance(track, i + 1, wob, rh, stride, seen_list, nseen)
        if best > CLEARANCE_MARGIN:  # a body never seen may be nearer: look at all
            best = _clearance_all(track, i + 1, wob, rh, stride, best)
    return i, outcome, mx, my, hit, best, length, first_chord


@numba.njit(cache=True, error_model="numpy")
def descend_grid_field(values, h, goal_x, goal_y, cone, slope, scalars, track):
    """``descend`` on a ``navfn.GridField`` alone with no world to collide with (the
    grid methods judge the whole path afterwards): the goal test, F = −∇U from
    ``GridField._gradient_point``'s operations, q += δ F/‖F‖, the chord heading and the
    stuck window, as the reference loop does them. ``scalars`` is ``Problem.scalars``
    (the world's entries unused). Returns (steps, outcome, minimum x, minimum y, first
    chord)."""
    delta = scalars[9]
    tolerance = scalars[10]
    max_steps = int(scalars[11])
    window = int(scalars[12])
    stuck_below = scalars[13] * window * delta
    stuck2 = stuck_below * stuck_below
    tol2 = tolerance * tolerance
    chord2 = (HEADING_CHORD * delta) ** 2
    half_delta2 = (0.5 * delta) ** 2
    nx = values.shape[0]
    ny = values.shape[1]
    x = scalars[4]
    y = scalars[5]
    track[0, 0] = x
    track[1, 0] = y
    cdx = math.cos(scalars[6])
    cdy = math.sin(scalars[6])
    track[2, 0] = cdx
    track[3, 0] = cdy
    first_chord = -1
    tail = 0
    i = 0
    outcome = STEP_LIMIT
    mx = math.nan
    my = math.nan
    while True:
        if i > 0 and _stuck(track, i, window, stuck2):
            outcome = LOCAL_MINIMUM
            mx, my = _trap(track, i, window)
            break
        ex = x - goal_x
        ey = y - goal_y
        if ex * ex + ey * ey <= tol2:
            outcome = REACHED
            break
        if i == max_steps:
            break
        gx = 0.0
        gy = 0.0
        in_cone = False
        if cone > 0.0:
            r = math.sqrt(ex * ex + ey * ey)
            if r < cone:
                in_cone = True
                if r > 0.0:
                    gx = slope * ex / r
                    gy = slope * ey / r
        if not in_cone:
            u = x / h
            v = y / h
            ci = min(max(int(math.floor(u)), 0), nx - 2)
            cj = min(max(int(math.floor(v)), 0), ny - 2)
            s = u - ci
            t = v - cj
            f00 = values[ci, cj]
            f10 = values[ci + 1, cj]
            f01 = values[ci, cj + 1]
            f11 = values[ci + 1, cj + 1]
            gx = ((1 - t) * (f10 - f00) + t * (f11 - f01)) / h
            gy = ((1 - s) * (f01 - f00) + s * (f11 - f10)) / h
        moved, x, y = _step(x, y, -gx, -gy, delta)
        if not moved:
            outcome = LOCAL_MINIMUM
            mx = x
            my = y
            break
        i += 1
        if i == track.shape[1]:
            outcome = OVERFLOW
            i -= 1
            break
        track[0, i] = x
        track[1, i] = y
        tail, cdx, cdy, first_chord = _chord(track, i, x, y, tail, cdx, cdy, first_chord,
                                             chord2, half_delta2)
    return i, outcome, mx, my, first_chord


@numba.njit(cache=True, error_model="numpy")
def _core_plain(kinds, terms, fob, wob, scalars, track):
    return descend_core(kinds, terms, fob, wob, scalars, track, False)


@numba.njit(cache=True, error_model="numpy")
def _core_grid(kinds, terms, fob, wob, scalars, track):
    return descend_core(kinds, terms, fob, wob, scalars, track, True)


@numba.njit(cache=True, error_model="numpy", parallel=True)
def descend_batch(kinds, terms, fob, wob, scalars, offsets, tracks, grid_min):
    """Many descents at once, one per prange iteration. Scenario s owns rows
    ``offsets[s, 0]:offsets[s, 1]`` of ``kinds`` and ``terms``, ``offsets[s, 2]:offsets[s, 3]``
    of ``fob``, ``offsets[s, 4]:offsets[s, 5]`` of ``wob`` (its term ranges and term
    indices are its own, as ``pack_scenario`` makes them), and row s of ``scalars``; its
    path goes into ``tracks[s]``. Returns (steps, outcome, minimum, hit, clearance, length,
    first chord)."""
    n = offsets.shape[0]
    steps = np.empty(n, dtype=np.int64)
    outcome = np.empty(n, dtype=np.int64)
    minimum = np.empty((n, 2))
    hit = np.empty(n, dtype=np.int64)
    clearance = np.empty(n)
    length = np.empty(n)
    first_chord = np.empty(n, dtype=np.int64)
    for s in numba.prange(n):
        t0, t1, f0, f1, w0, w1 = offsets[s, 0], offsets[s, 1], offsets[s, 2], \
            offsets[s, 3], offsets[s, 4], offsets[s, 5]
        if max(f1 - f0, w1 - w0) > grid_min:
            k, oc, mx, my, h, c, ln, fc = _core_grid(
                kinds[t0:t1], terms[t0:t1], fob[f0:f1], wob[w0:w1], scalars[s], tracks[s])
        else:
            k, oc, mx, my, h, c, ln, fc = _core_plain(
                kinds[t0:t1], terms[t0:t1], fob[f0:f1], wob[w0:w1], scalars[s], tracks[s])
        steps[s] = k
        outcome[s] = oc
        minimum[s, 0] = mx
        minimum[s, 1] = my
        hit[s] = h
        clearance[s] = c
        length[s] = ln
        first_chord[s] = fc
    return steps, outcome, minimum, hit, clearance, length, first_chord


@numba.njit(cache=True, error_model="numpy", parallel=True)
def gather_paths(tracks, steps, first_chord):
    """Every path of a batch, back to back in one new array (rows copied in parallel: the
    new memory's page faults are much of the cost), each row's chord (dx, dy) for the θ
    pass (NaN before a path's first chord: θ_0 there), and each path's end. Returns
    (paths, chords (2, rows), ends)."""
    n = steps.shape[0]
    ends = np.cumsum(steps + 1)
    out = np.empty((ends[-1], 3))
    dxy = np.empty((2, ends[-1]))
    for k in numba.prange(n):
        first = ends[k] - steps[k] - 1
        fc = first_chord[k] if first_chord[k] > 0 else steps[k] + 1
        for i in range(steps[k] + 1):
            out[first + i, 0] = tracks[k, 0, i]
            out[first + i, 1] = tracks[k, 1, i]
            if i < fc:
                dxy[0, first + i] = math.nan
                dxy[1, first + i] = math.nan
            else:
                dxy[0, first + i] = tracks[k, 2, i]
                dxy[1, first + i] = tracks[k, 3, i]
    return out, dxy, ends


# ---------------------------------------------------------------------------------------
# Python side


def headings(start_theta: float, first_chord: int, chord: np.ndarray, out=None) -> np.ndarray:
    """θ: atan2(dy, dx) of each row's chord (``chord_heading``; ``chord`` is (2, N)),
    θ_0 before the first chord (row 0 and any whose chord is still too short); into
    ``out`` if given (it may be ``chord[0]``)."""
    theta = np.arctan2(chord[1], chord[0], out=out)
    theta[: len(theta) if first_chord < 0 else first_chord] = start_theta
    return theta


def headings_many(paths, dxy, starts, start_theta) -> None:
    """``headings`` for a batch's gathered paths (path k starts at row ``starts[k]``)."""
    theta = np.arctan2(dxy[1], dxy[0])
    unset = np.isnan(dxy[0])
    counts = np.diff(np.append(starts, len(paths)))
    theta[unset] = np.repeat(start_theta, counts)[unset]
    paths[:, 2] = theta


_SCRATCH = threading.local()


#: Poses a thread's reusable track holds at most (1 MiB); a longer path gets its own.
SCRATCH_POSES = 1 << 15


def _scratch_track(size: int) -> np.ndarray:
    """A C-contiguous (4, size) track: up to SCRATCH_POSES, a view of this thread's
    reusable buffer (a fresh one costs page faults each plan); past it a new array, so
    that no thread keeps a huge one."""
    if size > SCRATCH_POSES:
        return np.empty((4, size))
    buf = getattr(_SCRATCH, "buf", None)
    if buf is None or buf.size < 4 * size:
        buf = _SCRATCH.buf = np.empty(4 * SCRATCH_POSES)
    return buf[: 4 * size].reshape(4, size)


def run_problem(problem: Problem, grid: bool | None = None, capacity: int = 1 << 15):
    """Run one packed descent. ``grid``: use the grids (None: when either obstacle set
    has more than GRID_MIN_OBSTACLES). Returns (path (N, 3), outcome code, minimum or
    None, hit or None, clearance (inf without obstacles), length). The path is a new
    array, column-major (x, y and θ each contiguous)."""
    if grid is None:
        grid = max(len(problem.field_obstacles), len(problem.world_obstacles)) \
            > GRID_MIN_OBSTACLES
    core = _core_grid if grid else _core_plain
    max_poses = problem.max_steps + 1
    track = _scratch_track(min(max_poses, capacity))
    steps, outcome, mx, my, hit, clearance, length, first = core(*problem.args(), track)
    if outcome == OVERFLOW:  # a path longer than the first track: once more, in full
        track = _scratch_track(max_poses)
        steps, outcome, mx, my, hit, clearance, length, first = core(*problem.args(), track)
    n = steps + 1
    # θ over the chord's dx row, then x, y, θ copied out together.
    headings(problem.start_theta, first, track[2:4, :n], out=track[2, :n])
    path = track[:3, :n].copy().T
    minimum = None if math.isnan(mx) else (float(mx), float(my))
    return path, outcome, minimum, (None if hit == NO_HIT else int(hit)), clearance, length


def run_grid_field(field, start, goal, *, delta, tolerance, max_steps,
                   detector: ProgressWindow = DEFAULT_DETECTOR, capacity: int = 1 << 15):
    """``descend(field, start, goal, ...)`` for a ``navfn.GridField`` with no world, on
    the compiled loop. Returns (path (N, 3), outcome code, minimum or None)."""
    scalars = np.array([0.0, 0.0, 0.0, 0.0, start[0], start[1], start[2], goal[0], goal[1],
                        delta, tolerance, max_steps, detector.window, detector.ratio])
    values = np.ascontiguousarray(field.values, dtype=float)
    args = (values, float(field.h), float(field.goal[0]), float(field.goal[1]),
            float(field.cone), float(field.slope), scalars)
    track = _scratch_track(min(max_steps + 1, capacity))
    steps, outcome, mx, my, first = descend_grid_field(*args, track)
    if outcome == OVERFLOW:
        track = _scratch_track(max_steps + 1)
        steps, outcome, mx, my, first = descend_grid_field(*args, track)
    n = steps + 1
    headings(float(start[2]), first, track[2:4, :n], out=track[2, :n])
    path = track[:3, :n].copy().T
    return path, outcome, None if math.isnan(mx) else (float(mx), float(my))
