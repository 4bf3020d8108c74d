"""The paper's "higher hierarchy control instance": a global planner hands out
intermediate goals, and the paper's own field drives the robot from one to the next.

The global planner is the shortest path of a visibility (tangent) graph
(``shortest.roadmap``). Its vertices become the intermediate goals, and each leg is the
paper's descent, eq. (6), from the robot's pose to the next goal
(``descend_scenario(scenario, goal=waypoint, start=pose)``), with a loose tolerance
(``WAYPOINT_TOLERANCE``) at intermediate goals and the scenario's at the ball.

Where the waypoints go matters, because the paper's barrier, eq. (3), stops the robot
short of any goal inside an obstacle's influence distance d0 (the attraction ξ‖q − q_g‖
is below 2 on this field; the barrier's slope within d0 is in the hundreds). So the
planner first keeps every leg out of the barriers: obstacles grown to the influence zone
(d0 + ``ZONE_MARGIN`` from each centre with the paper's centre distance; the body grown by
the reach and d0 with ``distance: body``), where the paper's field is pure attraction and
each leg runs straight. When that leaves no way (a gap narrower than 2·d0, a ball within
d0 of a robot), the higher layer plans for the robot's true disc instead (bodies grown
by the reach plus ``SAFETY``) and lowers the field's d0 for the legs to what the path's
narrowest passage allows; ``diagnostics['d0']`` says which d0 drove the robot. A start
inside the bodies grown for the disc (valid for the square, but too close to turn on the
spot) first backs straight out along the robot's heading (``_back_out``).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from pfnav.geometry import POINT, ObstacleArrays, body_distance, center_distance
from pfnav.planners.chain import Chain, finish
from pfnav.planners.engine import descend_scenario
from pfnav.planners.registry import method
from pfnav.planners.result import Outcome
from pfnav.planners.shortest import check_size, grown_polygons, roadmap, strictly_inside

WAYPOINT_TOLERANCE = 0.001  # m
ZONE_MARGIN = 0.005  # m beyond d0
SAFETY = 0.002  # m beyond the reach, for the fallback plan
MIN_D0 = 1e-3
BACK_OUT_MARGIN = 0.001  # m beyond the grown body, where a back-out ends


def _as_points(obstacles: ObstacleArrays) -> ObstacleArrays:
    n = len(obstacles)
    return ObstacleArrays(obstacles.centers, np.full(n, POINT, np.int64), np.zeros(n),
                          np.ones(n), np.zeros(n))


def _waypoints(scenario, obstacles: ObstacleArrays, grow: float, wall: float):
    length, width = scenario.field_size
    polys = grown_polygons(obstacles, grow, k=8, outer=True)
    graph = roadmap(scenario.start[:2], scenario.goal, polys,
                    (wall, wall, length - wall, width - wall))
    return graph.shortest()


def _back_out(scenario, grow: float):
    """A start valid for the square can lie inside a body grown by the disc that holds the
    footprint at any heading (a robot face to face with another, up to robot_reach −
    robot_size/2 = 1.55 cm in), where it cannot turn on the spot. Returns the straight
    way out that a differential-drive robot can take, forward or backward along its
    heading (poses δ apart, the heading kept), to the first point outside every grown
    body plus BACK_OUT_MARGIN, the shorter of the two; None when the start is outside
    them all or neither way leaves within 2·grow. ``finish`` checks the square along it."""
    obstacles = scenario.obstacle_arrays()
    start = np.asarray(scenario.start, dtype=float)
    polys = grown_polygons(obstacles, grow, k=8, outer=True)
    if not any(strictly_inside(start[None, :2], poly)[0] for poly in polys):
        return None
    delta = scenario.params.delta
    reach = np.arange(1, int(math.ceil(2.0 * grow / delta)) + 1) * delta
    heading = np.array([math.cos(start[2]), math.sin(start[2])])
    best = None
    for way in (heading, -heading):
        points = start[:2] + reach[:, None] * way
        free = np.ones(len(points), bool)
        for poly in polys:
            free &= ~strictly_inside(points, poly)
        if free.any() and (best is None or np.argmax(free) < best[0]):
            best = (int(np.argmax(free)), way)
    if best is None:
        return None
    end = best[0] + 1 + int(math.ceil(BACK_OUT_MARGIN / delta))
    points = start[:2] + np.arange(0, end + 1)[:, None] * delta * best[1]
    return np.column_stack([points, np.full(len(points), start[2])])


def _zone_plan(scenario):
    """Waypoints outside every barrier of the paper's field, or None."""
    p = scenario.params
    reach = scenario.robot_reach
    wall = reach
    if scenario.walls is not None:
        wall = max(wall, reach + scenario.walls.d0 + ZONE_MARGIN)
    obstacles = scenario.obstacle_arrays()
    if scenario.distance == "center":
        # The zone disc must also hold the grown body, or a leg could touch it.
        need = obstacles.bounding_radius + reach + ZONE_MARGIN if len(obstacles) else 0.0
        grow = max(p.d0 + ZONE_MARGIN, float(np.max(need)) if len(obstacles) else 0.0)
        length, path = _waypoints(scenario, _as_points(obstacles), grow, wall)
    else:
        length, path = _waypoints(scenario, obstacles, reach + p.d0 + ZONE_MARGIN, wall)
    return path


