"""The referee, after VSSReferee's rules for 3 v 3 (``docs/references.md#referee``): a goal
when the ball has wholly crossed the goal line between the posts, and a kick-off after it;
the ball stuck (slower than 0.1 m/s for 5 s): outside the goal areas a free ball on its
quadrant's mark, inside one a penalty kick against the area's team unless robots of both
teams are near the ball (within 1.5 robot lengths), then a free ball; two or more of a
team's robots in their own goal area with the ball in it for 3 s: a penalty kick for the
other team; two or more in the opponent's goal area with the ball in it for 3 s: a goal
kick for the area's team. The goalkeeper is the robot that has spent longest in its own
goal area (VSSReferee's rule; robot 0 while none has been in it).

As VSSReferee's checkers count (``checker_twodefenders``, ``checker_twoattackers``), every
robot of the team counts, the goalkeeper included: a goalkeeper and one defender in the
area with the ball for 3 s is a penalty. The goal area is VSSReferee's: the 0.15 m in front
of the goal line (the goal itself included) and 0.7 m across, borders excluded. The
clocks are counters of ticks, reset by every restart.

Places are in the field's frame; ``left`` is the team defending the goal at x = 0. Where
the robots go after a call is ``soccer/placement`` and the match's (``soccer/match``).
"""

from __future__ import annotations

import math

from pfnav.soccer.field import (
    AREA_DEPTH,
    AREA_WIDTH,
    BALL_RADIUS,
    CENTRE,
    FREE_BALL_X,
    FREE_BALL_Y,
    KICK_OFF,
    LENGTH,
    POST_HIGH,
    POST_LOW,
    WIDTH,
)

GOAL_LEFT = "goal-left"    # the ball in the goal at x = 0: a goal for the right team
GOAL_RIGHT = "goal-right"  # the ball in the goal at x = LENGTH: a goal for the left team
FREE_BALL = "free-ball"
PENALTY_KICK = "penalty-kick"
GOAL_KICK = "goal-kick"
#: The fouls, as the report names them, and VSSRef's name of each (``soccer/placement.FOULS``).
VSSREF_FOULS = {FREE_BALL: "FREE_BALL", PENALTY_KICK: "PENALTY_KICK", GOAL_KICK: "GOAL_KICK"}
#: How close the kicking-off team's attacker stands to the centre (m), inside the
#: other's 0.2 m: the conceding side has the ball.
KICKER = 0.1
#: Beside the ball at a free ball, along x (m).
BESIDE = 0.2
#: The ball is stuck below this speed (m/s; VSSReferee's ``ballMinSpeedForStuck``)...
STUCK_SPEED_M_S = 0.1
#: ...for this long (s; its ``stuckedBallTime``, docs/references.md#referee).
STUCK_S = 5.0
#: Two robots of a team in a goal area with the ball for this long is a foul (s; its
#: ``ballInAreaMaxTime``).
AREA_S = 3.0
#: A robot's length (m; VSSReferee's ``robotLength``) and "near the ball" for a stuck ball
#: in a goal area: 1.5 robot lengths from the ball's centre (its ``havePlayersNearlyBall``).
ROBOT_LENGTH_M = 0.075
NEAR_M = 1.5 * ROBOT_LENGTH_M
#: A league half (s; VSSReferee's ``halfTime``): ``pfnav match --seconds 600 --periods 2``.
HALF_S = 300.0
#: How many of a team's robots in a goal area with the ball make the foul.
CROWD = 2

_AREA_Y = 0.5 * AREA_WIDTH
_CY = CENTRE[1]


def crossed(x: float, y: float) -> str | None:
    """Which goal the ball at (x, y) is in, wholly past the line between the posts, or
    None: on the line or beside the goal is no goal."""
    if POST_LOW < y < POST_HIGH:
        if x < -BALL_RADIUS:
            return GOAL_LEFT
        if x > LENGTH + BALL_RADIUS:
            return GOAL_RIGHT
    return None


def area_of(x: float, y: float) -> int:
    """Which goal area (x, y) is in: 0 the left's (x = 0), 1 the right's, −1 neither
    (VSSReferee's ``isInsideGoalArea``: the goal included, the borders not)."""
    if abs(y - _CY) < _AREA_Y:
        if x < AREA_DEPTH:
            return 0
        if x > LENGTH - AREA_DEPTH:
            return 1
    return -1


