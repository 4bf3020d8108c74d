"""A camera frame's inputs to the Navigator, checked cheaply once a tick.

``Navigator.step`` (and ``direction``, ``approach_direction``) take the pose, the ball, the
other robots' centres and the velocities as tuples, lists or arrays. A frame the camera
got wrong must not be driven on: a wrong shape, a string or None where numbers go, NaN or
inf anywhere, or a position or a velocity beyond ±``BOUND`` is a ScenarioError (a
ValueError) that names the argument and says what it should be.

The common frame (tuples, lists, float arrays) takes a fast path: each value made a float
as it is unpacked, and one ``math.hypot`` over them all (NaN or inf where one is; within
BOUND only where each is). Anything else, or anything that fails there, takes the thorough
one (``_array``: any array-like, through numpy), which gives the same floats or the error.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from numbers import Real

import numpy as np

from pfnav import checks
from pfnav.errors import ScenarioError
from pfnav.robot.approach import intercept

#: A frame's positions (m) and velocities (m/s) lie within ±this, as a scenario's
#: coordinates do: every square a step takes stays finite (a pose at 1e300 is refused,
#: not squared into an OverflowError or an inf).
BOUND = checks.MAX_COORDINATE
#: Where ``step``'s (and ``direction``'s) errors say they come from.
SOURCE = "Navigator.step"
_INF = math.inf
_hypot = math.hypot
_ARRAY, _F64 = np.ndarray, np.dtype(np.float64)


def _what(value: object) -> str:
    """How an error quotes a bad argument: a scalar, a string or a mapping as itself (cut
    short), anything else by its type."""
    if value is None or isinstance(value, (str, bytes, Real, Mapping)):
        return checks.show(value)
    return f"a {type(value).__name__}"


def _array(value: object, key: str, what: str, size: int | None, unit: str) -> list[float]:
    """The slow, thorough check of one argument of a frame (``inputs`` comes here only
    where its fast path meets something it does not take): ``value`` as an array of finite
    numbers of shape (``size``,), or (N, 2) where ``size`` is None, its positions or
    velocities (the first two columns) within ±BOUND ``unit``; its values as a flat list
    of floats, or a ScenarioError naming ``key`` and saying ``what`` it should be."""
    expected = f"expected {what}"

    def error(got: str) -> ScenarioError:
        return ScenarioError(f"{expected} (got {got})", source=SOURCE, key=key)

    if value is None or isinstance(value, (str, bytes, Mapping, set, frozenset)):
        raise error(_what(value))
    try:
        a = np.asarray(value)
    except (TypeError, ValueError):  # numpy's "inhomogeneous shape"
        raise error(f"a ragged {type(value).__name__}") from None
    if a.ndim == 0:
        raise error(_what(value))
    good = a.shape == (size,) if size is not None else (
        a.ndim == 2 and a.shape[1] == 2 or a.shape == (0,))
    if not good:  # poses for centres is the likely slip: say so
        poses = size is None and a.ndim == 2 and a.shape[1] == 3
        raise error(f"shape {a.shape}{'; the centres (x, y), not poses' if poses else ''}")
    if a.dtype.kind in "cmMV":  # complex (its imaginary part would be dropped), times
        raise error(f"an array of {a.dtype}")
    try:
        a = a.astype(np.float64)
    except (TypeError, ValueError, OverflowError):
        raise error(f"a {type(value).__name__} that does not convert to floats") from None
    bad = ~np.isfinite(a)
    if bad.any():
        at = [int(i) for i in np.argwhere(bad)[0]]
        raise error(f"{checks.show(float(a[tuple(at)]))} at {at}")
    out = np.abs(a[..., :2]) > BOUND  # a pose's heading is an angle: finite is enough
    if out.any():
        at = [int(i) for i in np.argwhere(out)[0]]
        raise ScenarioError(f"expected values within ±{BOUND:.0f} {unit} (got "
                            f"{checks.show(float(a[tuple(at)]))} at {at})", source=SOURCE, key=key)
    return a.ravel().tolist()


def angle(value: object, key: str) -> float:
    """An angle (radians) as a finite float, or a ScenarioError."""
    if isinstance(value, bool) or not isinstance(value, Real) or not math.isfinite(value):
        raise ScenarioError(f"expected an angle in radians, a finite number, or None (got "
                            f"{_what(value)})", source=SOURCE, key=key)
    return float(value)


def _points(points) -> list[float]:
    """The fast path of ``inputs`` for a list of points: a list or tuple of pairs, or an
    (N, 2) float array, as one flat list of floats (not yet checked for NaN, inf or the
    bound); a TypeError or ValueError (no message: ``_array`` then says what is wrong) for
    anything else."""
    kind = type(points)
    if kind is list or kind is tuple:
        out: list[float] = []
        append = out.append
        for px, py in points:  # exactly two a point, or a ValueError
            append(float(px))
            append(float(py))
        return out
    if kind is np.ndarray:
        _, two = points.shape  # (N, 2), or a ValueError
        if two == 2 and points.dtype.kind == "f":  # (ints, objects: ``_array`` makes floats)
            return points.ravel().tolist()
    raise TypeError


def inputs(nav, pose, goal, obstacles, obstacle_velocities, goal_velocity):
    """A frame's inputs to the Navigator ``nav`` as plain floats, once, checked: the pose,
    the ball, the aim point (where a rolling ball can be met), the obstacles and their
    velocities as flat lists, and the ball's velocity (or None); a ScenarioError naming the
    argument that is wrong. ``Navigator._inputs`` is this function, bound."""
    try:
        kind = type(pose)
        if kind is not tuple and kind is not list and not (
                kind is np.ndarray and pose.shape == (3,) and pose.dtype.kind == "f"):
            raise TypeError
        x, y, theta = pose
        x, y, theta = float(x), float(y), float(theta)
        kind = type(goal)
        if kind is not tuple and kind is not list and not (
                kind is np.ndarray and goal.shape == (2,) and goal.dtype.kind == "f"):
            raise TypeError
        bx, by = goal
        bx, by = float(bx), float(by)
        kind = type(obstacles)
        if kind is list or kind is tuple:  # ``_points``, inlined for the common case
            flat: list[float] = []
            append = flat.append
            for px, py in obstacles:
                append(float(px))
                append(float(py))
        elif kind is _ARRAY and obstacles.dtype is _F64 and obstacles.shape[1:] == (2,):
            flat = obstacles.ravel().tolist()  # an (N, 2) float array
        else:
            flat = _points(obstacles)
        speeds: list[float] | None = None
        gv: tuple[float, float] | None = None
        if obstacle_velocities is None and goal_velocity is None:
            norm = _hypot(x, y, bx, by, *flat)
        else:
            kind = type(obstacle_velocities)
            if kind is list or kind is tuple:  # ``_points`` again
                moving: list[float] = []
                append = moving.append
                for px, py in obstacle_velocities:
                    append(float(px))
                    append(float(py))
                speeds = moving
            elif obstacle_velocities is not None:
                speeds = _points(obstacle_velocities)
            if goal_velocity is not None:
                kind = type(goal_velocity)
                if kind is not tuple and kind is not list and not (
                        kind is np.ndarray and goal_velocity.shape == (2,)
                        and goal_velocity.dtype.kind == "f"):
                    raise TypeError
                gvx, gvy = goal_velocity
                gv = float(gvx), float(gvy)
            norm = _hypot(x, y, bx, by, *flat, *(speeds or ())) if gv is None else _hypot(
                x, y, bx, by, *flat, *(speeds or ()), *gv)
        # One C call for NaN, inf and the bound: the Euclidean norm of every position
        # and velocity (NaN or inf where one is) within BOUND holds each within it. A
        # norm beyond it with each value within (thousands of robots, or a field of
        # hundreds of metres) is ``_array``'s to take, a few µs slower.
        if not (norm <= BOUND and -_INF < theta < _INF):
            raise ValueError
    except (TypeError, ValueError, OverflowError):
        points = "an (N, 2) array of finite numbers"
        x, y, theta = _array(pose, "pose", "(x, y, theta), 3 finite numbers", 3, "m")
        bx, by = _array(goal, "goal", "(x, y), 2 finite numbers", 2, "m")
        flat = _array(obstacles, "obstacles", points, None, "m")
        speeds = None if obstacle_velocities is None else _array(
            obstacle_velocities, "obstacle_velocities", points, None, "m/s")
        gv = None
        if goal_velocity is not None:
            gvx, gvy = _array(goal_velocity, "goal_velocity", "(vx, vy), 2 finite numbers",
                              2, "m/s")
            gv = gvx, gvy
    if speeds is not None and len(speeds) != len(flat):
        raise ScenarioError(f"{len(speeds) // 2} velocities for {len(flat) // 2} "
                            "obstacles", source=SOURCE, key="obstacle_velocities")
    gx, gy = bx, by
    if gv is not None:
        gx, gy = intercept(x, y, bx, by, gv[0], gv[1], nav.cruise, nav.horizon,
                           nav.field_size, nav.robot.reach)
    return x, y, theta, bx, by, gx, gy, flat, speeds, gv
