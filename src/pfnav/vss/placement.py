"""Where a team puts its robots for a foul the league's referee calls (VSSReferee's
``VSSRef_Placement``), and whether a placement is legal, in the team's own view; the
referee's facts are in ``soccer/placement``'s docstring and docs/references.md#referee.

The placements themselves and their check are ``soccer/placement``'s (shared with pfnav's
own referee); here is what is FIRASim's: the quadrants' numbers and the ball's places.
A strategy may place its robots itself with a method ``placement(foul, ours, ball)`` (the
foul's name, whether the team takes the kick, where the referee puts the ball, in its view;
three (x, y, θ) back): :func:`place` takes it where it is legal, and :func:`default` else.
"""

from __future__ import annotations

from typing import Any

from pfnav.soccer.field import AREA_DEPTH, CENTRE, FREE_BALL_X, FREE_BALL_Y, LENGTH
from pfnav.soccer.placement import (
    BEHIND,
    BESIDE,
    CLEAR,
    FOULS,
    GOAL_KICK_Y,
    KEEP,
    PENALTY_X,
    ROBOT,
    SEPARATION,
    Pose,
    check,
    default,
)
from pfnav.soccer.placement import place as place_at

__all__ = ["BEHIND", "BESIDE", "CLEAR", "FOULS", "GOAL_KICK_Y", "KEEP", "PENALTY_X", "QUADRANTS",
           "ROBOT", "SEPARATION", "Pose", "ball_place", "check", "default", "place",
           "quadrant_mark"]

#: The quadrants' signs in FIRASim's frame (1: x > 0, y > 0, then counter-clockwise).
QUADRANTS = {1: (1.0, 1.0), 2: (-1.0, 1.0), 3: (-1.0, -1.0), 4: (1.0, -1.0)}

_CX, _CY = CENTRE


def quadrant_mark(quadrant: int, yellow: bool) -> tuple[float, float]:
    """A quadrant's free-ball mark in the team's view; the centre for no quadrant."""
    sx, sy = QUADRANTS.get(quadrant, (0.0, 0.0))
    x, y = sx * FREE_BALL_X, sy * FREE_BALL_Y
    return (_CX - x, _CY - y) if yellow else (_CX + x, _CY + y)


def ball_place(foul: str, ours: bool, quadrant: int, yellow: bool) -> tuple[float, float]:
    """Where the referee puts the ball for ``foul`` (``ours``: the team takes the kick), in
    the team's view. A goal kick's ball goes beside the goal area on the side of the
    kicking team's robot placed in its area (VSSReferee's), which the team does not know
    when it is asked: the kicker is asked with the ball on its upper side, where
    :func:`default` then stands its goalkeeper (so the ball goes there); the other team
    with the ball where the kicker's default would put it."""
    if foul == "FREE_BALL":
        return quadrant_mark(quadrant, yellow)
    if foul in ("PENALTY_KICK", "FREE_KICK"):
        return (_CX + PENALTY_X, _CY) if ours else (_CX - PENALTY_X, _CY)
    if foul == "GOAL_KICK":
        return (AREA_DEPTH, _CY + GOAL_KICK_Y) if ours else \
            (LENGTH - AREA_DEPTH, _CY - GOAL_KICK_Y)
    return _CX, _CY


def place(strategy: Any, foul: str, ours: bool, quadrant: int,
          yellow: bool) -> tuple[list[Pose], bool]:
    """The team's placement for ``foul`` in its view, and whether it is the strategy's own
    (``soccer.placement.place``, the ball where :func:`ball_place` puts it)."""
    return place_at(strategy, foul, ours, ball_place(foul, ours, quadrant, yellow))
