"""The ``pfnav`` strategy's set plays at a restart, each a placement (``placement``, asked
before the restart) and a short play at its first frame (``choose``), then open play.

At its own kick-off (``kickoff``, ``KICK_OFF_PLAY``, 0.25 s) the kicker turns sharply
right, catching the ball with its front corner, then arcs left: the ball goes back into the
kicker's own left corner, beside its goal, and chasers that follow it there stand on the
wrong side of it and bring it out along the wall toward their own end. At a free ball in
its own half (``free_ball``, ``FREE_BALL_PLAY``, 0.35 s, written for the mark on its left
and mirrored on its right) the robot beside the ball turns toward the near wall, then runs
on: the chasers carry the ball out of that corner in the same way. Both were found by a
random search of two-phase scripts against ``chaser``, then cut short where the rest only
ran into the opponent (``tools/search_set_plays.py`` re-runs it; ``docs/notes/set-plays.md``
has the runs): set pieces against that kind of opponent, open loop (a script of wheel
speeds). The other side's kick-off and a free ball in the opponent half are played as open
play (no script found better there).

The penalty and the goal kick are steered (``Steered``), from the foul the team was asked
to place itself for (``placement``: the ``Roles`` keep it to the restart's first frame):

- **its penalty kick**: the taker (robot 2) stands ``TAKER_BACK`` behind the ball on its
  line to the goal's corner on its left, ``PENALTY_AIM`` from the axis; at the first frame
  it keeps that corner, or takes the other where the goalkeeper it sees stands toward it
  (``COVERS``), and runs at the ball along the line at full speed (``STRIKE_S``); the
  keeper stands on its line, robot 1 behind the half-way line (``REBOUND``), for the
  rebound.
- **the other side's penalty**: the keeper (robot 0) on its line facing along it, robots 1
  and 2 over the half-way line; at the first frame the keeper slides to where the
  taker's line through the ball crosses its line, then, once the ball rolls, to where the
  ball will (``KEEP_S``).
- **its goal kick**: robot 2 behind the ball, outside the goal area, struck out along
  ``GOAL_KICK_ANGLE`` from +x toward the middle (``GOAL_KICK_S``); robot 1 up the near wing.
- **the other side's goal kick**: the referee's default placement (two robots pressing
  the ball's ways out, 0.2 m from it, did worse against ``chaser``: ``docs/notes/
  set-plays.md``), then open play.

Robot 0 is the goalkeeper at every placement but the free ball's, as ``Roles.reset`` makes
it. A play runs only where its robot stands where the placement put it (the referee may
have put the team on its default), and the ball is still.

In the team's own view (its goal at x = 0, attacking +x), as ``soccer/roles``.
"""

from __future__ import annotations

import math

from pfnav.robot.drive import DiffDrive
from pfnav.soccer import keeper
from pfnav.soccer.field import (
    FREE_BALL_X,
    FREE_BALL_Y,
    KICK_OFF,
    LENGTH,
    POST_HIGH,
    POST_LOW,
    WIDTH,
)
from pfnav.soccer.placement import check
from pfnav.soccer.referee import BESIDE, kick_off
from pfnav.soccer.strategy import TeamFrame, drive_at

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
#: The penalty taker stands this far behind the ball (m, centre to centre: within the
#: placement's 0.19 m of the ball, where the kicker may stand past the half-way line) and
#: aims this far from the goal's axis (m: the ball's edge 2 cm inside the post).
TAKER_BACK = 0.15
PENALTY_AIM = 0.155
#: The taker is placed facing the corner on its left (+y); it aims at the other where the
#: goalkeeper stands this share of the way there.
COVERS = 0.5
#: A penalty's strike runs this long (s), its robot heading for the point ``LOOK`` (m)
#: ahead of it on the ball's line to the aim (a pursuit that brings it onto the line).
#: Since the attacker's charge, 0.25 s handed a struck ball to the charge, which turned it
#: off line (5 of 6 against an idle keeper); 0.45 s follows through: 6 of 6, and against
#: univector +0.02 against −0.075 a restart over 200 (seed 1; seed 0, 100: −0.02, +0.02).
#: Before the charge 0.4 s ran on into the keeper (−0.19 a restart against univector).
STRIKE_S = 0.45
LOOK = 0.1
#: The keeper facing a penalty slides for this long (s).
KEEP_S = 2.0
#: The goal kick is struck out this far (rad) from +x toward the middle; its kicker stands
#: ``GOAL_KICK_BACK`` behind the ball (m).
GOAL_KICK_ANGLE = 0.5
GOAL_KICK_BACK = 0.1
#: The goal kick's strike runs this long (s): the ball met, no further (on, it ran into
#: the opponents come for the ball).
GOAL_KICK_S = 0.2
#: A steered play's robot runs it only within this of where the placement put it (m).
PLACED_R = 0.05
#: At the other side's penalty the keeper stands ``PENALTY_KEEPER_X`` from its goal line
#: and robots 1 and 2 ``HALF_GAP`` over the half-way line, ``PENALTY_WING`` off the axis
#: (m; the referee's default places: on pfnav's line, 0.02 m over the line and 0.25 m off
#: it, ``bench restarts`` gave −0.57 a restart against univector, −0.46 on these); at
#: ours robot 1 stands ``REBOUND`` behind the half-way line on the axis (m; off it, it
#: stood on the other side's default place).
PENALTY_KEEPER_X = 0.05
HALF_GAP = 0.1
PENALTY_WING = 0.3
REBOUND = 0.1
#: At a goal kick the keeper stands ``KEEPER_SHIFT`` off its goal's axis toward the ball
#: (m); robot 1 ``WING`` up the field from the ball (m) and ``WING_Y`` nearer the
#: wall.
KEEPER_SHIFT = 0.1
WING = 0.35
WING_Y = 0.2

