"""The ``pfnav`` strategy's attacker at the ball: where to push it, when to run through it
(the strike and the push) and the run itself.

The attacker meets the ball along its line to the opponent goal's centre (the Navigator's
approach direction, staged: it arrives behind the ball facing the goal; along the wall
where the ball lies against one). Lined up behind the ball, within ``strike`` of it and
about 17° of the line (``STRIKE_BEGIN``), a face within ``STRIKE_FACE`` of the ball, it
drives at the ball at full speed (with ``guard``, through its Navigator's dynamic window,
so that the run does not ram a robot beside its way); once begun, the run holds on in a
wider cone (``STRIKE_HOLD``: a run begun facing away, or ended as it turned, took turns with
the approach, and the robot rocked short of the ball). Within ``push`` of the ball, with
the ball ahead of it (nearer the opponent end) and no opponent in the way (``LANE`` beyond
the ball, a robot's width), it pushes the ball at once, the way it stands, through the
window: a ball sent on past the opponents is one they chase toward their own goal.
Opponents within ``contest`` of the ball are contested, not avoided (0.15 m, the league's
line between a contest at the ball and a touch away from it; under the old conduct rule it
was 0); teammates always are avoided; on the wrong side of the ball (``WRONG_SIDE``) the
ball is an obstacle too, so that it goes round rather than push it back. More than ``far``
from the ball it runs to the place behind it by the paper's field alone. Within
``charge`` of the ball, behind it or under pressure, it charges instead
(``soccer/charge``).

In the team's own view (its goal at x = 0, attacking +x), as ``soccer/roles``; the
settings named in quotes are ``Roles``'s.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from pfnav.geometry import flat
from pfnav.robot.drive import DiffDrive
from pfnav.robot.navigator import Navigator
from pfnav.soccer.field import BALL_RADIUS, LENGTH, WIDTH
from pfnav.soccer.strategy import TeamFrame, drive_at

#: How far beyond the ball a push's way must be clear of opponents, and how near to its
#: line (m): a robot's half and the ball's radius, and 1 cm. The way begins ``LANE_BACK``
#: behind the ball (m).
LANE = 0.3
LANE_HALF = 0.07
LANE_BACK = 0.05
#: A push is made only under pressure: an opponent within ``PRESSURE`` of the ball (m),
#: or one coming at it that would be there within ``PRESSURE_S`` (s). With none, there
#: is time to line up on the goal.
PRESSURE = 0.5
PRESSURE_S = 2.0


class Cone(NamedTuple):
    """Where behind the ball a strike may run: within ``lateral`` (m) of the ball's line to
    the goal at the ball, ``per_metre`` (m) wider for each metre back, and up to ``back``
    (m) further back than the strategy's ``strike``."""

    lateral: float
    per_metre: float
    back: float


#: A strike begins within ``STRIKE_BEGIN`` (about 17° of the line: atan 0.3) with either
#: face within ``STRIKE_FACE`` (rad) of the ball, then holds on within ``STRIKE_HOLD``.
STRIKE_BEGIN = Cone(0.02, 0.3, 0.0)
STRIKE_HOLD = Cone(0.05, 0.5, 0.05)
STRIKE_FACE = math.radians(15.0)
_SIN_FACE = math.sin(STRIKE_FACE)
#: Nearer the opponent end than this behind the ball (m, along its line to the goal), the
#: attacker is on its wrong side: the ball is an obstacle, gone round.
WRONG_SIDE = 0.02


def aim(robot: DiffDrive, bx: float, by: float) -> tuple[float, float]:
    """The unit direction to push the ball in: at the opponent goal's centre, or, with the
    ball against a side wall (nearer it than a robot's half side), along the wall toward
    the other end, since the place behind it on the line to the goal would be inside the
    wall."""
    ux, uy = LENGTH - bx, 0.5 * WIDTH - by
    wall = robot.half + BALL_RADIUS
    if (by < wall and uy > 0.0) or (by > WIDTH - wall and uy < 0.0):
        return 1.0, 0.0
    n = math.hypot(ux, uy) or 1.0
    return ux / n, uy / n


