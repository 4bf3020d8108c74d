"""Navigation functions on a grid: potentials with no local minimum but the goal.

The grid's nodes sit every ``h`` metres on the field, walls included. A node is *free*
when the disc that holds the robot's footprint at any heading (radius
``Scenario.robot_reach``) clears every obstacle body and the walls there; the robot is
planned for that disc, as in ``shortest.py``.

* ``navfn`` (NF1, Barraquand, Langlois & Latombe 1992, with fast marching for the
  Euclidean geodesic instead of the 4-neighbour wavefront): the travel time T from the
  ball over the free nodes, the solution of the eikonal equation |∇T| = c(x) by
  scikit-fmm. The paper's repulsion is kept for clearance as the cost
  c(x) = 1 + w·(U_rep(x) + U_walls(x)), eq. (3) with d the disc's gap to each body or
  wall: the path keeps away from the robots where that is cheap and still takes a narrow
  gap where it must. Fast marching fixes each node from strictly smaller neighbours, so
  T has no local minimum on the free nodes (the tests check it over the grid).
  The paper's barrier is *not* added to the descended field: its gradient would bring the
  minima back.
* ``harmonic`` (Connolly, Burns & Weiss 1990): ψ with ∇²ψ = 0 on the free nodes, ψ = 0
  on obstacles and walls, ψ = 1 at the ball (the references' φ = 1 − ψ). The 5-point
  system is solved directly (SuperLU, float64) rather than by SOR: a direct solve has no
  stopping tolerance, which matters because far from the ball ψ's gradient is tiny. The
  descended potential is −log ψ, the same direction as −∇φ and finite where φ is 1 − ε.
  The discrete maximum principle leaves no interior extremum on the free nodes.

Both are followed by the paper's normalised descent, eq. (6), on a bilinear
interpolation of the grid (``GridField``, a ``Field``, so it composes with ``+``). Inside
two cells of the ball the grid's kink at the goal is replaced by the exact cone
‖q − q_goal‖, so the descent ends within the scenario's tolerance. If the grid does not
connect start and ball (a corridor narrower than a cell) while the exact decision says a
path exists, ``h`` is halved, twice at most; if the descent fails all the same (a gap a
few cells wide can leave a crease in the interpolated field), the plan is made once more
on a grid twice as fine.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pfnav.fields import Field
from pfnav.fields.repulsive import barrier_excess
from pfnav.geometry import grid_body_distances
from pfnav.planners.chain import Chain, finish
from pfnav.planners.descent import descend
from pfnav.planners.engine import twin
from pfnav.planners.registry import method
from pfnav.planners.result import Descent, Outcome
from pfnav.planners.shortest import MAX_OBSTACLES, scenario_reference
from pfnav.planners.step import DEFAULT_DETECTOR, ProgressWindow

GRID_STEP = 0.005  # m
#: The harmonic solve is direct, O(nodes^1.5): a 1 cm grid is 0.1 s, a 5 mm grid 0.5 s.
HARMONIC_GRID_STEP = 0.01  # m
REFINEMENTS = 2  # grid halvings to connect start and ball
RETRY_REFINEMENTS = 1  # grid halvings to retry a descent that failed
CLEARANCE_WEIGHT = 1e-3  # w in c(x) = 1 + w·U_rep(x)
#: Bounds that keep every input finite in time and memory: the grid keeps a gap per body
#: (and wall) per node, and the harmonic solve is direct. Past them the step h grows.
MAX_GRID_VALUES = 12_000_000  # nodes × (bodies + 4): the 1.25 mm grid of a FIRA scene fits
MAX_HARMONIC_NODES = 400_000  # a 2.5 mm grid of the FIRA field
GOAL_CONE = 2.0  # cells: inside this radius of the ball, the exact cone


@dataclass(frozen=True, eq=False)
class NodeGrid:
    """Nodes ``x_i = i·h``, ``y_j = j·h`` over the field; arrays are indexed ``[i, j]``.

    (Not ``fields.grid.Grid``, whose cell centres are indexed ``[j, i]`` for drawing.)
    """

    h: float
    shape: tuple[int, int]
    free: np.ndarray  # bool (nx+1, ny+1)
    gap: np.ndarray  # the disc's gap to the nearest body or wall at each node, metres
    gaps: np.ndarray  # (nx+1, ny+1, M + 4): the disc's gap to each body, then each wall

    @property
    def xy(self) -> np.ndarray:
        """The nodes' coordinates, ``(nx, ny, 2)``."""
        nx, ny = self.shape
        x = np.arange(nx) * self.h
        y = np.arange(ny) * self.h
        return np.stack(np.meshgrid(x, y, indexing="ij"), axis=-1)

    def node(self, point) -> tuple[int, int]:
        """The node nearest ``point``, clipped to the grid."""
        i = int(round(point[0] / self.h))
        j = int(round(point[1] / self.h))
        return min(max(i, 0), self.shape[0] - 1), min(max(j, 0), self.shape[1] - 1)


