"""The Navigator's way out of a local minimum: the paper's higher layer, while driving.

When the field holds the robot, a ``subgoals`` plan (a visibility graph's waypoints and
the paper's field between them, ``planners/subgoals.py``) is made from the robot's pose to
the ball among the robots as they stand, and the robot pursues it until it runs out
(:class:`EscapePath` keeps the path and the robot's place on it between frames).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from pfnav.errors import ScenarioError
from pfnav.planners.api import plan

#: The plan hands back to the field (and to an approach direction) this far short of the
#: ball (m).
HANDOVER = 0.16
#: The path pursued keeps every this many poses of the plan (and its last).
EVERY = 8
#: Pure pursuit looks for the nearest point this many points on from the last at most.
SEARCH = 50


def plan_escape(x: float, y: float, theta: float, goal, centres: list[float], *,
                xi: float, eta: float, d0: float, field_size: Sequence[float],
                walls: bool, size: float, reach: float,
                handover: float = HANDOVER) -> list[tuple[float, float]] | None:
    """The path (every ``EVERY``-th pose) of a ``subgoals`` plan from the pose to ``goal`` among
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
    path = [(float(px), float(py)) for px, py in result.path[::EVERY, :2]]
    path.append((float(result.path[-1, 0]), float(result.path[-1, 1])))
    gx, gy = float(goal[0]), float(goal[1])
    keep = [p for p in path if math.hypot(p[0] - gx, p[1] - gy) > handover]
    return keep or path[-1:]


def pursue(path: list[tuple[float, float]], at: int, x: float, y: float,
           lookahead: float) -> tuple[tuple[float, float] | None, int]:
    """Pure pursuit: the vector to the path's point ``lookahead`` beyond its nearest one
    (searched from ``at`` on, ``SEARCH`` points at most), and that nearest index; None
    once the path is run out."""
    best = math.inf
    i = at
    for k in range(at, min(len(path), at + SEARCH)):
        d = (path[k][0] - x) ** 2 + (path[k][1] - y) ** 2
        if d < best:
            best, i = d, k
    j = i
    while j + 1 < len(path) and math.hypot(path[j][0] - x, path[j][1] - y) < lookahead:
        j += 1
    if j + 1 >= len(path) and math.hypot(path[-1][0] - x, path[-1][1] - y) < lookahead:
        return None, i
    return (path[j][0] - x, path[j][1] - y), i


class EscapePath:
    """The escape a Navigator pursues: the path of its last plan (None: none) and the
    index of the robot's nearest point on it; planned with the Navigator's gains, field
    and robot (``plan_escape``), pursued ``lookahead`` ahead (``pursue``)."""

    def __init__(self, *, xi: float, eta: float, d0: float, field_size: Sequence[float],
                 walls: bool, size: float, reach: float, lookahead: float):
        self.xi, self.eta, self.d0 = xi, eta, d0
        self.field_size, self.walls = field_size, walls
        self.size, self.reach, self.lookahead = size, reach, lookahead
        self.reset()

    def reset(self) -> None:
        """No escape: a new run."""
        self.path: list[tuple[float, float]] | None = None
        self.at = 0

    def plan(self, x: float, y: float, theta: float, goal, centres: list[float]) -> bool:
        """Plan an escape from the pose to ``goal`` among ``centres``; False where none."""
        self.path = plan_escape(x, y, theta, goal, centres, xi=self.xi, eta=self.eta,
                                d0=self.d0, field_size=self.field_size, walls=self.walls,
                                size=self.size, reach=self.reach)
        self.at = 0
        return self.path is not None

    def follow(self, x: float, y: float) -> tuple[float, float] | None:
        """The vector to pursue from (x, y); None once the path is run out (and then
        there is no escape any more)."""
        if self.path is None:
            return None
        aim, self.at = pursue(self.path, self.at, x, y, self.lookahead)
        if aim is None:
            self.path = None
        return aim