class Referee:
    """Judges each tick: a goal, a foul, or nothing (``judge``); after a foul ``kicker`` is
    the side that takes it (0 left, 1 right, −1 a free ball's nobody). ``left_team`` is the
    team (0 blue: robots 0–2, 1 yellow: 3–5) on the left; ``swap()`` turns the ends round.
    ``in_area`` counts each robot's ticks in its own goal area (``goalkeeper``)."""

    def __init__(self, rate_hz: float = 60.0, stuck_s: float = STUCK_S,
                 stuck_speed: float = STUCK_SPEED_M_S, area_s: float = AREA_S,
                 left_team: int = 0):
        self.dt = 1.0 / rate_hz
        self.stuck_ticks = int(round(stuck_s * rate_hz))
        self.area_ticks = int(round(area_s * rate_hz))
        self.stuck_speed = stuck_speed
        self.left_team = left_team
        self.in_area = [0] * 6
        self.kicker = -1
        self.still = 0
        self.still_in_area = False
        self.crowd = [0, 0]  # ticks a side's own robots crowd its area with the ball
        self.siege = [0, 0]  # ticks the other side's robots crowd a side's area with it

    def restart(self) -> None:
        """The ball was put down: every clock starts again."""
        self.still = 0
        self.still_in_area = False
        self.crowd[0] = self.crowd[1] = self.siege[0] = self.siege[1] = 0

    def swap(self) -> None:
        """Half time: the teams change ends."""
        self.left_team = 1 - self.left_team

    def goalkeeper(self, team: int) -> int:
        """Team ``team``'s goalkeeper (0–2 within it): the robot that has spent longest in
        its own goal area, the lowest number on a tie (robot 0 while none has been)."""
        counts = self.in_area[3 * team:3 * team + 3]
        return counts.index(max(counts))

    def judge(self, ball, ball_velocity, poses) -> str | None:
        """The call for this tick: GOAL_LEFT, GOAL_RIGHT, FREE_BALL, PENALTY_KICK,
        GOAL_KICK or None; ``poses`` the six robots (blue's first), in the field's frame."""
        bx, by = ball
        goal = crossed(bx, by)
        if goal is not None:
            return goal
        ball_area = area_of(bx, by)
        own = [0, 0]     # robots in their own side's area
        inside = [0, 0]  # robots in the other side's area
        right_first = self.left_team == 1
        in_area = self.in_area
        for k in range(6):
            side = area_of(poses[k][0], poses[k][1])
            if side < 0:
                continue
            home = 1 if (k < 3) == right_first else 0  # the side whose goal it defends
            if side == home:
                own[side] += 1
                in_area[k] += 1
            else:
                inside[side] += 1
        for side in (0, 1):
            if side == ball_area and own[side] >= CROWD:
                self.crowd[side] += 1
                if self.crowd[side] >= self.area_ticks:
                    self.kicker = 1 - side
                    return PENALTY_KICK
            else:
                self.crowd[side] = 0
            if side == ball_area and inside[side] >= CROWD:
                self.siege[side] += 1
                if self.siege[side] >= self.area_ticks:
                    self.kicker = side
                    return GOAL_KICK
            else:
                self.siege[side] = 0
        vx, vy = ball_velocity
        if vx * vx + vy * vy < self.stuck_speed * self.stuck_speed:
            if (ball_area >= 0) != self.still_in_area:  # in or out: the clock starts again
                self.still_in_area = ball_area >= 0
                self.still = 0
            self.still += 1
            if self.still >= self.stuck_ticks:
                if ball_area >= 0 and not self._contested(bx, by, poses):
                    self.kicker = 1 - ball_area
                    return PENALTY_KICK
                self.kicker = -1
                return FREE_BALL
        else:
            self.still = 0
        return None

    def _contested(self, bx: float, by: float, poses) -> bool:
        """Whether robots of both teams are within ``NEAR_M`` of the ball."""
        near = [False, False]
        r2 = NEAR_M * NEAR_M
        for k in range(6):
            if (poses[k][0] - bx) ** 2 + (poses[k][1] - by) ** 2 <= r2:
                near[k // 3] = True
        return near[0] and near[1]


def kick_off(left_kicks: bool) -> tuple[list[tuple[float, float, float]], tuple[float, float]]:
    """The kick-off places: the left team's robots (goalkeeper, defender, attacker), then
    the right team's, facing the other end; the ball on the centre mark. The team that
    kicks off has its attacker nearer the ball."""
    cx, cy = CENTRE
    poses = []
    for left in (True, False):
        sign = -1.0 if left else 1.0
        heading = 0.0 if left else math.pi
        kicks = left_kicks == left
        for role in ("goalkeeper", "defender", "attacker"):
            d = KICKER if role == "attacker" and kicks else KICK_OFF[role]
            poses.append((cx + sign * d, cy, heading))
    return poses, (cx, cy)


def free_ball(poses, ball) -> tuple[list[tuple[float, float, float]], tuple[float, float]]:
    """The free-ball places: the ball on the mark of its quadrant; of each team, the robot
    nearest the ball beside it on its own side, the one nearest its goal in goal, the
    third on the mirror mark (across the long axis) on its own side."""
    cx, cy = CENTRE
    mx = cx + (FREE_BALL_X if ball[0] >= cx else -FREE_BALL_X)
    my = cy + (FREE_BALL_Y if ball[1] >= cy else -FREE_BALL_Y)
    out = list(poses)
    for team, sign in ((0, -1.0), (1, 1.0)):
        members = [team * 3 + k for k in range(3)]
        near = min(members, key=lambda i: (poses[i][0] - ball[0]) ** 2
                   + (poses[i][1] - ball[1]) ** 2)
        rest = [i for i in members if i != near]
        goal_x = 0.0 if team == 0 else LENGTH
        keeper = min(rest, key=lambda i: abs(poses[i][0] - goal_x))
        other = rest[0] if rest[1] == keeper else rest[1]
        heading = 0.0 if team == 0 else math.pi
        out[near] = (mx + sign * BESIDE, my, heading)
        out[keeper] = (cx + sign * KICK_OFF["goalkeeper"], cy, heading)
        out[other] = (mx + sign * BESIDE, WIDTH - my, heading)
    return out, (mx, my)
