"""The deflection (``pfnav[deflect=1]``, the default): the attacker and the defender meet a
rolling ball in its way, where it will be, and stand there with a face set to send it on
at the opponent goal (the face's normal halfway between the ball's way back and the goal).

A chaser dribbles: it runs behind the ball, pushes it wherever it rolls and turns after it
when it glances off, so a dribble turned toward the opponent goal is pushed on there by the
opponent that was dribbling it. The robot stands still, so a dribbler that runs into it is
the one that drove (the touch is laid on the dribbler).

In the team's own view (its goal at x = 0, attacking +x), as ``soccer/roles``.
"""

from __future__ import annotations

import math

from pfnav.robot.drive import DiffDrive, wheels
from pfnav.robot.navigator import Navigator
from pfnav.soccer.field import BALL_RADIUS, LENGTH, POST_HIGH, POST_LOW, WIDTH
from pfnav.soccer.strategy import TeamFrame
from pfnav.units import wrap

#: A ball is deflected when it rolls faster than ``DEFLECT_V`` (m/s), not within about 37°
#: of straight at the opponent end (its direction's x at most ``DEFLECT_X``) nor on its way
#: into the opponent goal, with an opponent behind it; it is met at the first of
#: ``DEFLECT_AHEAD`` (m ahead of it) that the robot reaches in time: a straight run at the
#: top speed and ``DEFLECT_S`` (s) to turn, within ``DEFLECT_F`` of the ball's time there
#: at its speed now (more than that time: the ball slows on its way).
DEFLECT_V = 0.3
DEFLECT_X = 0.8
DEFLECT_AHEAD = (0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8)
DEFLECT_S = 0.15
DEFLECT_F = 1.2
#: Within this of its place (m) the deflecting robot stops and turns its face; the place
#: where the ball is met is at least ``DEFLECT_WALL`` inside the walls (m): nearer, the
#: ball meets the wall first.
DEFLECT_AT = 0.03
DEFLECT_WALL = 0.08
#: A face's normal shorter than this (before it is made a unit vector; the ball's way
#: back and the goal's direction opposite) gives no deflection.
NORMAL_MIN = 1e-6
#: At its place, the robot turns its face to the normal at ``FACE_GAIN`` (rad/s per rad of
#: error), at most ``FACE_TURN`` (rad/s).
FACE_GAIN = 12.0
FACE_TURN = 20.0

Way = tuple[float, float, float]


def where(robot: DiffDrive, pose, frame: TeamFrame) -> Way | None:
    """Where a robot at ``pose`` stands to deflect the rolling ball at the opponent goal,
    and the normal of the face to meet it with: (x, y, angle), or None where the ball is
    not to be deflected or the robot would not get there in time (see ``DEFLECT_V``)."""
    bx, by = frame.ball
    vx, vy = frame.ball_velocity
    speed = math.hypot(vx, vy)
    if speed < DEFLECT_V:
        return None
    ux, uy = vx / speed, vy / speed
    if ux > DEFLECT_X or (ux > 0.0 and POST_LOW < by + uy * (LENGTH - bx) / ux < POST_HIGH):
        return None  # on its way there already
    if not any((o[0] - bx) * ux + (o[1] - by) * uy < 0.0 for o in frame.opponents):
        return None  # nobody to push it on
    off = robot.half + BALL_RADIUS
    for ahead in DEFLECT_AHEAD:
        px, py = bx + ux * ahead, by + uy * ahead
        if not (DEFLECT_WALL < px < LENGTH - DEFLECT_WALL
                and DEFLECT_WALL < py < WIDTH - DEFLECT_WALL):
            return None  # it meets a wall first
        gx, gy = LENGTH - px, 0.5 * WIDTH - py
        g = math.hypot(gx, gy)
        nx, ny = gx / g - ux, gy / g - uy
        n = math.hypot(nx, ny)
        if n < NORMAL_MIN:
            return None
        nx, ny = nx / n, ny / n
        cx, cy = px - off * nx, py - off * ny
        run = math.hypot(cx - pose[0], cy - pose[1]) / robot.max_speed + DEFLECT_S
        if run < DEFLECT_F * ahead / speed:
            return cx, cy, math.atan2(ny, nx)
    return None


def stand_in(robot: DiffDrive, nav: Navigator, pose, way: Way, others,
             velocities) -> tuple[float, float]:
    """To the deflection's place (``way``: x, y and the face's normal) by the Navigator;
    there, still, turning the nearer face (front or back) to the normal."""
    x, y, normal = way
    if math.hypot(x - pose[0], y - pose[1]) > DEFLECT_AT:
        cmd = nav.step(pose, (x, y), others, velocities)
        return cmd.left, cmd.right
    nav.reset()
    error = wrap(normal - pose[2])
    if abs(error) > 0.5 * math.pi:  # the back face is the nearer
        error -= math.copysign(math.pi, error)
    return wheels(0.0, max(-FACE_TURN, min(FACE_TURN, FACE_GAIN * error)), robot.track)
