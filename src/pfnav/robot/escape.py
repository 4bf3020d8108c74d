"""The Navigator's way out of a local minimum: the paper's higher layer, while driving.

When the field holds the robot, a ``subgoals`` plan (a visibility graph's waypoints and
the paper's field between them, ``planners/subgoals.py``) is made from the robot's pose to
the ball among the robots as they stand, and the robot pursues it until it runs out.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from pfnav.errors import ScenarioError
from pfnav.planners.api import plan


def plan_escape(x: float, y: float, theta: float, goal, centres: list[float], *,
                xi: float, eta: float, d0: float, field_size: Sequence[float],
                walls: bool, size: float, reach: float,
                handover: float = 0.16) -> list[tuple[float, float]] | None:
    """The path (every 8th pose) of a ``subgoals`` plan from the pose to ``goal`` among
    the robots at ``centres`` (flat [x0, y0, ...]), each the disc that holds its body at
    any heading (``reach`` its half-width; the camera gives no heading), with the
    Navigator's gains (``xi``, ``eta``, ``d0``), field (``field_size``, ``walls``) and
    robot (``size``), up to ``handover`` from the ball; None where no plan reaches it."""
    length, width = field_size
    m = reach
    raw = {"start": [min(max(x, m), length - m), min(max(y, m), width - m),
                     math.degrees(theta)],
           "goal": [float(goal[0]), float(goal[1])],
           "obstacles": [{"center": [centres[k], centres[k + 1]], "shape": "disc",
                          "size": 2.0 * m} for k in range(0, len(centres), 2)],
           "params": {"xi": xi, "eta": eta, "d0": d0},
           "field": {"size": list(field_size), "walls": walls},
           "robot": {"size": size}, "method": "subgoals"}
    try:
        result = plan(raw)
    except ScenarioError:  # the pose or the ball inside a robot, as the camera saw it
        return None
    if not result.reached:
        return None
    path = [(float(px), float(py)) for px, py in result.path[::8, :2]]
    path.append((float(result.path[-1, 0]), float(result.path[-1, 1])))
    # The plan hands back to the field (and to an approach direction) short of the ball.
    gx, gy = float(goal[0]), float(goal[1])
    keep = [p for p in path if math.hypot(p[0] - gx, p[1] - gy) > handover]
    return keep or path[-1:]


def pursue(path: list[tuple[float, float]], at: int, x: float, y: float,
           lookahead: float) -> tuple[tuple[float, float] | None, int]:
    """Pure pursuit: the vector to the path's point ``lookahead`` beyond its nearest one
    (searched from ``at`` on), and that nearest index; None once the path is run out."""
    best = math.inf
    i = at
    for k in range(at, min(len(path), at + 50)):
        d = (path[k][0] - x) ** 2 + (path[k][1] - y) ** 2
        if d < best:
            best, i = d, k
    j = i
    while j + 1 < len(path) and math.hypot(path[j][0] - x, path[j][1] - y) < lookahead:
        j += 1
    if j + 1 >= len(path) and math.hypot(path[-1][0] - x, path[-1][1] - y) < lookahead:
        return None, i
    return (path[j][0] - x, path[j][1] - y), i
