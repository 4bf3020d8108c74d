"""The shortest collision-free path, and whether there is one at all.

The robot is planned as the disc that holds its square footprint at any heading (radius
``reach = robot_size·√2/2``, ``Scenario.robot_reach``): a disc pose is collision-free iff
its centre lies outside every obstacle body grown by ``reach`` and inside the field shrunk
by ``reach``. A disc-free path is collision-free for the square at every heading, so this
model is sound; it is conservative where the square could pass a gap only face-on (a gap
narrower than 2·reach ≈ 1.41 robot widths counts as closed).

In that free space the shortest path bends only at convex vertices of the grown
obstacles, so it is the shortest path of the *visibility (tangent) graph* over those
vertices (Lozano-Pérez & Wesley 1979; Latombe 1991, ch. 4). A grown square is a rounded
square, a grown point or disc a disc; each arc is replaced by a polygon of ``k`` edges per
quarter turn:

* the *outer* polygon (edges tangent to the arc) holds the grown shape, so a path found
  with it is collision-free and its length is an upper bound;
* the *inner* polygon (vertices on the arc) lies inside it, so no path with it means no
  path at all, and its length is a lower bound.

``decide`` doubles ``k`` until the two agree on connectivity, which makes the yes/no
decision exact (the two polygons differ by ``reach·(1/cos(π/4k) − 1)``, 0.26 mm at k = 8),
and it brackets the true shortest length between the two polygon lengths (well within
1 %). The start and the ball must themselves lie in the free space.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pfnav.errors import ScenarioError
from pfnav.geometry import POINT, SQUARE, ObstacleArrays
from pfnav.planners.engine import twin

EPS = 1e-9
#: The graph's cost grows as (vertices)² × obstacles: 300 robots take about 25 s, so past
#: this many obstacles the graph is refused rather than left to run for hours.
MAX_OBSTACLES = 200


def check_size(scenario, who: str) -> None:
    """Refuse a world too large for a visibility graph, with a one-line reason."""
    n = len(scenario.obstacles)
    if n > MAX_OBSTACLES:
        raise ScenarioError(
            f"{who} plans on a visibility graph, which takes at most {MAX_OBSTACLES} "
            f"obstacles (got {n}); use the navfn, harmonic or paper method",
            source=scenario.source, key="obstacles")


def grown_polygon(kind: int, center, half: float, cos: float, sin: float, grow: float,
                  k: int = 8, outer: bool = True) -> np.ndarray:
    """A convex polygon ``(V, 2)``, counter-clockwise, for one body grown by ``grow``.

    ``outer``: edges tangent to the arcs (holds the grown body); else vertices on them.
    """
    center = np.asarray(center, dtype=float)
    if kind == SQUARE:
        corners = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]]) * half
        starts = np.array([0.0, 0.5, 1.0, 1.5]) * math.pi
        arcs_per = k
    else:
        corners = np.zeros((1, 2))
        starts = np.array([0.0])
        arcs_per = 4 * k
        half = 0.0 if kind == POINT else half
        grow = grow + half
    sweep = 0.5 * math.pi if kind == SQUARE else 2.0 * math.pi
    step = sweep / arcs_per
    radius = grow / math.cos(0.5 * step) if outer else grow
    points = []
    for corner, a0 in zip(corners, starts):
        if outer:
            # Tangent edges: vertices at the mid-angles, pushed out to r / cos(step/2);
            # the arc's ends get their own points on the tangent lines of the flat sides.
            angles = a0 + step * (np.arange(arcs_per) + 0.5)
            ends = [corner + grow * np.array([math.cos(a0), math.sin(a0)])]
            mids = [corner + radius * np.array([math.cos(a), math.sin(a)]) for a in angles]
            last = [corner + grow * np.array([math.cos(a0 + sweep), math.sin(a0 + sweep)])]
            pts = ends + mids + last if kind == SQUARE else mids
        else:
            angles = a0 + step * np.arange(arcs_per + (1 if kind == SQUARE else 0))
            pts = [corner + grow * np.array([math.cos(a), math.sin(a)]) for a in angles]
        points.extend(pts)
    poly = np.array(points)
    local = poly
    rot = np.array([[cos, -sin], [sin, cos]])
    poly = local @ rot.T + center
    # Drop repeated points (a rounded square's arc ends touch the next flat side).
    keep = np.ones(len(poly), bool)
    keep[1:] = np.linalg.norm(np.diff(poly, axis=0), axis=1) > 1e-12
    if np.linalg.norm(poly[0] - poly[-1]) <= 1e-12:
        keep[-1] = False
    return poly[keep]


def grown_polygons(obstacles: ObstacleArrays, grow: float, k: int = 8,
                   outer: bool = True) -> list[np.ndarray]:
    """``grown_polygon`` for each obstacle."""
    return [grown_polygon(int(obstacles.kinds[i]), obstacles.centers[i], float(obstacles.half[i]),
                          float(obstacles.cos[i]), float(obstacles.sin[i]), grow, k, outer)
            for i in range(len(obstacles))]


def strictly_inside(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Which points ``(P, 2)`` lie strictly inside a convex CCW polygon."""
    a = poly
    b = np.roll(poly, -1, axis=0)
    e = b - a
    rel = points[:, None, :] - a[None, :, :]
    cross = e[None, :, 0] * rel[..., 1] - e[None, :, 1] * rel[..., 0]
    return (cross > EPS).all(axis=1)