def behind(robot: DiffDrive, bx: float, by: float) -> tuple[float, float]:
    """Behind the ball on the line it is to be pushed along, a body's reach back."""
    ux, uy = aim(robot, bx, by)
    back = robot.half + BALL_RADIUS
    return bx - back * ux, by - back * uy


def pushing(bx: float, by: float, dx: float, dy: float, opponents, speeds) -> bool:
    """Whether to push along (dx, dy) through the ball: under pressure (an opponent within
    ``PRESSURE`` of it, or coming at it to be there within ``PRESSURE_S``), and no
    opponent in the way, from ``LANE_BACK`` behind it to ``LANE`` beyond, within
    ``LANE_HALF`` of the line."""
    n = math.hypot(dx, dy)
    cx, cy = dx / n, dy / n
    pressed = False
    for o, (u, v) in zip(opponents, speeds):
        ox, oy = o[0] - bx, o[1] - by
        if -LANE_BACK < ox * cx + oy * cy < LANE and abs(oy * cx - ox * cy) < LANE_HALF:
            return False
        d2 = ox * ox + oy * oy
        closing = -(ox * u + oy * v)  # the speed at the ball times the distance
        pressed = pressed or d2 < PRESSURE * PRESSURE or closing * PRESSURE_S > d2
    return pressed


def pressed(bx: float, by: float, opponents, speeds) -> bool:
    """Whether the ball at (bx, by) is under pressure: an opponent within ``PRESSURE`` of
    it, or coming at it to be there within ``PRESSURE_S``."""
    for o, (u, v) in zip(opponents, speeds):
        ox, oy = o[0] - bx, o[1] - by
        d2 = ox * ox + oy * oy
        if d2 < PRESSURE * PRESSURE or -(ox * u + oy * v) * PRESSURE_S > d2:
            return True
    return False


def strikes(held_on: bool, strike: float, pose, ex: float, ey: float, along: float,
            across: float) -> bool:
    """Whether the strike runs this tick: the robot ``along`` and ``across`` the ball's
    line to the goal (m; ``along`` < 0 behind the ball), at (``ex``, ``ey``) from the
    ball, inside ``STRIKE_BEGIN`` facing the ball, or inside ``STRIKE_HOLD`` once begun
    (``held_on``), within ``strike`` of the ball (and the cone's ``back``)."""
    cone = STRIKE_HOLD if held_on else STRIKE_BEGIN
    return (-strike - cone.back < along < 0.0
            and abs(across) < cone.lateral - cone.per_metre * along
            and (held_on or abs(math.sin(math.atan2(-ey, -ex) - pose[2])) < _SIN_FACE))


def through(robot: DiffDrive, nav: Navigator, guard: bool, pose, frame: TeamFrame, others,
            velocities) -> tuple[float, float]:
    """At the ball at full speed; with ``guard``, through the Navigator's window (the ball
    met), so that the run does not ram a robot beside it."""
    bx, by = frame.ball
    left, right = drive_at(pose, frame.ball, robot.max_speed, robot)
    if guard and nav.safety:
        left, right = nav.window.wheels(
            pose[0], pose[1], pose[2], nav.last.left, nav.last.right, left, right,
            bx - pose[0], by - pose[1], flat(others), flat(velocities),
            (bx, by, frame.ball_velocity[0], frame.ball_velocity[1],
             robot.half + BALL_RADIUS, True))
    return left, right


def round_to(robot: DiffDrive, nav: Navigator, runner: Navigator, far: float, pose,
             frame: TeamFrame, others, velocities, ux: float, uy: float) -> tuple[float, float]:
    """Round to behind the ball, to meet it along (``ux``, ``uy``): more than ``far`` from
    there, straight there at full speed by the field alone (the ``runner``); nearer, by
    ``nav``'s approach."""
    place = behind(robot, frame.ball[0], frame.ball[1])
    if math.hypot(pose[0] - place[0], pose[1] - place[1]) > far:
        cmd = runner.step(pose, place, others, velocities, frame.ball_velocity)
        nav.reset()
    else:
        cmd = nav.step(pose, frame.ball, others, velocities, frame.ball_velocity,
                       approach=math.atan2(uy, ux))
    return cmd.left, cmd.right
