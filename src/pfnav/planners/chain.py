"""Chaining several legs (descents, walks) into one checked plan.

A method that escapes a minimum, or follows waypoints, builds its path from pieces. The
outcome of the whole is decided here, once, on the whole path: ``reached`` only if the
final pose is within the scenario's tolerance of the ball and no pose of the path
collides (the robot's true square footprint at the path's heading, against the obstacle
bodies and the field's boundary).
"""

from __future__ import annotations

import numpy as np

from pfnav.geometry import World, pose_gaps, wall_gap
from pfnav.planners.engine import twin
from pfnav.planners.result import Outcome, PlanResult, path_length
from pfnav.planners.step import Goal

#: Poses whose footprint corners are checked against the walls at once (a block of
#: temporaries of some tens of MB, however long the path).
WALL_BLOCK = 500_000


def body_gaps(world: World, path: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """Along ``path``: each pose's smallest footprint-to-body gap and the first body it
    overlaps (-1: none); None with no bodies. Memory grows with the path, not with the
    path times the bodies. Compiled, but for ``engine="reference"``."""
    if not len(world.obstacles):
        return None
    gaps = twin(pose_gaps, "geometry:pose_gaps")
    return gaps(path, world.robot_half, world.obstacles)


def first_collision(world: World, path: np.ndarray,
                    gaps: tuple[np.ndarray, np.ndarray] | None = None
                    ) -> tuple[int, int] | None:
    """The first pose of ``path`` ``(N, 3)`` that collides, and what it hits (-1: wall);
    ``gaps`` are ``body_gaps(world, path)`` where the caller has them already."""
    bad_wall = np.concatenate([
        wall_gap(path[a:a + WALL_BLOCK], world.robot_half, world.size) < 0.0
        for a in range(0, len(path), WALL_BLOCK)]) if len(path) else np.zeros(0, bool)
    if gaps is None:
        gaps = body_gaps(world, path)
    bad_obs = gaps[1] >= 0 if gaps is not None else np.zeros(len(path), bool)
    bad = np.flatnonzero(bad_wall | bad_obs)
    if not bad.size:
        return None
    i = int(bad[0])
    if bad_wall[i] or gaps is None:
        return i, -1
    return i, int(gaps[1][i])


class Chain:
    """Poses appended leg after leg; each leg starts where the last one ended."""

    def __init__(self, start):
        self.legs: list[np.ndarray] = [np.asarray(start, dtype=float).reshape(1, 3)]
        self.steps = 0

    @property
    def pose(self) -> np.ndarray:
        """The last pose so far."""
        return self.legs[-1][-1]

    def add(self, leg: np.ndarray) -> None:
        """Append a leg whose first pose is the current pose (it is not repeated)."""
        leg = np.asarray(leg, dtype=float)
        if len(leg) > 1:
            self.legs.append(leg[1:])
            self.steps += len(leg) - 1

    def path(self) -> np.ndarray:
        """Every pose, leg after leg, ``(N, 3)``."""
        return np.concatenate(self.legs)


def finish(scenario, chain: Chain, method_name: str, unreached: Outcome,
           minimum=None, **diagnostics) -> PlanResult:
    """The PlanResult of a chained path, its outcome decided on the whole path."""
    world = scenario.world()
    path = chain.path()
    hit = None
    gaps = body_gaps(world, path)  # once, for the collision test and the clearance
    collided = first_collision(world, path, gaps)
    goal = Goal(scenario.goal[0], scenario.goal[1], scenario.tolerance)
    if collided is not None:
        i, hit = collided
        path = path[: i + 1]
        gaps = (gaps[0][: i + 1], gaps[1][: i + 1]) if gaps is not None else None
        outcome = Outcome.COLLISION
        minimum = None
    elif goal.reached(float(path[-1, 0]), float(path[-1, 1])):
        outcome, minimum = Outcome.REACHED, None
    else:
        outcome = unreached
    if outcome is not Outcome.LOCAL_MINIMUM:
        minimum = None
    return PlanResult(
        outcome=outcome,
        path=path,
        length=path_length(path),
        min_clearance=None if gaps is None else float(gaps[0].min()),
        scenario=scenario.name,
        method=method_name,
        minimum=None if minimum is None else (float(minimum[0]), float(minimum[1])),
        hit=hit,
        diagnostics=diagnostics,
    )