Script = list[tuple[float, float]]
Pose = tuple[float, float, float]
STRIKE, KEEP = "strike", "keep"


class Steered:
    """A steered set play for ``ticks`` ticks: a strike through the ball toward ``at`` at
    full speed (``STRIKE``), or the keeper's slide on its line to ``at``'s y, then to where
    the rolling ball will cross it (``KEEP``)."""

    __slots__ = ("kind", "at", "ticks", "robot")

    def __init__(self, kind: str, at: tuple[float, float], ticks: int, robot: DiffDrive):
        self.kind, self.at, self.ticks, self.robot = kind, at, ticks, robot

    def __len__(self) -> int:
        return self.ticks

    def command(self, pose, frame: TeamFrame) -> tuple[float, float]:
        """This tick's wheel speeds for the play's robot at ``pose``."""
        robot = self.robot
        bx, by = frame.ball
        if self.kind == KEEP:
            vx, vy = frame.ball_velocity
            y = (keeper.place_y(robot, frame) if vx * vx + vy * vy > BALL_STILL ** 2
                 else self.at[1])
            return keeper.keep_line(robot, pose, y)
        ux, uy = self.at[0] - bx, self.at[1] - by
        n = math.hypot(ux, uy) or 1.0
        ux, uy = ux / n, uy / n
        ahead = (pose[0] - bx) * ux + (pose[1] - by) * uy + LOOK
        return drive_at(pose, (bx + ahead * ux, by + ahead * uy), robot.max_speed, robot)


Play = Script | Steered


def ticks(play, on: bool, rate_hz: float) -> Script:
    """A set play as one command a tick at ``rate_hz`` (empty where turned off)."""
    return [(left, right) for left, right, n in play
            for _ in range(max(1, int(round(n * rate_hz / PLAY_RATE_HZ))))] if on else []


def mirrored(script: Script) -> Script:
    """A script for the mark on the left, run on the right: the wheels swapped."""
    return [(right, left) for left, right in script]


def command(play: Play, i: int, pose, frame: TeamFrame) -> tuple[float, float]:
    """Tick ``i`` of ``play`` for its robot at ``pose``."""
    return play[i] if isinstance(play, list) else play.command(pose, frame)


def choose(frame: TeamFrame, kick_off: Script, free_ball: Script,
           free_ball_mirrored: Script, restart=None, robot: DiffDrive | None = None,
           rate_hz: float = PLAY_RATE_HZ) -> tuple[int, Play]:
    """At the first frame of a play, the set play to run and its robot: a steered play
    where ``restart`` (the (foul, ours, ball) the team was placed for) is a penalty or a
    goal kick (``steered``); else ``kick_off`` at our kick-off, ``free_ball`` (or
    ``free_ball_mirrored`` on the right) at a free ball in our half; or (−1, [])."""
    bx, by = frame.ball
    vx, vy = frame.ball_velocity
    cx, cy = 0.5 * LENGTH, 0.5 * WIDTH
    none: tuple[int, Play] = (-1, [])
    if vx * vx + vy * vy > BALL_STILL ** 2:
        return none
    if restart is not None and restart[0] in ("PENALTY_KICK", "GOAL_KICK"):
        return steered(frame, restart, DiffDrive() if robot is None else robot, rate_hz)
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


