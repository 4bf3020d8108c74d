"""The ``pfnav`` strategy's roles, their places and who takes which.

- **goalkeeper**: on its goal line, where the ball would cross it (``soccer/keeper``);
- **defender**: on the line from its goal to the ball (the shot lane), ``DEFENDER_R`` out
  or half way (``DEFENDER_SHARE``), whichever is nearer the goal; with ``keep_out``
  (``Roles``'s, off by default) never inside its goal area: out along the lane to
  ``AREA_MARGIN`` beyond the area's edge (two of a team in its area with the ball for 3 s
  is a penalty, the goalkeeper counted);
- **attacker**: behind the ball on the line it is to be pushed along (``soccer/attack``).

Roles are assigned each tick by the cheapest of the six assignments (each robot's distance
to its role's place; the attacker's counted longer from ahead of the ball, by
``AHEAD_COST``), with hysteresis: the assignment changes only when another is cheaper by
``switch_m`` and the last has held ``hold_s``. The goalkeeper keeps its role while within
``keeper_r`` of its goal's centre: only the other two swap (a keeper sent out of its goal
by the sum of distances let in the ball it had been about to meet). ``Roles.assign`` keeps
that state; this module holds what it reads.

In the team's own view (its goal at x = 0, attacking +x), as ``soccer/roles``.
"""

from __future__ import annotations

import itertools
import math

from pfnav.robot.drive import DiffDrive
from pfnav.soccer.attack import behind
from pfnav.soccer.field import AREA_DEPTH, AREA_WIDTH, WIDTH
from pfnav.soccer.keeper import KEEPER_X, place_y
from pfnav.soccer.strategy import TeamFrame

ROLES = ("goalkeeper", "defender", "attacker")
#: The roles as indices into ROLES.
GOALKEEPER, DEFENDER, ATTACKER = 0, 1, 2
ORDERS = list(itertools.permutations(range(3)))
#: The assignments that keep robot k the goalkeeper (role 0), for each k.
KEEPING = [[o for o in ORDERS if o[k] == GOALKEEPER] for k in range(3)]
#: The defender's distance from its goal centre (m), at most, and its share of the way to
#: the ball, at most.
DEFENDER_R = 0.35
DEFENDER_SHARE = 0.5
#: The defender's place stays this far outside its goal area (m, its centre from the
#: area's edge: the referee counts a robot by its centre).
AREA_MARGIN = 0.04
#: A robot ahead of the ball (nearer the opponent end) is this much further from the
#: attacker's place (m of cost per m ahead): the way round the ball is longer.
AHEAD_COST = 2.0

Place = tuple[float, float]


def places(robot: DiffDrive, frame: TeamFrame,
           keep_out: bool = False) -> tuple[Place, Place, Place]:
    """The goalkeeper's, the defender's and the attacker's places now; with ``keep_out``,
    the defender's is never inside its goal area (``AREA_MARGIN``)."""
    bx, by = frame.ball
    ky = place_y(robot, frame)
    gx, gy = 0.0, 0.5 * WIDTH
    dx, dy = bx - gx, by - gy
    dist = math.hypot(dx, dy) or 1.0
    r = min(DEFENDER_R, DEFENDER_SHARE * dist)
    ax, ay = behind(robot, bx, by)
    if not keep_out:
        return (KEEPER_X, ky), (gx + r * dx / dist, gy + r * dy / dist), (ax, ay)
    ux, uy = dx / dist, dy / dist
    if ux < 0.0:  # the ball behind the goal line: the lane along it, out of the mouth
        ux, uy = (0.0, math.copysign(1.0, uy)) if uy else (1.0, 0.0)
    elif not (ux or uy):  # the ball on the goal's centre: straight out
        ux = 1.0
    r = max(r, out_of_area(ux, uy))
    return (KEEPER_X, ky), (gx + r * ux, gy + r * uy), (ax, ay)


def out_of_area(ux: float, uy: float) -> float:
    """How far from the goal's centre along the unit direction (ux, uy) the way leaves the
    goal area by ``AREA_MARGIN`` (through its front or its side); ``ux`` >= 0 and the
    direction a unit one."""
    front = (AREA_DEPTH + AREA_MARGIN) / ux if ux > 0.0 else math.inf
    side = (0.5 * AREA_WIDTH + AREA_MARGIN) / abs(uy) if uy else math.inf
    return min(front, side)


def costs(own, where, bx: float) -> list[list[float]]:
    """Each robot's cost of each role: its distance to the role's place (``where``), the
    attacker's counted longer from ahead of the ball (``AHEAD_COST``)."""
    cost = [[math.hypot(p[0] - q[0], p[1] - q[1]) for q in where] for p in own]
    for k, p in enumerate(own):  # ahead of the ball: the way round it is longer
        if p[0] > bx:
            cost[k][ATTACKER] += AHEAD_COST * (p[0] - bx)
    return cost


def orders(own, roles: list[int], keeper_r: float) -> list[tuple[int, ...]]:
    """The assignments open: all six, or those that keep the goalkeeper while it is within
    ``keeper_r`` of its goal's centre."""
    keeper = roles.index(GOALKEEPER)
    kx, ky = own[keeper][0], own[keeper][1] - 0.5 * WIDTH
    return ORDERS if kx * kx + ky * ky > keeper_r ** 2 else KEEPING[keeper]
