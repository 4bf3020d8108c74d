"""The ``pfnav`` strategy's set plays at a restart, run by the robot beside the ball: a
short script of wheel speeds, open loop, then open play.

At its own kick-off (``kickoff``, ``KICK_OFF_PLAY``, 0.25 s) the kicker turns sharply
right, catching the ball with its front corner, then arcs left: the ball goes back into the
kicker's own left corner, beside its goal, and chasers that follow it there stand on the
wrong side of it and bring it out along the wall toward their own end. At a free ball in
its own half (``free_ball``, ``FREE_BALL_PLAY``, 0.35 s, written for the mark on its left
and mirrored on its right) the robot beside the ball turns toward the near wall, then runs
on: the chasers carry the ball out of that corner in the same way. Both were found by a
random search of two-phase scripts against ``chaser``, then cut short where the rest only
ran into the opponent (``tools/search_set_plays.py`` re-runs it; ``docs/notes/set-plays.md``
has the runs): set pieces against that kind of opponent. The
other side's kick-off and a free ball in the opponent half are played as open play (no
script found better there).

In the team's own view (its goal at x = 0, attacking +x), as ``soccer/roles``.
"""

from __future__ import annotations

import math

from pfnav.soccer.field import FREE_BALL_X, FREE_BALL_Y, KICK_OFF, LENGTH, WIDTH
from pfnav.soccer.referee import BESIDE, kick_off
from pfnav.soccer.strategy import TeamFrame

#: Set plays: (left, right) wheel speeds (m/s) held for so many ticks at ``PLAY_RATE_HZ``
#: (scaled to the rate). The kick-off play is run at the team's own kick-off by its robot
#: within ``KICKER_R`` of the ball, still on the centre mark (within ``MARK_R``); the
#: free-ball play at a free ball on a mark in its own half, by its robot within
#: ``BESIDE_R`` (the referee puts one 0.2 m beside it), as written on the mark on its left
#: (+y), mirrored (the wheels swapped) on its right.
KICK_OFF_PLAY = ((1.2, -0.6, 5), (0.15, 0.85, 10))
FREE_BALL_PLAY = ((-0.4, 1.2, 16), (1.1, 0.95, 5))
#: The rate the plays' tick counts are written at (Hz).
PLAY_RATE_HZ = 60.0
KICKER_R = 0.13
BESIDE_R = 0.23
MARK_R = 0.02
#: A ball slower than this (m/s) counts as put down: with 2 mm of the camera's noise, a
#: still ball reads about 0.1 m/s once there are frames to take its velocity from. (Not
#: the Navigator's ``STILL``, a robot standing still.)
BALL_STILL = 0.25

Script = list[tuple[float, float]]


def ticks(play, on: bool, rate_hz: float) -> Script:
    """A set play as one command a tick at ``rate_hz`` (empty where turned off)."""
    return [(left, right) for left, right, n in play
            for _ in range(max(1, int(round(n * rate_hz / PLAY_RATE_HZ))))] if on else []


def mirrored(script: Script) -> Script:
    """A script for the mark on the left, run on the right: the wheels swapped."""
    return [(right, left) for left, right in script]


def choose(frame: TeamFrame, kick_off: Script, free_ball: Script,
           free_ball_mirrored: Script) -> tuple[int, Script]:
    """At the first frame of a play, the set play to run and its robot: ``kick_off`` at
    our kick-off, ``free_ball`` (or ``free_ball_mirrored`` on the right) at a free ball in
    our half, or (−1, [])."""
    bx, by = frame.ball
    vx, vy = frame.ball_velocity
    cx, cy = 0.5 * LENGTH, 0.5 * WIDTH
    none: tuple[int, Script] = (-1, [])
    if vx * vx + vy * vy > BALL_STILL ** 2:
        return none
    if math.hypot(bx - cx, by - cy) <= MARK_R:
        script, reach = kick_off, KICKER_R
    elif math.hypot(bx - (cx - FREE_BALL_X), abs(by - cy) - FREE_BALL_Y) <= MARK_R:
        script = free_ball if by > cy else free_ball_mirrored
        reach = BESIDE_R
    else:
        return none
    if script:  # none where turned off
        for k, p in enumerate(frame.own):
            if (p[0] - bx) ** 2 + (p[1] - by) ** 2 < reach * reach:
                return k, script
    return none


def placement(foul: str, ours: bool, ball: tuple[float, float],
              frame: TeamFrame | None) -> list[tuple[float, float, float]] | None:
    """The pfnav team's placement for ``foul`` (``Strategy.placement``, in its view): the
    places its set plays are written for, from the last ``frame`` it saw. A kick-off: the
    goalkeeper 0.675 m, robot 1 0.4 m and robot 2 (the kicker at ours, 0.1 m) 0.2 m from
    the centre; a free ball: the robot nearest the ball 0.2 m behind the mark, the nearer
    its goal of the other two in goal, the third on the mirror mark across the long axis.
    None (the referee's default) for the rest, and for a free ball before any frame."""
    if foul == "KICKOFF":
        return kick_off(left_kicks=ours)[0][:3]
    if foul != "FREE_BALL" or frame is None:
        return None
    cy = 0.5 * WIDTH
    own, (bx, by) = frame.own, frame.ball
    near = min(range(3), key=lambda i: (own[i][0] - bx) ** 2 + (own[i][1] - by) ** 2)
    rest = [i for i in range(3) if i != near]
    keeper = min(rest, key=lambda i: abs(own[i][0]))
    other = rest[0] if rest[1] == keeper else rest[1]
    out = [(0.0, 0.0, 0.0)] * 3
    out[near] = (ball[0] - BESIDE, ball[1], 0.0)
    out[keeper] = (0.5 * LENGTH - KICK_OFF["goalkeeper"], cy, 0.0)
    out[other] = (ball[0] - BESIDE, WIDTH - ball[1], 0.0)
    return out