def steered(frame: TeamFrame, restart, robot: DiffDrive, rate_hz: float) -> tuple[int, Play]:
    """The steered play for ``restart`` (see the module), or (−1, []) where its robot is
    not where the placement put it or the ball is not where it was put."""
    foul, ours, ball = restart
    none: tuple[int, Play] = (-1, [])
    bx, by = frame.ball
    if math.hypot(bx - ball[0], by - ball[1]) > PLACED_R:
        return none
    cy = 0.5 * WIDTH
    places = placement(foul, ours, ball, frame)
    if places is None:
        return none
    k = 2 if ours else 0
    if math.hypot(frame.own[k][0] - places[k][0], frame.own[k][1] - places[k][1]) > PLACED_R:
        return none
    n = max(1, int(round((KEEP_S if not ours else STRIKE_S if foul == "PENALTY_KICK"
                          else GOAL_KICK_S) * rate_hz)))
    if foul == "GOAL_KICK":
        side = 1.0 if by > cy else -1.0
        at = (bx + math.cos(GOAL_KICK_ANGLE), by - side * math.sin(GOAL_KICK_ANGLE))
        return k, Steered(STRIKE, at, n, robot)
    if ours:  # the corner it faces, the other where the goalkeeper (the opponent nearest
        # its goal line) stands toward it
        gy = max(frame.opponents, key=lambda p: p[0])[1]
        aim = -PENALTY_AIM if gy > cy + COVERS * PENALTY_AIM else PENALTY_AIM
        return k, Steered(STRIKE, (LENGTH, cy + aim), n, robot)
    # theirs: the taker (the opponent nearest the ball), its line through the ball
    tx, ty, _ = min(frame.opponents, key=lambda p: (p[0] - bx) ** 2 + (p[1] - by) ** 2)
    y = by
    if tx > bx:
        y = by + (by - ty) * (keeper.KEEPER_X - bx) / (bx - tx)
    margin = keeper.POST_MARGIN * robot.half
    return k, Steered(KEEP, (keeper.KEEPER_X, min(max(y, POST_LOW + margin),
                                                  POST_HIGH - margin)), n, robot)


def placement(foul: str, ours: bool, ball: tuple[float, float],
              frame: TeamFrame | None) -> list[Pose] | None:
    """The pfnav team's placement for ``foul`` (``Strategy.placement``, in its view): the
    places its set plays are written for, from the last ``frame`` it saw. A kick-off: the
    goalkeeper 0.675 m, robot 1 0.4 m and robot 2 (the kicker at ours, 0.1 m) 0.2 m from
    the centre; a free ball: the robot nearest the ball 0.2 m behind the mark, the nearer
    its goal of the other two in goal, the third on the mirror mark across the long axis;
    a penalty kick, each side's (``penalty``), and our goal kick (``goal_kick``), where
    legal (``placement.check``: a ball the league's referee puts elsewhere). None (the
    referee's default) else, for the other side's goal kick, for the league's free kick,
    and for a free ball before any frame."""
    if foul == "KICKOFF":
        return kick_off(left_kicks=ours)[0][:3]
    if foul == "PENALTY_KICK" or foul == "GOAL_KICK" and ours:
        places = penalty(ours, ball) if foul == "PENALTY_KICK" else goal_kick(ball)
        return places if check(places, foul, ours, ball) is None else None
    if foul != "FREE_BALL" or frame is None:
        return None
    cy = 0.5 * WIDTH
    own, (bx, by) = frame.own, frame.ball
    near = min(range(3), key=lambda i: (own[i][0] - bx) ** 2 + (own[i][1] - by) ** 2)
    rest = [i for i in range(3) if i != near]
    keeper_ = min(rest, key=lambda i: abs(own[i][0]))
    other = rest[0] if rest[1] == keeper_ else rest[1]
    out = [(0.0, 0.0, 0.0)] * 3
    out[near] = (ball[0] - BESIDE, ball[1], 0.0)
    out[keeper_] = (0.5 * LENGTH - KICK_OFF["goalkeeper"], cy, 0.0)
    out[other] = (ball[0] - BESIDE, WIDTH - ball[1], 0.0)
    return out


def penalty(ours: bool, ball: tuple[float, float]) -> list[Pose]:
    """A penalty kick's places: the keeper on its line facing along it; at ours the taker
    ``TAKER_BACK`` behind the ball on its line to the left corner, robot 1 ``REBOUND``
    behind the half-way line (the rebound); at theirs robots 1 and 2 ``HALF_GAP`` over the
    half-way line, ``PENALTY_WING`` off the axis, facing home."""
    cx, cy = 0.5 * LENGTH, 0.5 * WIDTH
    if ours:
        a = math.atan2(cy + PENALTY_AIM - ball[1], LENGTH - ball[0])
        return [(keeper.KEEPER_X, cy, 0.5 * math.pi), (cx - REBOUND, cy, 0.0),
                (ball[0] - TAKER_BACK * math.cos(a), ball[1] - TAKER_BACK * math.sin(a), a)]
    return [(PENALTY_KEEPER_X, cy, 0.5 * math.pi), (cx + HALF_GAP, cy + PENALTY_WING, math.pi),
            (cx + HALF_GAP, cy - PENALTY_WING, math.pi)]


def goal_kick(ball: tuple[float, float]) -> list[Pose]:
    """The places for our goal kick: the keeper on its line, toward the ball's side; the
    kicker ``GOAL_KICK_BACK`` behind the ball on its way out (``GOAL_KICK_ANGLE``), robot 1
    ``WING`` up the field by the wall."""
    cy = 0.5 * WIDTH
    bx, by = ball
    side = 1.0 if by > cy else -1.0
    c, s = math.cos(GOAL_KICK_ANGLE), math.sin(GOAL_KICK_ANGLE)
    return [(keeper.KEEPER_X, cy + side * KEEPER_SHIFT, 0.5 * math.pi),
            (bx + WING, by + side * WING_Y, 0.0),
            (bx - GOAL_KICK_BACK * c, by + side * GOAL_KICK_BACK * s, -side * GOAL_KICK_ANGLE)]
