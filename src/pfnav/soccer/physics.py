"""The match's physics on pymunk (Chipmunk2D): the walls, the ball and six
differential-drive robots, stepped at the camera's rate in a few substeps.

A robot is driven through its wheel speeds, as a real one is: each tick the commands are
held to the top speed and the wheels' acceleration (``drive.limit``) and become the
velocity v = (v_R + v_L)/2 along the heading and the turn ω = (v_R − v_L)/W of a
kinematic *control* body, to which the robot is tied by a pivot joint and a gear joint
with no bias and a bounded force and torque (pymunk's top-down friction, as in its tank
example). The wheels' grip is that bound: a robot follows its commands in free space, is
held back when it pushes another, and is not driven sideways. Contacts, friction and
restitution are the engine's, so that no robot passes through a wall or another robot.

Restitution (the engine multiplies the two shapes'): ball 1.0, robot 0.5, wall 0.6, so a
ball comes off a robot at 0.5 and off a wall at 0.6, a robot off a robot at 0.25 (a golf
ball off hard plastic and wood; assumptions, as the robot's 0.2 kg is). The ball does not
spin (infinite moment): it rolls, slowed by ``rolling``.

Units are SI (metres, kilograms, seconds); the engine's tolerances are set for metres
(``collision_slop`` 0.5 mm, not the pixel-sized default of 0.1).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pymunk
from pymunk._chipmunk import lib as _chipmunk

from pfnav.robot.drive import DiffDrive
from pfnav.soccer.field import BALL_RADIUS, outline
from pfnav.units import wrap

#: Collision types.
WALL, BALL, ROBOT = 1, 2, 3
#: The walls' thickness (m): thick segments laid outside the field's outline, so that a
#: fast ball cannot pass through in one substep.
WALL_RADIUS = 0.02
#: A golf ball (kg); a VSSS robot with its batteries (kg, an assumption: 0.15–0.25 kg).
BALL_MASS = 0.046
ROBOT_MASS = 0.2
#: Two robots that touch again within this time of parting (s) touch once: in a scrum
#: contacts flicker from substep to substep.
DEBOUNCE_S = 0.25
#: The engine's allowed overlap (m).
SLOP = 0.0005
#: The engine's solver iterations a step.
ITERATIONS = 10
#: The share of an overlap left after a second (the engine's ``collision_bias``): overlaps
#: are pushed out fast, half of one left after 1/60 s (the default, 90 % of it left after a
#: 60th of a second, is soft for bodies that close at 2.4 m/s).
BIAS = 0.5 ** 60
#: The shapes' restitution (the engine multiplies the two in a contact) and friction: a
#: golf ball (1.0, 0.1), a robot (0.5, 0.4) and a wall (0.6, 0.2), as the module says.
BALL_ELASTICITY, BALL_FRICTION = 1.0, 0.1
ROBOT_ELASTICITY, ROBOT_FRICTION = 0.5, 0.4
WALL_ELASTICITY, WALL_FRICTION = 0.6, 0.2
#: Two robots that close on each other within this of the same speed (m/s, along the
#: contact's normal, at the point of contact) are both at fault.
BOTH_AT_FAULT = 0.05
#: A contact away from the ball begins with both robots' centres farther than this from the
#: ball's centre (m, centre to centre; issue 30 item 7: "touches caused away from the ball
#: (both robots more than 0.15 m from it)"). Measured at the contact's start only.
AWAY_FROM_BALL_M = 0.15
#: The deepest overlap of two bodies the engine lets stand for a moment (m): two robots
#: closing at twice the top speed move 10 mm in a 240 Hz substep before the contact is
#: found, and it is pushed out over the next few. A match of chasers, the roughest play,
#: reaches 3.1 mm (tests/soccer/test_physics.py).
TOLERANCE = 0.006

# Chipmunk's functions that pymunk's properties and ``Space.step`` call (``Physics.step``).
_STEP = _chipmunk.cpSpaceStep
_ANGLE = _chipmunk.cpBodyGetAngle
_POSITION = _chipmunk.cpBodyGetPosition
_VELOCITY = _chipmunk.cpBodyGetVelocity
_SET_VELOCITY = _chipmunk.cpBodySetVelocity
_SET_TURN = _chipmunk.cpBodySetAngularVelocity
_TURN = _chipmunk.cpBodyGetAngularVelocity


class Physics:
    """The walls, the ball and the robots (blue 0–2, then yellow 3–5) in a pymunk space.

    ``rolling`` is the ball's rolling friction as a deceleration (m/s², an assumption for
    a golf ball on the league's carpet); ``substeps`` engine steps make one tick.
    """

    def __init__(self, robot: DiffDrive | None = None, rate_hz: float = 60.0,
                 substeps: int = 4, rolling: float = 0.3, robots: int = 6,
                 first: Sequence[int] = ()):
        self.robot = DiffDrive() if robot is None else robot
        self.dt = 1.0 / rate_hz
        self.substeps = substeps
        self.rolling = rolling
        space = pymunk.Space()
        space.iterations = ITERATIONS
        space.collision_slop = SLOP
        space.collision_bias = BIAS
        self.space = space
        self._add_walls()
        self.ball = self._add_ball()
        self.bodies: list[pymunk.Body] = []
        self.controls: list[pymunk.Body] = []
        self.shapes: dict[pymunk.Shape, int] = {}
        self._add_robots(robots, first)
        self._wheels = [0.0] * (2 * robots)  # the wheels now, left and right a robot
        # What a tick reads and sets, as Chipmunk's pointers (``step``): each robot's body
        # and control body, the ball, the space; the limits of ``drive.limit``.
        self._pointers = [(b._body, c._body) for b, c in zip(self.bodies, self.controls)]
        self._ball = self.ball._body
        self._space = space._space
        self._top = self.robot.max_speed
        self._change = self.robot.max_accel * self.dt
        #: Robot–robot touches as they begin (tick, a, b, at fault: a, b or −1 for both,
        #: away from the ball: both centres farther than AWAY_FROM_BALL_M from the ball's
        #: as it began); a pair that touches again within DEBOUNCE_S of parting counts once.
        self.contacts: list[tuple[int, int, int, int, bool]] = []
        self.tick = 0
        self._apart: dict[tuple[int, int], int] = {}
        self.debounce = max(1, int(round(DEBOUNCE_S * rate_hz)))
        space.on_collision(ROBOT, ROBOT, begin=self._contact, separate=self._separate)

    def _add_walls(self) -> None:
        """The walls: a thick segment laid outside each edge of the field's outline."""
        space = self.space
        pts = outline()
        n = len(pts)
        for k in range(n):
            (x1, y1), (x2, y2) = pts[k], pts[(k + 1) % n]
            # The outline runs anticlockwise: the outside is on the right of each edge.
            length = math.hypot(x2 - x1, y2 - y1)
            ox, oy = (y2 - y1) / length * WALL_RADIUS, -(x2 - x1) / length * WALL_RADIUS
            seg = pymunk.Segment(space.static_body, (x1 + ox, y1 + oy), (x2 + ox, y2 + oy),
                                 WALL_RADIUS)
            seg.elasticity, seg.friction, seg.collision_type = (WALL_ELASTICITY,
                                                                WALL_FRICTION, WALL)
            space.add(seg)

    def _add_ball(self) -> pymunk.Body:
        """The ball: it does not spin (an infinite moment), it rolls."""
        ball = pymunk.Body(BALL_MASS, math.inf)
        circle = pymunk.Circle(ball, BALL_RADIUS)
        circle.elasticity, circle.friction, circle.collision_type = (BALL_ELASTICITY,
                                                                     BALL_FRICTION, BALL)
        self.space.add(ball, circle)
        return ball

    def _add_robots(self, robots: int, first: Sequence[int]) -> None:
        """The robots, each a box tied to its kinematic control body by a pivot and a gear
        joint whose bounded force and torque are the wheels' grip."""
        side = self.robot.size
        mass = ROBOT_MASS
        moment = pymunk.moment_for_box(mass, (side, side))
        force = 2.0 * mass * self.robot.max_accel
        torque = moment * 2.0 * (2.0 * self.robot.max_accel / self.robot.track)
        # The engine solves contacts in the order bodies were added, which can favour the
        # first in a pushing match: ``first`` are added first (the match adds the team on
        # the left first, so that the order goes with the end, which the benchmark swaps).
        order = list(first) + [k for k in range(robots) if k not in first]
        made = {}
        for k in order:
            body = pymunk.Body(mass, moment)
            box = pymunk.Poly.create_box(body, (side, side))
            box.elasticity, box.friction, box.collision_type = (ROBOT_ELASTICITY,
                                                                ROBOT_FRICTION, ROBOT)
            control = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
            pivot = pymunk.PivotJoint(control, body, (0.0, 0.0), (0.0, 0.0))
            pivot.max_bias, pivot.max_force = 0.0, force
            gear = pymunk.GearJoint(control, body, 0.0, 1.0)
            gear.error_bias, gear.max_bias, gear.max_force = 0.0, 0.0, torque
            self.space.add(body, box, control, pivot, gear)
            made[k] = (body, control)
            self.shapes[box] = k
        for k in range(robots):
            self.bodies.append(made[k][0])
            self.controls.append(made[k][1])

    def _contact(self, arbiter: pymunk.Arbiter, space, data) -> None:
        """Count a robot–robot contact as it begins, and who drove into whom: the robot
        whose surface closed on the other the faster along the contact normal, at the
        point of contact (both, within ``BOTH_AT_FAULT``), and whether it began away from
        the ball (both robots' centres farther than ``AWAY_FROM_BALL_M`` from the ball's
        centre). Only read: nothing here changes a body."""
        sa, sb = arbiter.shapes
        a, b = self.shapes[sa], self.shapes[sb]
        parted = self._apart.get((min(a, b), max(a, b)))
        if parted is not None and self.tick - parted < self.debounce:
            return  # the same touch: apart for a moment in a scrum
        body_a, body_b = sa.body, sb.body
        assert body_a is not None and body_b is not None
        nx, ny = arbiter.normal
        points = arbiter.contact_point_set.points
        if points:  # the surfaces' velocities where they touch: a spinning robot hits too
            at = points[0].point_a
            va = body_a.velocity_at_world_point(at)
            vb = body_b.velocity_at_world_point(at)
        else:
            va, vb = body_a.velocity, body_b.velocity
        close_a = va.x * nx + va.y * ny
        close_b = -(vb.x * nx + vb.y * ny)
        fault = -1 if abs(close_a - close_b) < BOTH_AT_FAULT else (
            a if close_a > close_b else b)
        bx, by = self.ball.position
        (ax, ay), (cx, cy) = body_a.position, body_b.position
        away = (math.hypot(ax - bx, ay - by) > AWAY_FROM_BALL_M
                and math.hypot(cx - bx, cy - by) > AWAY_FROM_BALL_M)
        self.contacts.append((self.tick, a, b, fault, away))

    def _separate(self, arbiter: pymunk.Arbiter, space, data) -> None:
        """Note when two robots part, so that a touch again at once is the same one."""
        sa, sb = arbiter.shapes
        a, b = self.shapes.get(sa), self.shapes.get(sb)
        if a is not None and b is not None:
            self._apart[(min(a, b), max(a, b))] = self.tick

    def place(self, poses, ball: Sequence[float],
              ball_velocity: Sequence[float] = (0.0, 0.0)) -> None:
        """Put the robots and the ball down, at rest (the ball rolling at
        ``ball_velocity``)."""
        for k, body in enumerate(self.bodies):
            x, y, theta = (float(v) for v in poses[k])
            body.position = (x, y)
            body.angle = theta
            body.velocity = (0.0, 0.0)
            body.angular_velocity = 0.0
            control = self.controls[k]
            control.position, control.angle = (x, y), theta
            control.velocity, control.angular_velocity = (0.0, 0.0), 0.0
        self.ball.position = (float(ball[0]), float(ball[1]))
        self.ball.velocity = (float(ball_velocity[0]), float(ball_velocity[1]))
        self._wheels[:] = [0.0] * len(self._wheels)
        self._apart.clear()  # carried, not driven: the next touch is a new one
        for body in self.bodies + [self.ball]:
            self.space.reindex_shapes_for_body(body)

    def step(self, commands) -> None:
        """One tick: the wheel commands (robots × 2, left and right, m/s) held to the
        robot's limits (``drive.limit``'s arithmetic, inline), then ``substeps`` steps of
        the engine.

        The bodies are read and set, and the engine stepped, through Chipmunk's own
        functions (``pymunk._chipmunk.lib``, what pymunk's properties and ``Space.step``
        call, without their Python layers: the same calls on the same numbers, so the same
        bits). ``Space.step``'s own work around the call is for bodies and shapes added or
        removed while it runs and post-step callbacks, which this space never has: its
        callbacks (``_contact``, ``_separate``) only read."""
        dt = self.dt
        top, change, track = self._top, self._change, self.robot.track
        wheels = self._wheels
        get_angle, set_velocity, set_turn = _ANGLE, _SET_VELOCITY, _SET_TURN
        cos, sin = math.cos, math.sin
        for k, (body, control) in enumerate(self._pointers):
            left, right = float(commands[k][0]), float(commands[k][1])
            most, other = abs(left), abs(right)  # drive.held
            if other > most:
                most = other
            if most > top:
                scale = top / most
                left, right = left * scale, right * scale
            last_left, last_right = wheels[2 * k], wheels[2 * k + 1]
            dl = left - last_left
            dr = right - last_right
            biggest, other = abs(dl), abs(dr)
            if other > biggest:
                biggest = other
            if biggest > change:
                scale = change / biggest
                left = last_left + dl * scale
                right = last_right + dr * scale
            wheels[2 * k], wheels[2 * k + 1] = left, right
            v, omega = 0.5 * (left + right), (right - left) / track
            # The control body moves along the chord of the robot's arc over the tick (the
            # heading θ + ω dt / 2): set once a tick, not once a substep, for speed.
            a = get_angle(body) + 0.5 * omega * dt
            set_velocity(control, (v * cos(a), v * sin(a)))
            set_turn(control, omega)
        h = dt / self.substeps
        ball = self._ball
        slow = self.rolling * h
        space = self._space
        step, get_velocity, hypot = _STEP, _VELOCITY, math.hypot
        for _ in range(self.substeps):
            step(space, h)
            bv = get_velocity(ball)
            bvx, bvy = bv.x, bv.y
            s = hypot(bvx, bvy)
            if s > 0.0:
                kept = (s - slow) / s
                set_velocity(ball, (bvx * kept, bvy * kept) if kept > 0.0 else (0.0, 0.0))
        self.tick += 1

    def state(self) -> tuple[list[tuple[float, float, float]], tuple[float, float],
                             tuple[float, float]]:
        """The robots' poses [(x, y, θ), ...] (θ in (−π, π]),
        the ball's position and its velocity, as plain floats."""
        get_position, get_angle = _POSITION, _ANGLE
        poses = []
        for body, _ in self._pointers:
            p = get_position(body)
            poses.append((p.x, p.y, wrap(get_angle(body))))
        ball = self._ball
        p, v = _POSITION(ball), _VELOCITY(ball)
        return poses, (p.x, p.y), (v.x, v.y)

    @property
    def wheels(self) -> np.ndarray:
        """The wheel speeds now (robots × 2, left and right, m/s), as held to the limits."""
        return np.array(self._wheels).reshape(-1, 2)

    def velocities(self) -> list[tuple[float, float, float]]:
        """Each robot's velocity (vx, vy, m/s) and turn rate (ω, rad/s), read through
        Chipmunk's own functions as :meth:`state` reads the poses."""
        out = []
        get_velocity, get_turn = _VELOCITY, _TURN
        for body, _ in self._pointers:
            v = get_velocity(body)
            out.append((v.x, v.y, get_turn(body)))
        return out

    def overlap(self) -> float:
        """The deepest overlap now between a robot and a wall or another robot (m; 0 where
        none): what the engine's contact tolerance must bound."""
        deepest = 0.0
        for box in self.shapes:
            for hit in self.space.shape_query(box):
                if hit.shape.collision_type in (WALL, ROBOT):
                    for point in hit.contact_point_set.points:
                        deepest = max(deepest, -point.distance)
        return deepest