def _narrowest(scenario, path: np.ndarray) -> float:
    """The smallest distance, as the paper's field measures it, from the path to a body."""
    obstacles = scenario.obstacle_arrays()
    if not len(obstacles):
        return math.inf
    pts = [path[0]]
    for a, b in zip(path[:-1], path[1:]):
        n = max(2, int(math.ceil(np.linalg.norm(b - a) / 0.001)))
        pts.append(a + np.linspace(0.0, 1.0, n)[:, None] * (b - a))
    points = np.vstack([np.atleast_2d(x) for x in pts])
    if scenario.distance == "center":
        d, _ = center_distance(obstacles, points)
    else:
        d, _ = body_distance(obstacles, points)
        d = d - scenario.robot_reach
    return float(d.min())


@method("subgoals", "the paper's higher layer: a visibility-graph planner hands out "
        "intermediate goals, the paper's field drives from one to the next")
def plan_subgoals(scenario):
    """Intermediate goals from a visibility graph, the paper's descent between them."""
    check_size(scenario, "method 'subgoals'")
    path = _zone_plan(scenario)
    d0 = scenario.params.d0
    plan_kind = "outside the barriers"
    chain = Chain(scenario.start)
    if path is None:
        reach = scenario.robot_reach
        disc = scenario.obstacle_arrays()
        _, path = _waypoints(scenario, disc, reach + SAFETY, reach + SAFETY)
        plan_kind = "robot disc, d0 lowered"
        if path is None:
            # A start inside a grown body: back straight out of it, then plan again.
            out = _back_out(scenario, reach + SAFETY)
            if out is not None:
                _, path = _waypoints(scenario.replace(start=tuple(out[-1])), disc,
                                     reach + SAFETY, reach + SAFETY)
            if path is None:
                return finish(scenario, chain, "subgoals", Outcome.NO_PATH,
                              waypoints=0, d0=d0, plan="none")
            chain.add(out)
            plan_kind = "backed out, robot disc, d0 lowered"
        d0 = max(MIN_D0, min(d0, _narrowest(scenario, path) - 0.5 * SAFETY))
    leg_params = replace(scenario.params, d0=d0)
    outcome, minimum = Outcome.REACHED, None
    waypoints = path[1:]
    for k, waypoint in enumerate(waypoints):
        last = k == len(waypoints) - 1
        leg = scenario.replace(
            params=leg_params,
            goal_tolerance=scenario.goal_tolerance if last else max(WAYPOINT_TOLERANCE,
                                                                    scenario.tolerance),
            max_steps=max(1, scenario.max_steps - chain.steps),
        )
        d = descend_scenario(leg, goal=tuple(waypoint), start=chain.pose)
        chain.add(d.path)
        if d.outcome is not Outcome.REACHED:
            outcome, minimum = d.outcome, d.minimum
            break
    return finish(scenario, chain, "subgoals",
                  outcome if outcome is not Outcome.REACHED else Outcome.STEP_LIMIT,
                  minimum=minimum, waypoints=len(waypoints), d0=d0, plan=plan_kind)
