"""The ``univector`` strategy: a baseline in the style league teams publish, stronger than
``chaser``, written from published descriptions (``docs/references.md#univector-field``).

- **goalkeeper** (robot 0, fixed): on its goal line between the posts, where the ball would
  cross it (``keeper.place_y``), sliding along the line (``keeper.keep_line``); a slow ball
  in its goal area, ahead of it, is driven at (cleared).
- **attacker** (the nearer of the other two to the place behind the ball, with
  hysteresis): on Kim et al.'s univector field (``univector.move_to_goal``) about a point
  ``push`` beyond the ball on its line to the opponent goal (``attack.aim``, turned to fit
  the walls by ``univector.feasible_approach``), so that it arrives behind the ball facing
  the goal and drives on through it. Lim et al.'s composition turns it away from the
  nearest robot, teammates and opponents more than ``contest`` from the ball: at the
  ball, opponents are contested, not avoided.
- **midfielder** (the other): with the ball in its own half, it covers on the line from
  its goal's centre to the ball, ``cover`` from the ball (out of its goal area); in the
  opponent half it follows the attack, ``follow`` behind the ball on its line to the goal.
- A robot with the ball against it (the keeper anywhere, the others in their own half with
  the ball not ahead of them) **spins**, the face that meets the ball sweeping it toward
  the other end.

Every robot runs at full speed (no dynamic window, no planner): each command is a heading
and a speed (``strategy.drive_at``). Per tick it loops over plain floats; the settings are
checked at construction.

In the team's own view (its goal at x = 0, attacking +x), as ``soccer/strategy``.
"""

from __future__ import annotations

import math

from pfnav import checks
from pfnav.robot.drive import DiffDrive
from pfnav.robot.settings import Approach
from pfnav.robot.univector import feasible_approach, move_to_goal
from pfnav.soccer.attack import aim
from pfnav.soccer.field import AREA_DEPTH, BALL_RADIUS, LENGTH, WIDTH, in_goal_area
from pfnav.soccer.keeper import CLEAR_V, KEEPER_X, ON_LINE, keep_line, place_y
from pfnav.soccer.strategy import TeamFrame, drive_at, strategy
from pfnav.units import wrap

#: Lim, Choi, Kim & Kim (IFAC 2008)'s evolved constants (m): the spirals' radius de and
#: gain kr, the avoidance's full-weight gap dmin and width δ (the Navigator's own, said once
#: in its ``Approach`` settings).
SPIRAL_RADIUS = Approach.spiral_radius
SPIRAL_GAIN = Approach.spiral_gain
AVOID_DISTANCE = Approach.avoid_distance
AVOID_WIDTH = Approach.avoid_width
#: A heading is driven at by a point this far along it (m; ``drive_at`` takes a point).
CARROT = 0.1
#: A weight below this turns nothing (Lim et al.'s Gaussian never reaches 0).
AVOID_FLOOR = 1e-3
#: The keeper's line turn: facing within this of along the line (|cos θ| below it), it
#: slides; else it turns on the spot (rad/s per rad).
ALONG = 0.5
TURN_GAIN = 10.0
#: A robot goes to a place at this gain (m/s per m), held to the top speed, and stands
#: within ``AT_PLACE`` (m).
PLACE_GAIN = 6.0
AT_PLACE = 0.01
#: A robot spins with the ball within its reach and this (m) of its centre; one not the
#: keeper only with the ball no more than ``SPIN_AHEAD`` (m) ahead of its centre along x.
SPIN_MARGIN = 0.01
SPIN_AHEAD = 0.0
#: The attacker runs through the ball from within this cone behind it (m across per m
#: back, about 27°), else it goes round to the point ``stage`` behind it first.
STAGE_CONE = 0.5
#: The attacker's run-up that the walls must leave room for behind the ball (m).
RUN_UP = 0.05
#: The midfielder keeps its centre this far in front of its goal area (m, a robot's reach).
AREA_MARGIN = 0.055


