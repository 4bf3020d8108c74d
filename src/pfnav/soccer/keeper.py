"""The ``pfnav`` strategy's goalkeeper: on its goal line between the posts, where the ball
would cross it (its path if it rolls at the goal, else level with it); there, facing along
the line, it slides with either face, stopping short of a teammate in its way; it clears a
slow ball in its goal area outward.

In the team's own view (its goal at x = 0, attacking +x), as ``soccer/roles``.
"""

from __future__ import annotations

import math

from pfnav.robot.drive import DiffDrive, held, wheels
from pfnav.robot.navigator import Navigator
from pfnav.soccer.field import BALL_RADIUS, POST_HIGH, POST_LOW, WIDTH, in_goal_area
from pfnav.soccer.strategy import TeamFrame, drive_at
from pfnav.units import wrap

#: The goalkeeper's line, its centre's x (m): just in front of the goal line.
KEEPER_X = 0.04
#: A ball rolls at our end when it comes faster than ``ROLLING_IN_V`` along −x (m/s),
#: within 60° of straight (−x over its speed above ``ROLLING_IN_COS``, cos 60°), more than
#: ``ROLLING_IN_OUT`` in front of the keeper's line (m): the keeper meets it where it
#: crosses the line. A ball rolling along the line, or at it already, is met level with
#: it (its crossing, far off or ill defined, sent the keeper to the other post).
ROLLING_IN_V = 0.05
ROLLING_IN_COS = 0.5
ROLLING_IN_OUT = 0.05
#: The keeper's place stays this share of a robot's half side inside the posts.
POST_MARGIN = 0.5
#: The keeper clears a ball in its goal area slower than this (m/s), out of the goal.
CLEAR_V = 0.3
#: On its line: within ``ON_LINE`` of its place's x (m), facing within 30° of along the
#: line (|cos θ| below ``ALONG_LINE``, cos 60°), the keeper slides along it.
ON_LINE = 0.03
ALONG_LINE = 0.5
#: The slide: ``SLIDE_GAIN`` (m/s per m to go), held to the top speed; the turn back to
#: facing along the line at ``TURN_GAIN`` (rad/s per rad), steered back onto the line by
#: ``LINE_GAIN`` (rad per m off it), at most ``LINE_STEER`` (rad).
SLIDE_GAIN = 12.0
TURN_GAIN = 10.0
LINE_GAIN = 8.0
LINE_STEER = 0.5
#: A stuck ball beside the keeper is pushed along its line (``unstick``), the keeper
#: squared up first: turned more than 15° off along the line (|cos θ| above
#: ``UNSTICK_SQUARE``, sin 15°), it turns on the spot, stepping out from the end wall first
#: where it has less than ``UNSTICK_OFF`` (m) of room to turn (its corners sweep its reach;
#: turning there, a corner caught on the post).
UNSTICK_SQUARE = 0.26
UNSTICK_OFF = 0.01
#: The slide stops this short of a teammate's reach (m), beyond the two bodies' touch.
MATE_GAP = 0.005


def place_y(robot: DiffDrive, frame: TeamFrame) -> float:
    """The y of the keeper's place on its line: where the ball rolling at our end would
    cross it, else level with the ball; inside the posts."""
    bx, by = frame.ball
    vx, vy = frame.ball_velocity
    if (vx < -ROLLING_IN_V and -vx > ROLLING_IN_COS * math.hypot(vx, vy)
            and bx > KEEPER_X + ROLLING_IN_OUT):
        ky = by + vy * (KEEPER_X - bx) / vx
    else:
        ky = by
    margin = POST_MARGIN * robot.half
    return min(max(ky, POST_LOW + margin), POST_HIGH - margin)


def lies_in_area(frame: TeamFrame) -> bool:
    """Whether the ball lies in the goal area slower than ``CLEAR_V`` (``Roles`` counts the
    ticks for its ``stuck_s``: a ball the keeper pushes out slowly is still stuck until it is
    out; the referee's own stuck speed is 0.1 m/s)."""
    bx, by = frame.ball
    vx, vy = frame.ball_velocity
    return in_goal_area(bx, by, left=True) and vx * vx + vy * vy < CLEAR_V * CLEAR_V


