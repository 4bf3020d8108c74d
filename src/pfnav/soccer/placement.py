"""Where a team puts its robots for a foul (the league's referee's ``VSSRef_Placement``, and
pfnav's own referee's, ``soccer/referee``), and whether a placement is legal.

Everything here is in the team's own view (``soccer.strategy``: pfnav's field frame, the
origin at a corner, the team defending the goal at x = 0), so that one placement serves
blue and yellow. The referee's facts (docs/references.md#referee): the ball goes at the
centre for a kick-off, on the ball's quadrant's mark for a free ball, on the penalty mark
(0.375 m from the centre) for a penalty kick or a free kick, beside the goal area for a
goal kick, on the side (upper or lower) of the kicking team's robot placed in its goal
area (VSSReferee's ``placeFrame``; its own default goalkeeper takes a side at random:
:func:`goal_kick_ball`, :func:`keeper_side`); the kick-off places are the goalkeeper
0.675 m, the supporter 0.4 m and the attacker 0.2 m from the centre on the team's own
half; at a free ball one robot of each team stands 0.2 m beside the ball. In a default
placement robot 0 is the goalkeeper, 1 the attacker (the kicker), 2 the supporter.

A strategy may place its robots itself with a method ``placement(foul, ours, ball)``
(``soccer.strategy.Strategy``: the foul's name, whether the team takes the kick, where the
referee puts the ball, in its view; three (x, y, θ) back): :func:`place` takes it where it
is legal, and :func:`default` else.
"""

from __future__ import annotations

import math
from typing import Any

from pfnav.soccer.field import (
    AREA_DEPTH,
    AREA_WIDTH,
    BALL_RADIUS,
    CENTRE,
    KICK_OFF,
    LENGTH,
    WIDTH,
)

Pose = tuple[float, float, float]

#: The fouls a team places its robots for (the rest, STOP, GAME_ON and HALT, are not).
FOULS = ("FREE_KICK", "PENALTY_KICK", "GOAL_KICK", "FREE_BALL", "KICKOFF")
#: A robot's side (m; FIRASim's 0.075 m cube) and the least distance between two placed
#: robots' centres (the referee's collision check: 1.1 robot lengths).
ROBOT = 0.075
SEPARATION = 1.1 * ROBOT
#: The least distance from a robot's centre to the ball's at a placement (touching is
#: 0.0375 + 0.0215 m), and the distance the team not taking the kick keeps from the ball
#: (the free ball's 0.2 m, less a centimetre of slack).
CLEAR = 0.07
KEEP = 0.19
#: The free ball's robot beside the ball, and the kicker behind it (m).
BESIDE = 0.2
BEHIND = 0.1
#: The penalty mark's distance from the centre; the goal kick's ball beside the goal area
#: (0.375 m from the goal's axis less the ball's radius, VSSReferee's).
PENALTY_X = 0.375
GOAL_KICK_Y = 0.375 - BALL_RADIUS
_CX, _CY = CENTRE
_HOME = (0.075, _CY, 0.5 * math.pi)  # the goalkeeper on its goal's axis


def default(foul: str, ours: bool, ball: tuple[float, float]) -> list[Pose]:
    """The default placement for ``foul``: the goalkeeper, the attacker, the supporter, each
    (x, y, θ) in the team's view; legal by :func:`check` for every foul, side and ball
    place :func:`ball_place` gives."""
    bx, by = ball
    away = 0.3 if by < _CY else -0.3  # the supporter's side: away from the ball
    if foul == "KICKOFF":
        return [(_CX - KICK_OFF["goalkeeper"], _CY, 0.5 * math.pi),
                (_CX - KICK_OFF["attacker"], _CY, 0.0),
                (_CX - KICK_OFF["defender"], _CY, 0.0)]
    if foul == "FREE_BALL":
        return [_HOME, (bx - BESIDE, by, 0.0), (_CX - 0.3, _CY + away, 0.0)]
    if foul == "GOAL_KICK":
        if ours:  # the goalkeeper on the ball's side, facing it (VSSReferee's)
            side = 1.0 if by >= _CY else -1.0
            keeper = (0.075, _CY + side * 0.2, math.atan2(by - _CY - side * 0.2, bx - 0.075))
            return [keeper, (0.45, _CY + side * 0.3, 0.0), (0.35, _CY - side * 0.3, 0.0)]
        return [_HOME, (_CX + 0.225, _CY + 0.1, 0.0), (_CX + 0.15, _CY - 0.3, 0.0)]
    # a penalty kick or a free kick: the ball on a mark on the axis
    if ours:
        return [_HOME, (bx - BEHIND, by, 0.0), (_CX - 0.1, _CY - 0.4, 0.0)]
    if foul == "PENALTY_KICK":  # the goalkeeper on its line, the others on the other half
        return [(0.05, _CY, 0.5 * math.pi), (_CX + 0.1, _CY + 0.3, math.pi),
                (_CX + 0.1, _CY - 0.3, math.pi)]
    return [_HOME, (bx - 0.075, _CY + 0.4, 0.0), (bx - 0.075, _CY - 0.4, 0.0)]


