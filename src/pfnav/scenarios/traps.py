"""Seeded structured traps: the scenes where the paper's descent is known to struggle.

* ``barrier``: a bent line of robots between start and ball, hollow toward the start,
  like Experiment III; the way is around either end.
* ``u``: a U of five robots around the start, open away from the ball.
* ``gap-wall``: a wall of robots across the whole field with one gap of 1.1 to 3 robot
  widths between two bodies (axis-aligned squares); the start on one side, the ball on
  the other. A gap under 2·reach (√2 ≈ 1.41 widths) is closed to the robot's enclosing
  disc, so those scenes count as having no collision-free path (``shortest.py``).
* ``near-ball``: a random soccer scene with the ball moved within d0 of a robot or of a
  wall.

Every generator takes a seed or a ``numpy.random.Generator`` and returns a Scenario whose
start and ball pass the scenario checks (``check_placement``).
"""

from __future__ import annotations

import math

import numpy as np

from pfnav.errors import ScenarioError, unknown
from pfnav.geometry import Obstacle
from pfnav.scenarios.model import FIELD_SIZE, ROBOT_SIZE, Params, Scenario
from pfnav.scenarios.random import as_generator, random_soccer
from pfnav.scenarios.schema import check_placement

MAX_TRIES = 1000


def _inside(points, field_size, margin) -> bool:
    pts = np.atleast_2d(points)
    length, width = field_size
    return bool(((pts[:, 0] >= margin) & (pts[:, 0] <= length - margin)
                 & (pts[:, 1] >= margin) & (pts[:, 1] <= width - margin)).all())


def _scene(start, goal, centers, name, description, *, heading=0.0, angles=None,
           params=None, robot_size=ROBOT_SIZE, field_size=FIELD_SIZE) -> Scenario | None:
    """A Scenario, or None when the start or ball fail the placement checks."""
    angles = np.zeros(len(centers)) if angles is None else angles
    obstacles = tuple(Obstacle((float(c[0]), float(c[1])), "square", robot_size, float(a))
                      for c, a in zip(centers, angles))
    s = Scenario(start=(float(start[0]), float(start[1]), float(heading)),
                 goal=(float(goal[0]), float(goal[1])), obstacles=obstacles,
                 params=params or Params(), field_size=field_size, robot_size=robot_size,
                 name=name, description=description)
    try:
        check_placement(s)
    except ScenarioError:
        return None
    return s


def _clear(point, centers, distance) -> bool:
    return all(math.dist(point, c) >= distance for c in centers)


def barrier_trap(seed=0, *, name: str = "barrier") -> Scenario:
    """Five robots on an arc between start and ball, hollow toward the start."""
    rng = as_generator(seed)
    p = Params()
    reach = 0.5 * ROBOT_SIZE * math.sqrt(2.0)
    for _ in range(MAX_TRIES):
        ball = rng.uniform([0.2, 0.2], [1.3, 1.1])
        toward = rng.uniform(-math.pi, math.pi)  # from the ball toward the start
        u = np.array([math.cos(toward), math.sin(toward)])
        n = np.array([-u[1], u[0]])
        gap = rng.uniform(0.18, 0.28)  # ball to the barrier's middle
        bend = rng.uniform(0.02, 0.06)  # how far the ends reach back toward the ball
        spacing = rng.uniform(0.11, 0.13)  # centre to centre: no disc passes between
        offsets = np.arange(-2, 3) * spacing
        centers = [ball + u * (gap - bend * (o / (2 * spacing)) ** 2) + n * o for o in offsets]
        start = ball + u * (gap + rng.uniform(0.14, 0.2)) + n * rng.uniform(-0.03, 0.03)
        if not _inside(np.vstack(centers + [start, ball]), FIELD_SIZE, reach + 0.01):
            continue
        if not (_clear(start, centers, p.d0) and _clear(ball, centers, p.d0)):
            continue
        s = _scene(start, ball, centers, name, "barrier of robots between start and ball",
                   heading=toward + math.pi, angles=rng.uniform(-math.pi, math.pi, 5))
        if s is not None:
            return s
    raise ScenarioError(f"could not place a barrier trap in {MAX_TRIES} tries", key="barrier")


