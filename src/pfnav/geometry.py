"""Obstacles, the field rectangle and the robot's footprint.

Everything here broadcasts: a point is shape ``(2,)``, many points ``(..., 2)``, a pose
``(3,)`` = x, y, θ and many poses ``(..., 3)``. Units are SI (metres, radians).

Two kinds of distance live here:

* the distance from a *point* (the robot's centre) to an obstacle's body, with its
  gradient, which the repulsive fields use;
* the *gap* between the robot's footprint (a square of side ``robot_size`` turned by the
  heading θ) and an obstacle's body, which decides collisions and clearance.

The per-tick code takes points as one flat list instead, ``[x0, y0, x1, y1, …]``
(:func:`flat`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal, get_args

import numpy as np

from pfnav import checks

#: An obstacle body's shape.
Shape = Literal["point", "disc", "square"]
SHAPE_NAMES: tuple[str, ...] = get_args(Shape)
#: Shape codes, shared with the compiled kernel.
POINT, DISC, SQUARE = 0, 1, 2
SHAPES = {"point": POINT, "disc": DISC, "square": SQUARE}


@dataclass(frozen=True)
class Obstacle:
    """A fixed obstacle body.

    ``size`` is the body's width: a disc's diameter, a square's side (0 for a point).
    ``angle`` turns a square about its centre (radians). Checked at construction: a
    ScenarioError names the key (``obstacle.shape``, ...) and what is allowed.
    """

    center: tuple[float, float]
    shape: Shape = "point"
    size: float = 0.0
    angle: float = 0.0

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "center", checks.point(self.center, "obstacle.center", 2))
        checks.one_of(self.shape, SHAPE_NAMES, "obstacle.shape")
        set_(self, "size", checks.number(self.size, "obstacle.size", ge=0.0,
                                         le=checks.MAX_LENGTH))
        set_(self, "angle", checks.number(self.angle, "obstacle.angle",
                                          ge=-checks.MAX_COORDINATE,
                                          le=checks.MAX_COORDINATE))

    @property
    def half(self) -> float:
        """Half the body's width: a disc's radius, a square's half side, 0 for a point."""
        return 0.0 if self.shape == "point" else 0.5 * self.size

    @property
    def bounding_radius(self) -> float:
        """Radius of the smallest disc about the centre that holds the body."""
        return self.half * (math.sqrt(2.0) if self.shape == "square" else 1.0)


@dataclass(frozen=True, eq=False)
class ObstacleArrays:
    """Obstacles as parallel arrays, the form the fields and the kernel work on."""

    centers: np.ndarray  # (M, 2)
    kinds: np.ndarray  # (M,) int: POINT, DISC, SQUARE
    half: np.ndarray  # (M,) disc radius or square half side
    cos: np.ndarray  # (M,)
    sin: np.ndarray  # (M,)

    @classmethod
    def from_obstacles(cls, obstacles) -> ObstacleArrays:
        """The arrays of a sequence of Obstacles."""
        obstacles = tuple(obstacles)
        centers = np.array([o.center for o in obstacles], dtype=float).reshape(-1, 2)
        kinds = np.array([SHAPES[o.shape] for o in obstacles], dtype=np.int64)
        half = np.array([o.half for o in obstacles], dtype=float)
        angles = np.array([o.angle for o in obstacles], dtype=float)
        return cls(centers, kinds, half, np.cos(angles), np.sin(angles))

    def __len__(self) -> int:
        return len(self.kinds)

    @property
    def bounding_radius(self) -> np.ndarray:
        """Each body's bounding radius, ``(M,)``."""
        return np.where(self.kinds == SQUARE, math.sqrt(2.0), 1.0) * self.half


def box_sdf(local: np.ndarray, half) -> tuple[np.ndarray, np.ndarray]:
    """Signed distance from points in a box's own frame to an axis-aligned box.

    ``local`` is ``(..., 2)``, ``half`` the half side (broadcast against ``local[..., 0]``).
    Returns the distance (negative inside) and its gradient ``(..., 2)`` in the same frame.
    """
    px, py = local[..., 0], local[..., 1]
    ax = np.abs(px) - half
    ay = np.abs(py) - half
    ox = np.maximum(ax, 0.0)
    oy = np.maximum(ay, 0.0)
    outside = np.hypot(ox, oy)
    inside = np.minimum(np.maximum(ax, ay), 0.0)
    sx = np.where(px < 0.0, -1.0, 1.0)
    sy = np.where(py < 0.0, -1.0, 1.0)
    safe = np.where(outside > 0.0, outside, 1.0)
    gx = np.where(outside > 0.0, ox * sx / safe, np.where(ax >= ay, sx, 0.0))
    gy = np.where(outside > 0.0, oy * sy / safe, np.where(ax >= ay, 0.0, sy))
    return outside + inside, np.stack([gx, gy], axis=-1)