def goal_kick_ball(upper: bool) -> tuple[float, float]:
    """A goal kick's ball in the kicking team's view: beside its goal area, on the upper
    (y above the centre) or the lower side."""
    return AREA_DEPTH, _CY + (GOAL_KICK_Y if upper else -GOAL_KICK_Y)


def keeper_side(poses: list[Pose]) -> bool | None:
    """The side a goal kick's ball goes on for the kicking team's ``poses`` (its view):
    True upper, False lower, as its robot in its own goal area stands (VSSReferee's: y at
    or above the centre is the upper side); None where none is in the area."""
    side = None
    for x, y, _ in poses:
        if _in_area(x, y, own=True):
            side = y >= _CY
    return side


def _in_area(x: float, y: float, own: bool) -> bool:
    """Whether a point is in the team's own goal area (``own``) or the opponent's."""
    depth = x if own else LENGTH - x
    return depth <= AREA_DEPTH and abs(y - _CY) <= 0.5 * AREA_WIDTH


def check(poses: list[Pose], foul: str, ours: bool, ball: tuple[float, float]) -> str | None:
    """Why a placement is illegal, or None where it is legal: each robot inside the field,
    no two closer than ``SEPARATION``, none on the ball, at most one (the goalkeeper) in
    the team's goal area and none in the opponent's; at a kick-off every robot on its own
    half, outside the centre circle (0.2 m) unless it takes the kick; at a penalty the
    kicker's team behind the ball's half-line but the kicker, the other team's robots on
    the far half but its goalkeeper; the team not taking the kick ``KEEP`` from the ball."""
    half = 0.5 * ROBOT
    for k, (x, y, _) in enumerate(poses):
        if not (half <= x <= LENGTH - half and half <= y <= WIDTH - half):
            return f"robot {k} outside the field"
        if math.hypot(x - ball[0], y - ball[1]) < CLEAR:
            return f"robot {k} on the ball"
        if _in_area(x, y, own=False):
            return f"robot {k} in the opponent's goal area"
        for j in range(k):
            if math.hypot(x - poses[j][0], y - poses[j][1]) < SEPARATION:
                return f"robots {j} and {k} overlap"
    if sum(_in_area(x, y, own=True) for x, y, _ in poses) > 1:
        return "more than one robot in the goal area"
    near = [math.hypot(x - ball[0], y - ball[1]) < KEEP for x, y, _ in poses]
    if (not ours or foul == "FREE_BALL") and any(near):
        return f"robot {near.index(True)} nearer the ball than {KEEP} m"
    if sum(near) > 1:
        return "more than one robot at the ball"
    if foul == "KICKOFF":
        for k, (x, y, _) in enumerate(poses):
            if x > _CX:
                return f"robot {k} on the opponent's half at a kick-off"
            if not near[k] and math.hypot(x - _CX, y - _CY) < KICK_OFF["attacker"] - 1e-9:
                return f"robot {k} in the centre circle"
    if foul == "PENALTY_KICK":
        for k, (x, y, _) in enumerate(poses):
            if ours and not near[k] and x > _CX:
                return f"robot {k} on the opponent's half at its penalty kick"
            if not ours and not _in_area(x, y, own=True) and x < _CX:
                return f"robot {k} on its own half at the opponent's penalty kick"
    return None


def _poses(value: Any) -> list[Pose] | None:
    """Three (x, y, θ) of finite floats from what a strategy returned, or None."""
    try:
        poses = [(float(x), float(y), float(t)) for x, y, t in value]
    except (TypeError, ValueError):
        return None
    if len(poses) != 3 or not all(math.isfinite(v) for p in poses for v in p):
        return None
    return poses


def own(strategy: Any, foul: str, ours: bool, ball: tuple[float, float]) -> list[Pose] | None:
    """The strategy's own placement for ``foul`` with the ball at ``ball`` (both in its
    view) where it has a ``placement`` method and what it gives is legal, None else (a
    ``placement`` that raises, returns None, something that is not three finite poses or
    an illegal placement is passed over, never trusted)."""
    method = getattr(strategy, "placement", None)
    if not callable(method):
        return None
    try:
        given = method(foul, ours, ball)
        poses = None if given is None else _poses(given)
    except Exception:  # the strategy's own code: pass it over
        return None
    if poses is not None and check(poses, foul, ours, ball) is None:
        return poses
    return None


def place(strategy: Any, foul: str, ours: bool,
          ball: tuple[float, float]) -> tuple[list[Pose], bool]:
    """The team's placement for ``foul`` with the ball at ``ball`` (both in its view), and
    whether it is the strategy's own: :func:`own` where it gives one, :func:`default`
    else."""
    poses = own(strategy, foul, ours, ball)
    if poses is not None:
        return poses, True
    return default(foul, ours, ball), False