def _segments_blocked(p: np.ndarray, q: np.ndarray, poly: np.ndarray,
                      eps: float = EPS) -> np.ndarray:
    """Whether segments ``p→q`` (``(S, 2)`` each) cross the open interior of ``poly``.

    Separating axes for two convex sets: the polygon's edge normals and the segment's.
    A segment only touching the boundary (along an edge, or at a vertex) is not blocked.
    """
    a = poly
    e = np.roll(poly, -1, axis=0) - a  # (V, 2)
    # Polygon edges as axes: the segment is clear if both ends lie outside one edge.
    def side(pts):
        rel = pts[:, None, :] - a[None, :, :]
        return e[None, :, 0] * rel[..., 1] - e[None, :, 1] * rel[..., 0]  # > 0 inside
    sp, sq = side(p), side(q)
    clear = ((sp <= eps) & (sq <= eps)).any(axis=1)
    # The segment's normal as axis: clear if the polygon lies on one side of its line.
    d = q - p
    rel = poly[None, :, :] - p[:, None, :]
    cr = d[:, None, 0] * rel[..., 1] - d[:, None, 1] * rel[..., 0]
    scale = np.linalg.norm(d, axis=1)[:, None] + 1e-300
    cr = cr / scale
    clear |= (cr >= -eps).all(axis=1) | (cr <= eps).all(axis=1)
    return ~clear


#: Vertex pairs tested for visibility at once.
PAIRS_BLOCK = 2_000_000


def _pair_rows(n: int, lo: int, hi: int) -> tuple[np.ndarray, np.ndarray]:
    """The pairs (i, j), i < j < n, of rows lo ≤ i < hi, in ``np.triu_indices`` order."""
    hi = min(hi, n)
    counts = n - 1 - np.arange(lo, hi)
    i = np.repeat(np.arange(lo, hi), counts)
    starts = np.cumsum(counts) - counts
    j = np.arange(len(i)) - np.repeat(starts, counts) + np.repeat(np.arange(lo, hi) + 1, counts)
    return i, j


def visible(p: np.ndarray, q: np.ndarray, polygons: list[np.ndarray], eps: float,
            ok: np.ndarray) -> None:
    """Clear ``ok[k]`` for each segment p[k] → q[k] that a polygon blocks.

    Polygon by polygon, only the segments still visible whose boxes meet the polygon's
    box are tested (``_segments_blocked``). ``compiled.visibility.visible`` is its twin:
    the same tests and arithmetic, so the same graph.
    """
    for poly in polygons:
        lo = poly.min(axis=0)
        hi = poly.max(axis=0)
        near = ~((np.maximum(p[:, 0], q[:, 0]) < lo[0])
                 | (np.minimum(p[:, 0], q[:, 0]) > hi[0])
                 | (np.maximum(p[:, 1], q[:, 1]) < lo[1])
                 | (np.minimum(p[:, 1], q[:, 1]) > hi[1]))
        cand = np.flatnonzero(ok & near)
        if cand.size:
            ok[cand[_segments_blocked(p[cand], q[cand], poly, eps)]] = False


@dataclass(frozen=True, eq=False)
class Roadmap:
    """The visibility graph of one polygonal free space."""

    nodes: np.ndarray  # (V, 2): start, goal, then usable polygon vertices
    weights: object  # scipy.sparse.csr_matrix (V, V), upper triangle

    def shortest(self) -> tuple[float, np.ndarray | None]:
        """The shortest path's length and vertices from start to goal (inf, None: none)."""
        from scipy.sparse.csgraph import dijkstra  # SciPy loads when a graph is searched

        dist, pred = dijkstra(self.weights, directed=False, indices=0, return_predecessors=True)
        if not math.isfinite(dist[1]):
            return math.inf, None
        order = [1]
        while order[-1] != 0:
            order.append(int(pred[order[-1]]))
        return float(dist[1]), self.nodes[order[::-1]]