def body_distance(obstacles: ObstacleArrays, q) -> tuple[np.ndarray, np.ndarray]:
    """Signed distance from points ``q`` ``(..., 2)`` to each obstacle's body.

    Returns ``d`` of shape ``(..., M)`` (negative inside a body) and ``∇d`` of shape
    ``(..., M, 2)``. A point obstacle is a disc of radius 0.
    """
    q = np.asarray(q, dtype=float)
    v = q[..., None, :] - obstacles.centers  # (..., M, 2)
    r = np.linalg.norm(v, axis=-1)
    safe_r = np.where(r > 0.0, r, 1.0)
    disc_d = r - obstacles.half
    disc_g = np.where((r > 0.0)[..., None], v / safe_r[..., None], 0.0)

    c, s = obstacles.cos, obstacles.sin
    local = np.stack([c * v[..., 0] + s * v[..., 1], -s * v[..., 0] + c * v[..., 1]], axis=-1)
    box_d, box_gl = box_sdf(local, obstacles.half)
    box_g = np.stack(
        [c * box_gl[..., 0] - s * box_gl[..., 1], s * box_gl[..., 0] + c * box_gl[..., 1]],
        axis=-1,
    )
    square = obstacles.kinds == SQUARE
    d = np.where(square, box_d, disc_d)
    g = np.where(square[..., None], box_g, disc_g)
    return d, g


