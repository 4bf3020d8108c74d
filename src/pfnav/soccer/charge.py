"""The ``pfnav`` strategy's charge: the attacker near the ball on Kim et al.'s univector
field, at full speed, with no dynamic window, to a point ``CHARGE_BEYOND`` past the ball on
its line to the opponent goal (``attack.aim``, turned to fit the walls), so that it arrives
behind the ball facing the goal and drives on through it; the robots it avoids (its
teammates, and opponents more than ``contest`` from the ball) turn it away from the
nearest by Lim et al.'s composition. Opponents at the ball are contested: driven through
with the ball.

Within ``charge`` of the ball (``Roles``'s setting; 0 turns it off) the attacker charges
where it is roughly behind the ball (``behind_ball``: within ``cone`` of its line to the
goal) or an opponent presses the ball (``attack.pressed``); from beside a free ball, or
farther off, it goes round to behind the ball as before (``soccer/roles``: the runner, then
the Navigator's staged approach, the strike). The charge runs without the dynamic window:
with it (checked against the robots it avoids) it lost the ball it contests (−0.62 against
−0.07 over 40 matches with univector). With ``shoot`` it aims at the goal's open side
(``open_side``); with ``ahead_s`` it leads a rolling ball; with ``support`` the defender
follows an attack in the opponent half (``support``). The field and its avoidance are
the baseline's own, written once (``soccer/univector.steer``; its constants the Navigator's
``Approach`` settings, Lim et al.'s evolved ones). Per tick it loops over plain floats.

In the team's own view (its goal at x = 0, attacking +x), as ``soccer/roles``.
"""

from __future__ import annotations

import math

from pfnav.robot.drive import DiffDrive
from pfnav.robot.navigator import Navigator
from pfnav.robot.univector import feasible_approach
from pfnav.soccer.attack import aim
from pfnav.soccer.field import BALL_RADIUS, LENGTH, WIDTH
from pfnav.soccer.strategy import TeamFrame
from pfnav.soccer.univector import steer

#: How far past the ball the field leads (m): the robot arrives moving through it.
CHARGE_BEYOND = 0.05
#: The run-up the walls must leave behind the ball (m).
CHARGE_RUN_UP = 0.05
#: Its turn gain (rad/s per rad; the field and its avoidance are ``univector.steer``'s).
CHARGE_GAIN = 10.0
#: The charge's cone behind the ball is this much wider than ``cone`` × the way back (m).
CONE_SLACK = 0.02
#: An opponent within this of the opponent goal's centre (m) is its goalkeeper, for
#: ``open_side``.
KEEPER_NEAR = 0.3


def behind_ball(along: float, across: float, cone: float) -> bool:
    """Whether a robot ``along`` and ``across`` the ball's line to the goal (m; ``along`` < 0
    behind the ball) is roughly behind it: within ``cone`` (m across per m back) and
    ``CONE_SLACK`` of the line."""
    return along < 0.0 and abs(across) < CONE_SLACK - cone * along


def open_side(frame: TeamFrame, shoot: float) -> float:
    """The y to shoot at on the opponent goal line: ``shoot`` (m) off its centre on the side
    away from the opponent nearest the goal's centre, where one stands within
    ``KEEPER_NEAR`` of it; else the centre."""
    cy = 0.5 * WIDTH
    if not shoot:
        return cy
    near2, oy = KEEPER_NEAR * KEEPER_NEAR, cy
    seen = False
    for o in frame.opponents:
        d2 = (o[0] - LENGTH) ** 2 + (o[1] - cy) ** 2
        if d2 < near2:
            near2, oy, seen = d2, o[1], True
    if not seen:
        return cy
    return cy - shoot if oy > cy else cy + shoot


def aim_at(robot: DiffDrive, bx: float, by: float, ty: float) -> tuple[float, float]:
    """The unit direction to push the ball at (bx, by) in: at (LENGTH, ``ty``), or along a
    side wall it lies against (``attack.aim``'s rule)."""
    if ty == 0.5 * WIDTH:
        return aim(robot, bx, by)
    ux, uy = LENGTH - bx, ty - by
    wall = robot.half + BALL_RADIUS
    if (by < wall and uy > 0.0) or (by > WIDTH - wall and uy < 0.0):
        return 1.0, 0.0
    n = math.hypot(ux, uy) or 1.0
    return ux / n, uy / n


def charge(robot: DiffDrive, k: int, pose, frame: TeamFrame, contest: float,
           shoot: float = 0.0, ahead_s: float = 0.0) -> tuple[float, float]:
    """Robot ``k``'s wheel speeds on the univector field through the ball (see the
    module), turned away from the nearest robot it avoids: a teammate, or an opponent more
    than ``contest`` (m) from the ball; at the goal's open side ``shoot`` off its centre
    (``open_side``); the ball led ``ahead_s`` (s) along its velocity."""
    back = robot.half + BALL_RADIUS
    bx = min(max(frame.ball[0] + ahead_s * frame.ball_velocity[0], back), LENGTH - back)
    by = min(max(frame.ball[1] + ahead_s * frame.ball_velocity[1], back), WIDTH - back)
    ux, uy = aim_at(robot, bx, by, open_side(frame, shoot))
    asked = math.atan2(uy, ux)
    fitted = feasible_approach(bx, by, asked, back, CHARGE_RUN_UP, robot.half, LENGTH, WIDTH)
    a = asked if fitted is None else fitted
    c, s = math.cos(a), math.sin(a)
    tx, ty = bx + CHARGE_BEYOND * c, by + CHARGE_BEYOND * s
    return steer(robot, k, pose, frame, a, (tx, ty), contest, CHARGE_GAIN)


def support(robot: DiffDrive, nav: Navigator, behind: float, pose, ball, others,
            velocities) -> tuple[float, float]:
    """The defender's wheel speeds with the ball in the opponent half (``support``): by its
    Navigator to ``behind`` (m) behind the ball on its line to the opponent goal
    (``attack.aim``), kept a reach inside the walls."""
    bx, by = ball
    ux, uy = aim(robot, bx, by)
    r = robot.reach
    place = (min(max(bx - behind * ux, r), LENGTH - r),
             min(max(by - behind * uy, r), WIDTH - r))
    cmd = nav.step(pose, place, others, velocities)
    return cmd.left, cmd.right
