"""The Navigator's heading control with two faces and its speed, once a frame.

* **Two faces** (:meth:`Steering.face`). The heading error e to the direction to go; past
  90° by ``FACE_HYSTERESIS`` the robot drives backwards instead of turning round, as VSS
  teams do, and turns back to its front the same way, so that the face does not flicker
  about 90°.
* **Speed** (:meth:`Steering.speed`). The cruising speed × cos e; out of a robot's way
  at that speed; else slower near the ball (able to stop on it at half the wheels'
  acceleration, v ≤ √(a (d − half)), with ``BALL_CREEP``), on an escape path (it passes
  close to the robots it goes round: at a walk), on an approach's spirals (no faster than
  the turn their curvature asks can follow, ω = v / de within the wheels' reach, within
  ``SPIRAL_NEAR`` radii of the ball), and among the robots (able to stop short of the
  nearest, two bodies' reach apart, v ≤ √(a (r − 2 reach)), with ``CROWD_CREEP``).
"""

from __future__ import annotations

import math

from pfnav.units import wrap

#: The two faces' hysteresis (rad, 20°): the robot turns to its other face only once the
#: heading error passes 90° by this much.
FACE_HYSTERESIS = 0.35
#: The heading error (rad) past which the other face is taken.
FACE_TURN = 0.5 * math.pi + FACE_HYSTERESIS
#: Near the ball the speed is at most √(a (d − half)) plus this fraction of the top
#: speed, so that it still creeps onto the ball.
BALL_CREEP = 0.1
#: Among the robots (closer than d0 beyond contact) it is at least this fraction of the
#: top speed, so that it still turns.
CROWD_CREEP = 0.15
#: On an approach, the spirals' turn is followed within this many spiral radii de of the
#: ball (the speed there at most ``approach_speed``, more further out).
SPIRAL_NEAR = 3.0


class Steering:
    """The face a robot drives with (``forward``) and the speed it drives at, for a
    DiffDrive ``robot``: ``cruise`` (m/s), ``escape_speed`` and ``approach_speed``
    (fractions of the top speed), the spirals' ``spiral_radius`` (m), the field's ``d0``
    (m) and the braking deceleration ``brake`` (m/s²). Its settings are the Navigator's,
    checked there."""

    def __init__(self, robot, *, cruise: float, escape_speed: float, approach_speed: float,
                 spiral_radius: float, d0: float, brake: float):
        self.robot, self.cruise, self.d0, self.brake = robot, cruise, d0, brake
        # The products a tick would take, once (the same floats).
        self._half, self._accel, self._contact = robot.half, robot.max_accel, 2.0 * robot.reach
        self._ball_creep = BALL_CREEP * robot.max_speed
        self._crowd_creep = CROWD_CREEP * robot.max_speed
        self._walk = escape_speed * robot.max_speed
        self._approach = approach_speed * robot.max_speed
        self._spiral = SPIRAL_NEAR * spiral_radius
        self.forward = True

    def reset(self) -> None:
        """The front face: a new run."""
        self.forward = True

    def face(self, error: float) -> float:
        """The heading error (rad) of the face to drive with, given the front's; the face
        turned past ``FACE_TURN``."""
        back_error = wrap(error - math.pi)
        if self.forward:
            if abs(error) > FACE_TURN:
                self.forward = False
        elif abs(back_error) > FACE_TURN:
            self.forward = True
        return error if self.forward else back_error

    def speed(self, x, y, bx, by, e, nearest, following, approaching, dodging) -> float:
        """The speed (m/s, ≥ 0) at (x, y) with the ball at (bx, by), heading error ``e``,
        the nearest robot at ``nearest`` (m); on an escape path, an approach or a dodge."""
        # Each min and max of two written out, with the choices they make (max(a, b) is a
        # unless b > a; min(a, b) a unless b < a): this runs for every Navigator step.
        c = math.cos(e)
        speed = self.cruise * (c if c > 0.0 else 0.0)
        if dodging:
            return speed
        accel, sqrt = self._accel, math.sqrt
        to_goal = math.hypot(bx - x, by - y)
        gap = to_goal - self._half
        cap = sqrt(accel * (0.0 if 0.0 > gap else gap)) + self._ball_creep
        if cap < speed:
            speed = cap
        if following:
            if self._walk < speed:
                speed = self._walk
        elif approaching:
            near = to_goal - self._spiral
            cap = self._approach + sqrt(accel * (near if near > 0.0 else 0.0))
            if cap < speed:
                speed = cap
        room = nearest - self._contact
        if room < self.d0:
            cap = sqrt(self.brake * (0.0 if 0.0 > room else room))
            if not cap > self._crowd_creep:  # max(creep, cap): creep unless cap > creep
                cap = self._crowd_creep
            if cap < speed:
                speed = cap
        return speed