def steer(robot: DiffDrive, k: int, pose, frame: TeamFrame, a: float, target,
          contest: float, gain: float) -> tuple[float, float]:
    """Robot ``k``'s wheel speeds on Kim's univector field: the spirals to ``target``
    (x, y) arrived at along the heading ``a`` (rad), turned away from the nearest robot it
    avoids by Lim et al.'s composition (a Gaussian weight on the gap between the two
    bodies): a teammate, or an opponent more than ``contest`` (m) from the ball; driven at
    a point ``CARROT`` along the heading, full speed, at ``gain`` (rad/s per rad)."""
    x, y = pose[0], pose[1]
    c, s = math.cos(a), math.sin(a)
    tx, ty = target
    px = c * (x - tx) + s * (y - ty)
    py = -s * (x - tx) + c * (y - ty)
    phi = move_to_goal(px, py, SPIRAL_RADIUS, SPIRAL_GAIN) + a
    near2 = math.inf
    ox = oy = 0.0
    for j, o in enumerate(frame.own):
        if j != k:
            d2 = (o[0] - x) ** 2 + (o[1] - y) ** 2
            if d2 < near2:
                near2, ox, oy = d2, o[0], o[1]
    c2 = contest * contest
    fx, fy = frame.ball
    for o in frame.opponents:
        if (o[0] - fx) ** 2 + (o[1] - fy) ** 2 > c2:
            d2 = (o[0] - x) ** 2 + (o[1] - y) ** 2
            if d2 < near2:
                near2, ox, oy = d2, o[0], o[1]
    if near2 < math.inf:
        gap = math.sqrt(near2) - robot.size
        g = 1.0 if gap <= AVOID_DISTANCE else math.exp(
            -((gap - AVOID_DISTANCE) ** 2) / (2.0 * AVOID_WIDTH * AVOID_WIDTH))
        if g > AVOID_FLOOR:
            phi += g * wrap(math.atan2(y - oy, x - ox) - phi)
    return drive_at(pose, (x + CARROT * math.cos(phi), y + CARROT * math.sin(phi)),
                    robot.max_speed, robot, gain)


