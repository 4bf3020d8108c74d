"""The paper's method as it is: normalised steepest descent on U_at + U_rep (eq. 1–6)."""

from __future__ import annotations

import math

import numpy as np

from pfnav.geometry import body_distance
from pfnav.planners.engine import descend_scenario
from pfnav.planners.registry import method
from pfnav.planners.result import Descent, Outcome, PlanResult, result_from


def goal_in_barrier(scenario) -> int | None:
    """The obstacle within whose d0 barrier the ball lies (the nearest such), -1 for a
    wall, or None. The paper's barrier then holds the robot away from the ball: the
    attraction near it is weaker than the barrier's slope."""
    p = scenario.params
    gx, gy = scenario.goal
    if scenario.obstacles:
        if scenario.distance == "center":  # plain floats: this runs after every plan missed
            d = [math.hypot(gx - o.center[0], gy - o.center[1]) for o in scenario.obstacles]
        else:
            d = list(body_distance(scenario.obstacle_arrays(), np.array([gx, gy]))[0]
                     - scenario.robot_reach)
        k = min(range(len(d)), key=d.__getitem__)
        if d[k] < p.d0:
            return k
    if scenario.walls is not None:
        offset = scenario.robot_reach if scenario.distance == "body" else 0.0
        (length, width), (x, y) = scenario.field_size, scenario.goal
        if min(x, length - x, y, width - y) - offset < scenario.walls.d0:
            return -1
    return None


@method("paper", "the paper's method as it is: normalised steepest descent on U_at + U_rep")
def plan_paper(scenario) -> PlanResult:
    """The scenario's own descent, from its start to its ball.

    Where it does not reach a ball that lies inside a barrier, the result says so
    (``diagnostics["goal_in_barrier"]``: the obstacle's index, -1 for a wall).
    """
    return paper_result(scenario, descend_scenario(scenario))


def paper_result(scenario, descent: Descent) -> PlanResult:
    """The PlanResult of the paper's descent (one by one, or from plan_many's batch)."""
    if descent.outcome is not Outcome.REACHED and scenario.barrier == "paper":
        inside = goal_in_barrier(scenario)
        if inside is not None:
            return result_from(scenario, descent, "paper", goal_in_barrier=inside)
    return result_from(scenario, descent, "paper")