def finest_step(scenario, max_nodes: int | None = None) -> float:
    """The smallest grid step the bounds allow for this scenario."""
    length, width = scenario.field_size
    area = length * width
    floor = math.sqrt(area * (len(scenario.obstacles) + 4) / MAX_GRID_VALUES)
    if max_nodes is not None:
        floor = max(floor, math.sqrt(area / max_nodes))
    return floor


def occupancy(scenario, h: float = GRID_STEP, max_nodes: int | None = None) -> NodeGrid:
    """The free nodes for the disc of radius ``robot_reach`` (``h`` no finer than the
    bounds allow)."""
    h = max(h, finest_step(scenario, max_nodes))
    length, width = scenario.field_size
    nx = int(round(length / h)) + 1
    ny = int(round(width / h)) + 1
    x = np.arange(nx) * h
    y = np.arange(ny) * h
    xy = np.stack(np.meshgrid(x, y, indexing="ij"), axis=-1)
    reach = scenario.robot_reach
    walls = np.stack([xy[..., 0], length - xy[..., 0], xy[..., 1], width - xy[..., 1]], -1)
    obstacles = scenario.obstacle_arrays()
    gaps = walls
    if len(obstacles):
        d = twin(grid_body_distances, "geometry:grid_body_distances")(obstacles, x, y)
        gaps = np.concatenate([d, walls], axis=-1)
    gaps = gaps - reach
    gap = gaps.min(axis=-1)
    return NodeGrid(h, (nx, ny), gap >= 0.0, gap, gaps)


def _component(free: np.ndarray, node) -> np.ndarray:
    """The free nodes 4-connected to ``node`` (empty if the node is not free)."""
    from scipy.ndimage import label

    labels, _ = label(free)
    lab = labels[node]
    return labels == lab if lab else np.zeros_like(free)


@dataclass(frozen=True, eq=False)
class GridField(Field):
    """A potential sampled on grid nodes, interpolated bilinearly, with its gradient.

    ``values`` ``(nx, ny)`` at ``x_i = i·h``; outside the grid the nearest cell's patch
    is extended. Inside ``cone`` metres of ``goal`` the potential is ``slope·‖q − goal‖``.
    """

    values: np.ndarray
    h: float
    goal: tuple[float, float]
    cone: float = 0.0
    slope: float = 1.0

    def _locate(self, q):
        nx, ny = self.values.shape
        u = q[..., 0] / self.h
        v = q[..., 1] / self.h
        i = np.clip(np.floor(u).astype(np.int64), 0, nx - 2)
        j = np.clip(np.floor(v).astype(np.int64), 0, ny - 2)
        return i, j, u - i, v - j

    def value(self, q) -> np.ndarray:
        """The interpolated potential at ``q``."""
        q = np.asarray(q, dtype=float)
        i, j, s, t = self._locate(q)
        f = self.values
        out = ((1 - s) * (1 - t) * f[i, j] + s * (1 - t) * f[i + 1, j]
               + (1 - s) * t * f[i, j + 1] + s * t * f[i + 1, j + 1])
        if self.cone > 0.0:
            r = np.hypot(q[..., 0] - self.goal[0], q[..., 1] - self.goal[1])
            out = np.where(r < self.cone, self.slope * r, out)
        return out

    def gradient(self, q) -> np.ndarray:
        """The interpolation's gradient at ``q``."""
        q = np.asarray(q, dtype=float)
        if q.shape == (2,):
            return self._gradient_point(float(q[0]), float(q[1]))
        i, j, s, t = self._locate(q)
        f = self.values
        gx = ((1 - t) * (f[i + 1, j] - f[i, j]) + t * (f[i + 1, j + 1] - f[i, j + 1])) / self.h
        gy = ((1 - s) * (f[i, j + 1] - f[i, j]) + s * (f[i + 1, j + 1] - f[i + 1, j])) / self.h
        g = np.stack([gx, gy], axis=-1)
        if self.cone > 0.0:
            v = q - np.asarray(self.goal)
            r = np.linalg.norm(v, axis=-1)
            unit = v / np.where(r > 0.0, r, 1.0)[..., None]
            g = np.where((r < self.cone)[..., None], self.slope * unit, g)
        return g

    def _gradient_point(self, x: float, y: float) -> np.ndarray:
        """The same for one point, in plain floats: the descent's hot path."""
        return np.array(grid_gradient(self.values, self.h, self.goal[0], self.goal[1],
                                      self.cone, self.slope, x, y))