def roadmap(start, goal, polygons: list[np.ndarray], bounds) -> Roadmap:
    """Visibility graph over start, goal and every polygon vertex in the free space.

    ``bounds`` = (xmin, ymin, xmax, ymax), the rectangle the centre must stay in (convex,
    so a segment between two points in it stays in it). The segments are tested by
    :func:`visible`, or its compiled twin.
    """
    xmin, ymin, xmax, ymax = bounds
    verts = [np.asarray(start, float)[None, :2], np.asarray(goal, float)[None, :2]]
    verts += list(polygons)
    nodes = np.concatenate(verts)
    fixed = 2
    usable = np.ones(len(nodes), bool)
    inside_box = ((nodes[:, 0] >= xmin - EPS) & (nodes[:, 0] <= xmax + EPS)
                  & (nodes[:, 1] >= ymin - EPS) & (nodes[:, 1] <= ymax + EPS))
    usable[fixed:] &= inside_box[fixed:]
    for poly in polygons:
        usable[fixed:] &= ~strictly_inside(nodes[fixed:], poly)
    index = np.flatnonzero(usable)
    nodes = nodes[index]
    n = len(nodes)
    # Start or goal inside a grown body, or outside the box: nothing connects to it.
    cut_off = []
    for s in (0, 1):
        pt = nodes[s]
        bad = not (xmin - EPS <= pt[0] <= xmax + EPS and ymin - EPS <= pt[1] <= ymax + EPS)
        bad |= any(strictly_inside(pt[None], poly)[0] for poly in polygons)
        if bad:
            cut_off.append(s)
    test = twin(visible, "visibility:visible")
    # The pairs row block by row block, so that memory grows with the edges kept, not
    # with every pair (200 robots: 23 million pairs).
    keep_i, keep_j = [], []
    rows = max(1, PAIRS_BLOCK // max(n, 1))
    for a in range(0, n, rows):
        i, j = _pair_rows(n, a, a + rows)
        if not len(i):
            continue
        ok = np.ones(len(i), bool)
        if polygons:
            test(nodes[i], nodes[j], polygons, EPS, ok)
        for s in cut_off:
            ok &= (i != s) & (j != s)
        keep_i.append(i[ok])
        keep_j.append(j[ok])
    i = np.concatenate(keep_i) if keep_i else np.zeros(0, np.int64)
    j = np.concatenate(keep_j) if keep_j else np.zeros(0, np.int64)
    w = np.linalg.norm(nodes[i] - nodes[j], axis=1)
    # Zero-length edges (coincident vertices) still connect; keep them as tiny weights.
    w = np.maximum(w, 1e-15)
    from scipy.sparse import csr_matrix  # SciPy loads when a graph is built

    weights = csr_matrix((w, (i, j)), shape=(n, n))
    return Roadmap(nodes, weights)


@dataclass(frozen=True)
class Reference:
    """The exact decision and the shortest length, bracketed."""

    solvable: bool
    length: float  # the outer (feasible) polygon's length; inf when unsolvable
    lower: float  # the inner polygon's length: the true shortest lies in [lower, length]
    path: np.ndarray | None  # (P, 2) vertices of the feasible shortest path
    k: int  # arc subdivision used


def decide(start, goal, obstacles: ObstacleArrays, field_size, grow: float, *,
           k: int = 8, max_k: int = 64) -> Reference:
    """Whether a disc of radius ``grow`` can go from ``start`` to ``goal``, and how far.

    Exact: the outer polygons answer "yes" soundly and the inner polygons "no" soundly;
    ``k`` doubles while they disagree (a gap within a fraction of a millimetre of the
    disc's diameter). If they still disagree at ``max_k`` the answer is the sound "no"
    (the outer polygons', conservative by less than reach·(1/cos(π/4·max_k) − 1)).
    """
    length, width = field_size
    bounds = (grow, grow, length - grow, width - grow)
    while True:
        outer = roadmap(start, goal, grown_polygons(obstacles, grow, k, True), bounds)
        inner = roadmap(start, goal, grown_polygons(obstacles, grow, k, False), bounds)
        up, path = outer.shortest()
        low, _ = inner.shortest()
        if math.isfinite(up) == math.isfinite(low) or k >= max_k:
            return Reference(math.isfinite(up), up, low, path, k)
        k *= 2


def scenario_reference(scenario, k: int = 8) -> Reference:
    """``decide`` for a scenario's start, ball and obstacles with the robot's reach."""
    check_size(scenario, "the exact shortest-path reference")
    return decide(scenario.start[:2], scenario.goal, scenario.obstacle_arrays(),
                  scenario.field_size, scenario.robot_reach, k=k)


__all__ = ["MAX_OBSTACLES", "Reference", "Roadmap", "check_size", "decide", "grown_polygon",
           "grown_polygons", "roadmap", "scenario_reference", "strictly_inside", "visible"]
