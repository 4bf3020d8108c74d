"""The referee, after the VSSS rules in their simple form: a goal when the ball has wholly
crossed the goal line between the posts, a kick-off after it, and a free ball when the
ball has been stuck (slower than 0.1 m/s) for 10 s (VSSReferee waits 5 s;
``docs/references.md#referee``). The free ball is put on its quadrant's mark wherever it stood (the
league gives a penalty or a goal kick inside a goal area; that is left out here).

Places are in the field's frame; ``left`` is the team defending the goal at x = 0.
"""

from __future__ import annotations

import math

from pfnav.soccer.field import (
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
#: How close the kicking-off team's attacker stands to the centre (m), inside the
#: other's 0.2 m: the conceding side has the ball.
KICKER = 0.1
#: Beside the ball at a free ball, along x (m).
BESIDE = 0.2


def crossed(x: float, y: float) -> str | None:
    """Which goal the ball at (x, y) is in, wholly past the line between the posts, or
    None: on the line or beside the goal is no goal."""
    if POST_LOW < y < POST_HIGH:
        if x < -BALL_RADIUS:
            return GOAL_LEFT
        if x > LENGTH + BALL_RADIUS:
            return GOAL_RIGHT
    return None


class Referee:
    """Judges each tick: a goal, a free ball, or nothing. ``stuck_s`` and ``stuck_speed``
    make the free-ball rule."""

    def __init__(self, rate_hz: float = 60.0, stuck_s: float = 10.0,
                 stuck_speed: float = 0.1):
        self.dt = 1.0 / rate_hz
        self.stuck_ticks = int(round(stuck_s * rate_hz))
        self.stuck_speed = stuck_speed
        self.still = 0

    def restart(self) -> None:
        """The ball was put down: its stuck clock starts again."""
        self.still = 0

    def judge(self, ball, ball_velocity) -> str | None:
        """The call for this tick: GOAL_LEFT, GOAL_RIGHT, FREE_BALL or None."""
        goal = crossed(ball[0], ball[1])
        if goal is not None:
            return goal
        if math.hypot(ball_velocity[0], ball_velocity[1]) < self.stuck_speed:
            self.still += 1
            if self.still >= self.stuck_ticks:
                return FREE_BALL
        else:
            self.still = 0
        return None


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