def grid_gradient(values, h, goal_x, goal_y, cone, slope, x, y):
    """A GridField's gradient at one point (x, y), in plain floats: ``slope`` along
    q − goal inside the ``cone`` (0 at the goal itself), else the bilinear patch's.

    One source: ``GridField`` calls it as it is, and the compiled grid-field descent
    (``compiled/gridfield.py``) compiles it, so both give the same bits.
    """
    if cone > 0.0:
        vx = x - goal_x
        vy = y - goal_y
        r = math.sqrt(vx * vx + vy * vy)  # as np.linalg.norm
        if r < cone:
            if r > 0.0:
                return slope * vx / r, slope * vy / r
            return 0.0, 0.0
    nx, ny = values.shape
    u = x / h
    v = y / h
    i = min(max(int(math.floor(u)), 0), nx - 2)
    j = min(max(int(math.floor(v)), 0), ny - 2)
    s = u - i
    t = v - j
    f00 = values[i, j]
    f10 = values[i + 1, j]
    f01 = values[i, j + 1]
    f11 = values[i + 1, j + 1]
    return (((1 - t) * (f10 - f00) + t * (f11 - f01)) / h,
            ((1 - s) * (f01 - f00) + s * (f11 - f10)) / h)


def clearance_cost(scenario, grid: NodeGrid) -> np.ndarray:
    """c(x) = 1 + w·(U_rep + U_walls), the paper's barrier on the disc's gap to each body."""
    p = scenario.params
    # The same barrier, eq. (3), as Repulsive(distance="body", offset=reach) +
    # Walls(offset=reach), on the gaps the occupancy grid has already measured (its value
    # only: no gradient is needed here).
    _, excess = barrier_excess(grid.gaps, p.d0)
    return 1.0 + CLEARANCE_WEIGHT * 0.5 * p.eta * np.sum(excess * excess, axis=-1)


def travel_time(scenario, grid: NodeGrid, reachable: np.ndarray) -> np.ndarray:
    """T from the ball over ``reachable`` nodes by fast marching, extended beyond them.

    Outside the reachable nodes T rises steeply with the distance to the nearest reachable
    node, so the interpolation near an obstacle points away from it.
    """
    import skfmm

    xy = grid.xy
    gx, gy = scenario.goal
    # A circle of radius h holds at least the node nearest the ball: a zero contour.
    phi = np.hypot(xy[..., 0] - gx, xy[..., 1] - gy) - grid.h
    cost = clearance_cost(scenario, grid)
    speed = 1.0 / np.where(reachable, cost, 1.0)
    phi = np.ma.MaskedArray(phi, mask=~reachable)
    t = skfmm.travel_time(phi, speed, dx=grid.h)
    t = np.ma.filled(t, np.nan)
    # Fast marching measures from the circle on both sides; inside it, the distance to
    # the ball itself, and outside, the time from the circle plus its radius.
    inside = phi.data < 0.0
    t = np.where(inside, phi.data + grid.h, t + grid.h)
    t = np.where(reachable, t, np.nan)
    known = np.isfinite(t)
    wall = 2.0 * float(np.nanmax(np.where(known, cost, np.nan)))
    return extend(t, known, wall, grid.h)