@strategy("univector")
class Univector:
    """A goalkeeper on its line, an attacker on the univector field and a midfielder that
    covers and follows (see the module). Settings: ``push`` (m beyond the ball the field
    leads to), ``lookahead`` (s the ball is led by along its velocity), ``contest`` (m:
    opponents nearer the ball are not avoided), ``cover`` and ``follow`` (m, the
    midfielder's distances from the ball), ``switch_m`` (m, the attacker's hysteresis),
    ``clear`` (1: the keeper clears a ball in its area slower than ``clear_v`` m/s; 0: it
    holds its line), ``spin`` (1: a robot with the ball against it spins it away),
    ``gain`` (rad/s per rad of heading error, ``drive_at``'s) and ``stage`` (m: from
    outside the cone behind the ball, the attacker goes round to this far behind it first;
    0, the default, follows the field to the point beyond the ball from anywhere). Each is
    checked here: a bad one is a one-line error naming it."""

    def __init__(self, rate_hz: float = 60.0, robot: DiffDrive | None = None,
                 push: float = 0.05, lookahead: float = 0.0, contest: float = 0.15,
                 cover: float = 0.3, follow: float = 0.3, switch_m: float = 0.1,
                 clear: float = 1.0, clear_v: float = CLEAR_V, spin: float = 1.0,
                 gain: float = 10.0, stage: float = 0.0):
        self.robot = DiffDrive() if robot is None else robot
        checks.number(rate_hz, "rate_hz", gt=0.0, le=10_000.0)
        self.push = checks.number(push, "push", ge=0.0, le=0.5)
        self.lookahead = checks.number(lookahead, "lookahead", ge=0.0, le=2.0)
        self.contest = checks.number(contest, "contest", ge=0.0, le=LENGTH)
        self.cover = checks.number(cover, "cover", ge=0.0, le=LENGTH)
        self.follow = checks.number(follow, "follow", ge=0.0, le=LENGTH)
        self.switch_m = checks.number(switch_m, "switch_m", ge=0.0, le=10.0)
        self.clear = checks.number(clear, "clear", ge=0.0, le=1.0) >= 0.5
        self.clear_v = checks.number(clear_v, "clear_v", ge=0.0, le=10.0)
        self.stage = checks.number(stage, "stage", ge=0.0, le=0.5)
        self.gain = checks.number(gain, "gain", gt=0.0, le=100.0)
        self.spin = checks.number(spin, "spin", ge=0.0, le=1.0) >= 0.5
        self.back = self.robot.half + BALL_RADIUS
        self.touch2 = (self.robot.reach + BALL_RADIUS + SPIN_MARGIN) ** 2
        self.reset()

    def reset(self) -> None:
        """A new play: robot 2 attacks, as at kick-off."""
        self.attacker = 2
        #: For the viewer (``server/intent``), never read here: the last frame played, the
        #: attacker's target and approach (x, y, rad), the midfielder's place.
        self.seen: TeamFrame | None = None
        self.aimed: tuple[float, float, float] | None = None
        self.covering: tuple[float, float] | None = None

    # -- the roles --------------------------------------------------------------------

    def goalkeeper(self, pose, frame: TeamFrame) -> tuple[float, float]:
        """On its line where the ball would cross it; a slow ball in its area cleared."""
        robot = self.robot
        bx, by = frame.ball
        if (spun := self.spun(pose, frame, True)) is not None:
            return spun
        if (self.clear and in_goal_area(bx, by, left=True) and bx > pose[0]
                and math.hypot(*frame.ball_velocity) < self.clear_v):
            return drive_at(pose, frame.ball, robot.max_speed, robot)
        y = place_y(robot, frame)
        x, _, theta = pose
        if abs(x - KEEPER_X) < ON_LINE:
            if abs(math.cos(theta)) < ALONG:
                return keep_line(robot, pose, y)
            # Turn on the spot to face along the line (the nearer face).
            error = wrap(0.5 * math.pi - theta)
            if abs(error) > 0.5 * math.pi:
                error = wrap(error - math.pi)
            half = 0.5 * TURN_GAIN * error * robot.track
            top = robot.max_speed
            return max(-top, min(top, -half)), max(-top, min(top, half))
        return self.go(pose, (KEEPER_X, y))

    def spun(self, pose, frame: TeamFrame, keeper: bool) -> tuple[float, float] | None:
        """A spin that sweeps the ball against the robot toward the other end (the
        keeper's, always; another's in its own half with the ball not ahead of it), or
        None."""
        bx, by = frame.ball
        x, y, _ = pose
        if not self.spin or (bx - x) ** 2 + (by - y) ** 2 > self.touch2:
            return None
        if not keeper and (bx > 0.5 * LENGTH or bx > x + SPIN_AHEAD):
            return None
        top = self.robot.max_speed
        return (top, -top) if by > y else (-top, top)  # clockwise sweeps +y toward +x

    def go(self, pose, place) -> tuple[float, float]:
        """To ``place`` at full speed, slowing over the last stretch; still there."""
        d = math.hypot(place[0] - pose[0], place[1] - pose[1])
        if d < AT_PLACE:
            return 0.0, 0.0
        return drive_at(pose, place, min(self.robot.max_speed, PLACE_GAIN * d), self.robot)

    def field(self, pose, frame: TeamFrame, k: int) -> tuple[float, float]:
        """Robot ``k`` on the univector field to the point ``push`` beyond the (led) ball,
        turned away from the nearest robot it avoids."""
        robot = self.robot
        if (spun := self.spun(pose, frame, False)) is not None:
            return spun
        x, y, _ = pose
        bx = frame.ball[0] + self.lookahead * frame.ball_velocity[0]
        by = frame.ball[1] + self.lookahead * frame.ball_velocity[1]
        r = self.back
        bx = min(max(bx, r), LENGTH - r)
        by = min(max(by, r), WIDTH - r)
        ux, uy = aim(robot, bx, by)
        asked = math.atan2(uy, ux)
        fitted = feasible_approach(bx, by, asked, self.back, RUN_UP, robot.half, LENGTH,
                                   WIDTH)
        a = asked if fitted is None else fitted
        c, s = math.cos(a), math.sin(a)
        # Behind the ball (within the cone behind it), the point beyond it; else first
        # the point ``stage`` behind it, so that the spirals bring it round the ball.
        along = (x - bx) * c + (y - by) * s
        across = abs((y - by) * c - (x - bx) * s)
        lead = self.push if (not self.stage or along < 0.0
                             and across < STAGE_CONE * -along + AT_PLACE) else -self.stage
        tx, ty = bx + lead * c, by + lead * s
        self.aimed = (tx, ty, a)  # the attacker's target and approach, for the viewer
        return steer(robot, k, pose, frame, a, (tx, ty), self.contest, self.gain)

    def midfielder(self, pose, frame: TeamFrame) -> tuple[float, float]:
        """Covering the ball from its own goal in its own half; following the attack in
        the other."""
        bx, by = frame.ball
        if bx < 0.5 * LENGTH:
            dx, dy = bx, by - 0.5 * WIDTH
            n = math.hypot(dx, dy) or 1.0
            share = min(self.cover, n) / n
            px, py = bx - share * dx, by - share * dy
            px = max(px, AREA_DEPTH + AREA_MARGIN)
        else:
            ux, uy = aim(self.robot, bx, by)
            px, py = bx - self.follow * ux, by - self.follow * uy
        r = self.robot.reach
        px = min(max(px, r), LENGTH - r)
        py = min(max(py, r), WIDTH - r)
        self.covering = (px, py)  # the midfielder's place, for the viewer
        return self.go(pose, (px, py))

    def cost(self, pose, frame: TeamFrame) -> float:
        """A robot's way to the place behind the ball (m), counted longer from ahead of
        it (it must go round)."""
        bx, by = frame.ball
        ux, uy = aim(self.robot, bx, by)
        d = math.hypot(bx - self.back * ux - pose[0], by - self.back * uy - pose[1])
        ahead = (pose[0] - bx) * ux + (pose[1] - by) * uy
        return d + (2.0 * ahead if ahead > 0.0 else 0.0)

    def act(self, frame: TeamFrame) -> list[tuple[float, float]]:
        """The goalkeeper's, then the attacker's and the midfielder's wheel speeds."""
        self.seen = frame  # the frame played, for the viewer (``server/intent``)
        own = frame.own
        other = 3 - self.attacker
        if self.cost(own[other], frame) < self.cost(own[self.attacker], frame) - self.switch_m:
            self.attacker, other = other, self.attacker
        out = [(0.0, 0.0)] * 3
        out[0] = self.goalkeeper(own[0], frame)
        out[self.attacker] = self.field(own[self.attacker], frame, self.attacker)
        out[other] = self.midfielder(own[other], frame)
        return out