def grid_body_distances(obstacles: ObstacleArrays, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """:func:`body_distance`'s distances at the nodes ``(x[i], y[j])``, ``(nx, ny, M)``.

    Without the gradients, in blocks of rows so that the temporaries stay a few times the
    size of one block's distances. ``compiled.geometry.grid_body_distances`` is its twin
    (the same operations, so the same bits).
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    xy = np.stack(np.meshgrid(x, y, indexing="ij"), axis=-1)
    rows = max(1, 2_000_000 // (max(len(y), 1) * max(len(obstacles), 1)))
    return np.concatenate([body_distance(obstacles, xy[i:i + rows])[0]
                           for i in range(0, len(x), rows)])


def center_distance(obstacles: ObstacleArrays, q) -> tuple[np.ndarray, np.ndarray]:
    """The paper's distance: from ``q`` to each obstacle's centre, with its gradient."""
    q = np.asarray(q, dtype=float)
    v = q[..., None, :] - obstacles.centers
    r = np.linalg.norm(v, axis=-1)
    safe_r = np.where(r > 0.0, r, 1.0)
    return r, np.where((r > 0.0)[..., None], v / safe_r[..., None], 0.0)


def square_corners(poses, half) -> np.ndarray:
    """Corners ``(..., 4, 2)`` of squares of half side ``half`` at poses ``(..., 3)``."""
    poses = np.asarray(poses, dtype=float)
    c, s = np.cos(poses[..., 2]), np.sin(poses[..., 2])
    ux = np.array([1.0, -1.0, -1.0, 1.0]) * half
    uy = np.array([1.0, 1.0, -1.0, -1.0]) * half
    x = poses[..., 0, None] + c[..., None] * ux - s[..., None] * uy
    y = poses[..., 1, None] + s[..., None] * ux + c[..., None] * uy
    return np.stack([x, y], axis=-1)


def _to_frame(points, center, cos, sin):
    """Points ``(..., 2)`` expressed in frames at ``center`` turned by (cos, sin)."""
    v = points - center
    return np.stack(
        [cos * v[..., 0] + sin * v[..., 1], -sin * v[..., 0] + cos * v[..., 1]], axis=-1
    )


def footprint_gaps(poses, robot_half: float, obstacles: ObstacleArrays) -> np.ndarray:
    """Gap between the robot's square footprint and each obstacle body.

    ``poses`` is ``(..., 3)``; returns ``(..., M)``. The gap is the Euclidean distance
    between the two shapes when they are apart, and minus the penetration depth when they
    overlap (for two squares, the separating-axis overlap). A gap ≤ 0 is a collision.
    """
    poses = np.asarray(poses, dtype=float)
    p = poses[..., None, :2]  # (..., 1, 2)
    rc = np.cos(poses[..., 2])[..., None]
    rs = np.sin(poses[..., 2])[..., None]

    # Discs and points: distance from the obstacle centre to the robot square.
    centers_local = _to_frame(obstacles.centers, p, rc, rs)  # (..., M, 2)
    disc_gap = box_sdf(centers_local, robot_half)[0] - obstacles.half

    # Squares: separating axes for the overlap, vertex-to-box distances when apart.
    robot = square_corners(poses, robot_half)[..., None, :, :]  # (..., 1, 4, 2)
    oc, os_ = obstacles.cos, obstacles.sin
    obstacle_poses = np.concatenate(
        [obstacles.centers, np.arctan2(os_, oc)[:, None]], axis=-1
    )
    others = square_corners(obstacle_poses, obstacles.half[:, None])  # (M, 4, 2)
    rob_in_obs = box_sdf(
        _to_frame(robot, obstacles.centers[:, None, :], oc[:, None], os_[:, None]),
        obstacles.half[:, None],
    )[0].min(axis=-1)
    obs_in_rob = box_sdf(
        _to_frame(others, p[..., None, :], rc[..., None], rs[..., None]), robot_half
    )[0].min(axis=-1)
    apart = np.minimum(rob_in_obs, obs_in_rob)

    robot_axes = np.stack([np.concatenate([rc, rs], -1), np.concatenate([-rs, rc], -1)], -2)
    obstacle_axes = np.stack([np.stack([oc, os_], -1), np.stack([-os_, oc], -1)], -2)
    robot_axes, obstacle_axes = np.broadcast_arrays(robot_axes[..., None, :, :], obstacle_axes)
    axes = np.concatenate([robot_axes, obstacle_axes], axis=-2)  # (..., M, 4, 2)
    rob_proj = (axes[..., :, None, :] * robot[..., None, :, :]).sum(-1)  # (..., M, 4, 4)
    obs_proj = (axes[..., :, None, :] * others[:, None, :, :]).sum(-1)
    separation = np.maximum(
        obs_proj.min(-1) - rob_proj.max(-1), rob_proj.min(-1) - obs_proj.max(-1)
    ).max(-1)
    square_gap = np.where(separation > 0.0, apart, separation)
    return np.where(obstacles.kinds == SQUARE, square_gap, disc_gap)


#: Gaps computed at once at most by :func:`pose_gaps` (poses × bodies): its temporaries
#: stay some tens of MB however long the path and however many the bodies.
GAP_BLOCK = 50_000


def pose_gaps(poses, robot_half: float, obstacles: ObstacleArrays
              ) -> tuple[np.ndarray, np.ndarray]:
    """For each pose of ``poses`` ``(N, 3)``: the smallest footprint gap to any body, and
    the first body it overlaps (-1: none).

    :func:`footprint_gaps` reduced over the bodies, block of poses after block, so that
    memory grows with the path and the bodies, not with their product.
    ``compiled.geometry.pose_gaps`` is its twin (the same gaps, so the same results).
    """
    poses = np.asarray(poses, dtype=float).reshape(-1, 3)
    n, m = len(poses), len(obstacles)
    smallest = np.full(n, np.inf)
    first = np.full(n, -1, dtype=np.int64)
    if m == 0:
        return smallest, first
    rows = max(1, GAP_BLOCK // m)
    for a in range(0, n, rows):
        gaps = footprint_gaps(poses[a:a + rows], robot_half, obstacles)
        smallest[a:a + rows] = gaps.min(axis=1)
        hit = gaps < 0.0
        some = hit.any(axis=1)
        block = first[a:a + rows]
        block[some] = hit[some].argmax(axis=1)
    return smallest, first


def wall_gap(poses, robot_half: float, size) -> np.ndarray:
    """How far inside the field the robot's footprint stays (negative: it leaves)."""
    corners = square_corners(poses, robot_half)
    length, width = size
    x, y = corners[..., 0], corners[..., 1]
    return np.minimum.reduce([x, length - x, y, width - y]).min(axis=-1)


@dataclass(frozen=True, eq=False)
class World:
    """What collides with what: the field rectangle, the obstacles, the robot's size."""

    size: tuple[float, float]
    obstacles: ObstacleArrays
    robot_size: float
    _broad: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        reach = self.obstacles.bounding_radius + self.robot_half * math.sqrt(2.0)
        object.__setattr__(self, "_broad", reach)

    @property
    def robot_half(self) -> float:
        """Half the robot's side."""
        return 0.5 * self.robot_size

    def collision(self, pose) -> int | None:
        """What the footprint at ``pose`` hits: -1 a wall, an obstacle index, or None."""
        pose = np.asarray(pose, dtype=float)
        if wall_gap(pose, self.robot_half, self.size) < 0.0:
            return -1
        if len(self.obstacles) == 0:
            return None
        near = np.linalg.norm(self.obstacles.centers - pose[:2], axis=-1) < self._broad
        if not near.any():
            return None
        gaps = footprint_gaps(pose, self.robot_half, self.obstacles)
        hit = np.flatnonzero(near & (gaps < 0.0))
        return int(hit[0]) if hit.size else None

    def clearance(self, poses) -> np.ndarray:
        """Smallest footprint-to-obstacle gap at each pose (inf with no obstacles)."""
        poses = np.asarray(poses, dtype=float)
        if len(self.obstacles) == 0:
            return np.full(poses.shape[:-1], np.inf)
        return footprint_gaps(poses, self.robot_half, self.obstacles).min(axis=-1)


def flat(points) -> list[float]:
    """Points as one flat list of floats: [x0, y0, x1, y1, ...] (an (N, 2) array's
    ``ravel``, or a list of pairs), with no object made per point beyond its floats."""
    if hasattr(points, "ravel"):
        return points.ravel().tolist()
    out: list[float] = []
    for p in points:
        out.append(float(p[0]))
        out.append(float(p[1]))
    return out