def extend(values: np.ndarray, known: np.ndarray, slope: float, h: float) -> np.ndarray:
    """``values`` on the ``known`` nodes, and beyond them the nearest known value plus
    ``slope`` × the distance to it, so the field rises away from the known nodes and a
    descent that starts outside them comes back in."""
    from scipy.ndimage import distance_transform_edt

    dist, (ii, jj) = distance_transform_edt(~known, return_indices=True)
    return np.where(known, values, values[ii, jj] + slope * dist * h)


def harmonic_potential(grid: NodeGrid, reachable: np.ndarray, goal_nodes: np.ndarray) -> np.ndarray:
    """ψ: ∇²ψ = 0 on the reachable nodes, 0 elsewhere, 1 on ``goal_nodes``; direct solve."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.linalg import spsolve

    unknown = reachable & ~goal_nodes
    index = -np.ones(grid.shape, np.int64)
    index[unknown] = np.arange(int(unknown.sum()))
    n = int(unknown.sum())
    ui, uj = np.nonzero(unknown)
    rows = [np.arange(n)]
    cols = [np.arange(n)]
    vals = [np.full(n, 4.0)]
    rhs = np.zeros(n)
    nx, ny = grid.shape
    for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)):
        ni, nj = ui + di, uj + dj
        inside = (ni >= 0) & (ni < nx) & (nj >= 0) & (nj < ny)
        ni_c, nj_c = np.clip(ni, 0, nx - 1), np.clip(nj, 0, ny - 1)
        neighbour = np.where(inside, index[ni_c, nj_c], -1)
        is_goal = inside & goal_nodes[ni_c, nj_c]
        link = neighbour >= 0
        rows.append(np.flatnonzero(link))
        cols.append(neighbour[link])
        vals.append(np.full(int(link.sum()), -1.0))
        rhs += is_goal.astype(float)
    a = coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                   shape=(n, n)).tocsc()
    psi = np.zeros(grid.shape)
    psi[goal_nodes] = 1.0
    if n:
        psi[unknown] = spsolve(a, rhs)
    return psi


def _joins(grid: NodeGrid, reach: np.ndarray, scenario) -> bool:
    """Whether the start can join the ball's component of the grid.

    The grid plans for the disc that holds the footprint at any heading, so a start that
    is valid for the square (a robot face to face with another) may lie up to
    ``robot_reach − robot_size/2`` (1.55 cm) outside the disc's free space. The field is
    extended beyond the free nodes, rising away from them, so the descent first backs out
    into the free space; ``finish`` checks the square footprint along the whole path.
    """
    if reach[grid.node(scenario.start)]:
        return True
    radius = scenario.robot_reach - 0.5 * scenario.robot_size + 2.0 * grid.h
    x, y = scenario.start[:2]
    n = int(math.ceil(radius / grid.h))
    i0, j0 = grid.node((x, y))
    i = np.arange(max(0, i0 - n), min(grid.shape[0], i0 + n + 1))
    j = np.arange(max(0, j0 - n), min(grid.shape[1], j0 + n + 1))
    ii, jj = np.meshgrid(i, j, indexing="ij")
    near = np.hypot(ii * grid.h - x, jj * grid.h - y) <= radius
    return bool((reach[ii, jj] & near).any())


def _grid_and_component(scenario, h: float = GRID_STEP, max_nodes: int | None = None):
    """The coarsest grid (halving ``h`` up to REFINEMENTS times) connecting start and ball.

    A finer grid costs four times as much, so it is only tried when the exact decision
    (``shortest.scenario_reference``, for worlds small enough for its graph) says that a
    path exists for the disc, and while the bounds allow a finer step.
    """
    for refinement in range(REFINEMENTS + 1):
        grid = occupancy(scenario, h, max_nodes)
        reach = _component(grid.free, grid.node(scenario.goal))
        if _joins(grid, reach, scenario):
            return grid, reach, refinement
        if grid.h <= finest_step(scenario, max_nodes) * (1.0 + 1e-9):
            break
        if (refinement == 0 and len(scenario.obstacles) <= MAX_OBSTACLES
                and not scenario_reference(scenario).solvable):
            break
        h = 0.5 * grid.h
    return grid, None, refinement


class _Unchecked:
    """A stand-in world for ``descend``: nothing collides (``finish`` checks later)."""

    def collision(self, pose) -> None:
        """Nothing is hit."""
        return None


_UNCHECKED = _Unchecked()


def descend_grid(field: GridField, start, goal, *, delta: float, tolerance: float,
                 max_steps: int, detector: ProgressWindow = DEFAULT_DETECTOR) -> Descent:
    """The paper's descent on a grid field with no world to collide with.

    The grid's field points away from occupied nodes, so collisions are rare; the grid
    methods check the whole path at once in ``finish`` (and cut it at the first
    collision) instead of pose by pose, which costs more than the descent itself.
    ``compiled.gridfield.descend_grid`` is its twin.
    """
    return descend(field, start, goal, delta=delta, tolerance=tolerance,
                   max_steps=max_steps, world=_UNCHECKED, detector=detector)


def _descend_grid(scenario, field: GridField, name: str, **diagnostics):
    chain = Chain(scenario.start)
    d = twin(descend_grid, "gridfield:descend_grid")(
        field, scenario.start, scenario.goal, delta=scenario.params.delta,
        tolerance=scenario.tolerance, max_steps=scenario.max_steps)
    chain.add(d.path)
    return finish(scenario, chain, name, d.outcome if d.outcome is not Outcome.REACHED
                  else Outcome.STEP_LIMIT, minimum=d.minimum, **diagnostics)


def navfn_field(scenario, h: float = GRID_STEP) -> tuple[GridField | None, NodeGrid, int]:
    """The navigation function's field (None: the grid does not join start and ball)."""
    grid, reach, refinement = _grid_and_component(scenario, h)
    if reach is None:
        return None, grid, refinement
    t = travel_time(scenario, grid, reach)
    return GridField(t, grid.h, tuple(scenario.goal), GOAL_CONE * grid.h, 1.0), grid, refinement