def clears(pose, frame: TeamFrame, stuck: bool = False) -> bool:
    """Whether the keeper at ``pose`` clears the ball: slow, in its goal area, and ahead of
    it (x beyond its own); ``stuck`` (still there a while, ``Roles``'s ``stuck_s``: the
    referee's penalty comes at 5 s) also one beside it, farther out than the keeper along
    the line from the goal's centre through the ball (a ball beside the post, against the
    end wall, is cleared along it; one behind the keeper, toward its goal, is not)."""
    bx, by = frame.ball
    if not in_goal_area(bx, by, left=True) or math.hypot(*frame.ball_velocity) >= CLEAR_V:
        return False
    if bx > pose[0]:
        return True
    return stuck and bx * (bx - pose[0]) + (by - 0.5 * WIDTH) * (by - pose[1]) > 0.0


def clear(nav: Navigator, pose, frame: TeamFrame, others, velocities) -> tuple[float, float]:
    """The ball cleared out of the goal area, away from the goal (the Navigator's approach
    along the line from the goal's centre through the ball)."""
    bx, by = frame.ball
    cmd = nav.step(pose, frame.ball, others, velocities, frame.ball_velocity,
                   approach=math.atan2(by - 0.5 * WIDTH, bx))
    return cmd.left, cmd.right


def unstick(robot: DiffDrive, pose, frame: TeamFrame) -> tuple[float, float]:
    """A ball stuck in the goal area cleared at once. One level with the keeper along x
    (beside it, against the end wall by a post; ``clears`` takes only one farther out than
    the keeper from the goal's centre) is pushed along the line, away from the goal: the
    keeper squares up to face along the line first (out from the wall where its corners
    would catch, ``UNSTICK_SQUARE``, ``UNSTICK_OFF``), then drives at full speed. Any other
    is driven at at full speed (the way round it, by the walls, comes too late)."""
    bx, by = frame.ball
    x, y, theta = pose
    top = robot.max_speed
    if abs(bx - x) >= robot.half + BALL_RADIUS:
        return drive_at(pose, frame.ball, top, robot)
    if abs(math.cos(theta)) > UNSTICK_SQUARE:  # not along the line: square up
        if x < robot.reach + UNSTICK_OFF:
            return drive_at(pose, (robot.reach + 2.0 * UNSTICK_OFF, y), top, robot)
        error = wrap(0.5 * math.pi - theta)
        if abs(error) > 0.5 * math.pi:
            error = wrap(error - math.pi)
        return held(*wheels(0.0, TURN_GAIN * error, robot.track), top)
    sign = 1.0 if math.sin(theta) >= 0.0 else -1.0  # the face along +y or −y
    along = 1.0 if by > y else -1.0
    left, right = wheels(top * along * sign, TURN_GAIN * wrap(0.5 * math.pi * sign - theta),
                         robot.track)
    return held(left, right, top)


def on_line(pose, place) -> bool:
    """Whether the keeper stands on its line facing along it (``ON_LINE``)."""
    return abs(pose[0] - place[0]) < ON_LINE and abs(math.cos(pose[2])) < ALONG_LINE


def short_of_mates(robot: DiffDrive, k: int, pose, y: float, own) -> float:
    """``y`` on the keeper's line, or short of a teammate that stands on its way there (a
    slide along the line does not look, and drove into teammates); ``k`` the keeper."""
    gap = robot.half + robot.reach + MATE_GAP
    for j, p in enumerate(own):
        if j != k and abs(p[0] - pose[0]) < gap:
            if pose[1] <= p[1] < y + gap:
                y = min(y, p[1] - gap)
            elif y - gap < p[1] < pose[1]:
                y = max(y, p[1] + gap)
    return y


def keep_line(robot: DiffDrive, pose, y: float) -> tuple[float, float]:
    """On its line and facing along it: slide to ``y`` with either face, turning back to
    face along the line (a proportional control on both)."""
    sign = 1.0 if math.sin(pose[2]) >= 0.0 else -1.0  # the face along +y or −y
    v = max(-robot.max_speed, min(robot.max_speed, SLIDE_GAIN * (y - pose[1]))) * sign
    error = wrap(0.5 * math.pi * sign - pose[2])
    # Back onto the line: steer by the x offset while sliding.
    error += max(-LINE_STEER, min(LINE_STEER, LINE_GAIN * (pose[0] - KEEPER_X))) * (
        1.0 if v > 0.0 else -1.0) * sign
    left, right = wheels(v, TURN_GAIN * error, robot.track)
    return held(left, right, robot.max_speed)