def u_trap(seed=0, *, name: str = "u") -> Scenario:
    """Five robots in a U about the start (radius 0.16 m), open away from the ball."""
    rng = as_generator(seed)
    reach = 0.5 * ROBOT_SIZE * math.sqrt(2.0)
    for _ in range(MAX_TRIES):
        start = rng.uniform([0.25, 0.25], [1.25, 1.05])
        toward = rng.uniform(-math.pi, math.pi)  # from the start toward the ball
        radius = rng.uniform(0.15, 0.17)
        angles = toward + np.radians([-90.0, -45.0, 0.0, 45.0, 90.0])
        centers = [start + radius * np.array([math.cos(a), math.sin(a)]) for a in angles]
        ball = start + rng.uniform(0.35, 0.6) * np.array([math.cos(toward), math.sin(toward)])
        if not _inside(np.vstack(centers + [start, ball]), FIELD_SIZE, reach + 0.01):
            continue
        if not _clear(ball, centers, Params().d0):
            continue
        s = _scene(start, ball, centers, name, "U of robots around the start",
                   heading=float(toward), angles=angles)
        if s is not None:
            return s
    raise ScenarioError(f"could not place a U trap in {MAX_TRIES} tries", key="u")


def gap_wall(seed=0, *, gap: float | None = None, name: str = "gap-wall") -> Scenario:
    """A wall of robots across the field (x fixed) with one gap of ``gap`` robot widths.

    ``gap`` defaults to a uniform draw in [1.1, 3]. The robots are axis-aligned squares
    face to face, the first and last against the field's walls.
    """
    rng = as_generator(seed)
    length, width = FIELD_SIZE
    s_ = ROBOT_SIZE
    g = float(rng.uniform(1.1, 3.0)) if gap is None else float(gap)
    x = float(rng.uniform(0.5, 1.0))
    lo = float(rng.uniform(0.25, width - 0.25 - g * s_))  # the gap's lower edge
    hi = lo + g * s_
    centers = []
    y = lo - 0.5 * s_
    while y > -0.5 * s_:
        centers.append((x, y))
        y -= s_
    y = hi + 0.5 * s_
    while y < width + 0.5 * s_:
        centers.append((x, y))
        y += s_
    # Keep the bodies overlapping the field only: a centre beyond the wall adds nothing.
    centers = [c for c in centers if -0.5 * s_ < c[1] < width + 0.5 * s_]
    for _ in range(MAX_TRIES):
        start = (float(rng.uniform(0.1, x - 0.2)), float(rng.uniform(0.1, width - 0.1)))
        ball = (float(rng.uniform(x + 0.2, length - 0.1)), float(rng.uniform(0.1, width - 0.1)))
        s = _scene(start, ball, centers, name,
                   f"wall of robots with a gap of {g:.2f} robot widths",
                   heading=float(rng.uniform(-math.pi, math.pi)))
        if s is not None:
            return s
    raise ScenarioError(f"could not place a gap wall in {MAX_TRIES} tries", key="gap-wall")


def near_ball(seed=0, *, name: str = "near-ball") -> Scenario:
    """A random soccer scene with the ball within d0 of a robot's centre or of a wall."""
    rng = as_generator(seed)
    d0 = Params().d0
    reach = 0.5 * ROBOT_SIZE * math.sqrt(2.0)
    length, width = FIELD_SIZE
    for _ in range(MAX_TRIES):
        base = random_soccer(rng, name=name)
        if rng.uniform() < 0.5:
            robot = base.obstacles[int(rng.integers(len(base.obstacles)))]
            a = rng.uniform(-math.pi, math.pi)
            r = rng.uniform(0.5 * ROBOT_SIZE * math.sqrt(2.0) + 0.005, d0)
            ball = np.array(robot.center) + r * np.array([math.cos(a), math.sin(a)])
            what = "a robot"
        else:
            side = int(rng.integers(4))
            off = rng.uniform(reach, d0)
            ball = np.array([rng.uniform(reach, length - reach), rng.uniform(reach, width - reach)])
            ball[side // 2] = off if side % 2 == 0 else (length, width)[side // 2] - off
            what = "a wall"
        if not _inside(ball, FIELD_SIZE, reach):
            continue
        s = _scene(base.start[:2], ball, [o.center for o in base.obstacles], name,
                   f"random soccer scene, the ball within d0 of {what}",
                   heading=base.start[2], angles=[o.angle for o in base.obstacles])
        if s is not None and not (s.start[0] == ball[0] and s.start[1] == ball[1]):
            return s
    raise ScenarioError(f"could not place a ball near a robot or a wall in {MAX_TRIES} tries",
                        key="near-ball")


TRAPS = {"barrier": barrier_trap, "u": u_trap, "gap-wall": gap_wall, "near-ball": near_ball}


def trap_scenes(kind: str, n: int, seed=0) -> list[Scenario]:
    """``n`` traps of one kind from one seed; scene ``i`` is named ``{kind}-{seed}-{i}``."""
    rng = as_generator(seed)
    make = TRAPS.get(kind)
    if make is None:
        raise unknown("trap", kind, TRAPS, key="kind")
    return [make(rng, name=f"{kind}-{seed}-{i}") for i in range(n)]