def harmonic_field(scenario, h: float = HARMONIC_GRID_STEP
                   ) -> tuple[GridField | None, NodeGrid, int]:
    """The harmonic potential's field (None: the grid does not join start and ball)."""
    grid, reach, refinement = _grid_and_component(scenario, h, MAX_HARMONIC_NODES)
    if reach is None:
        return None, grid, refinement
    xy = grid.xy
    gx, gy = scenario.goal
    goal_nodes = reach & (np.hypot(xy[..., 0] - gx, xy[..., 1] - gy) <= grid.h)
    goal_nodes[grid.node(scenario.goal)] = True
    psi = harmonic_potential(grid, reach, goal_nodes)
    tiny = np.finfo(float).tiny
    potential = -np.log(np.maximum(psi, tiny))
    # Outside the free nodes, rising away from them (a valid start can lie there).
    known = reach & (psi > tiny)
    potential = extend(potential, known, 2.0 * float(potential[known].max()) / grid.h + 1.0,
                       grid.h)
    return GridField(potential, grid.h, tuple(scenario.goal), GOAL_CONE * grid.h, 1.0), grid, refinement


def _plan_grid(scenario, build, name: str, h: float):
    """Build the grid field, descend; if the descent fails, once more on a grid twice as
    fine (a gap a few cells wide can leave a crease in the interpolated field)."""
    result = None
    for attempt in range(RETRY_REFINEMENTS + 1):
        field, grid, refinement = build(scenario, h)
        if field is None:
            if result is not None:
                return result
            return finish(scenario, Chain(scenario.start), name, Outcome.NO_PATH,
                          grid_step=grid.h, refinements=refinement, attempts=attempt + 1)
        result = _descend_grid(scenario, field, name, grid_step=grid.h,
                               refinements=refinement, attempts=attempt + 1)
        if result.reached:
            break
        h = 0.5 * grid.h
    return result


@method("navfn", "navigation function: fast-marching geodesic distance to the ball on a "
        "grid of the free space (paper's repulsion as cost), then descent")
def plan_navfn(scenario):
    """Descent on the fast-marching navigation function."""
    return _plan_grid(scenario, navfn_field, "navfn", GRID_STEP)


@method("harmonic", "harmonic potential: Laplace's equation on a grid of the free space, "
        "obstacles and walls high, ball low, then descent")
def plan_harmonic(scenario):
    """Descent on the harmonic potential."""
    return _plan_grid(scenario, harmonic_field, "harmonic", HARMONIC_GRID_STEP)
