"""The environments' world read and stepped lean: the match's physics (``soccer/physics``)
through Chipmunk's own calls (pymunk's C library, as pymunk's attributes call it), for the
steps a second a learner feels (issue 31).

- :func:`velocities`: each robot's velocity and turn rate, what ``Physics.velocities``
  gives, without a Python property and a ``Vec2d`` a value (Match-v0's observation).
- :class:`World`: Reach-v0's step without ``Game.tick``'s layers. The wanderers see the
  true field (no camera noise, no delay: the camera shows each tick's poses as they are),
  so their frames, the match's command check and counters are work whose result Reach-v0
  never reads. A step here does what ``Game.tick`` and ``Physics.step`` do to the bodies,
  the wanderers and the referee, the same operations in the same order, so the same bits:
  ``tests/envs/test_world.py`` steps a game both ways side by side and compares every
  pose, velocity, contact and call. The game's camera, its distances and slow-ball clock
  are left as they were (nothing of Reach-v0 reads them).
"""

from __future__ import annotations

import math

from pymunk._chipmunk import lib

from pfnav.robot.drive import limit
from pfnav.soccer.field import mirror_poses
from pfnav.units import wrap

_position = lib.cpBodyGetPosition
_angle = lib.cpBodyGetAngle
_velocity = lib.cpBodyGetVelocity
_turn = lib.cpBodyGetAngularVelocity
_set_velocity = lib.cpBodySetVelocity
_set_turn = lib.cpBodySetAngularVelocity
_space_step = lib.cpSpaceStep


def velocities(physics) -> list[tuple[float, float, float]]:
    """Each robot's (vx, vy, ω) (m/s, rad/s): ``Physics.velocities()``'s values."""
    out = []
    for body in physics.bodies:
        b = body._body
        v = _velocity(b)
        out.append((v.x, v.y, _turn(b)))
    return out


class World:
    """Reach-v0's game (``soccer.match.Game`` with two teams of ``Wander``) stepped by
    :meth:`step`: the wanderers' commands, the agent's wheels, the physics, the referee.
    After each step (and at construction) the game's ``poses``, ``ball`` and
    ``ball_velocity`` are the physics' state as ``Physics.state()`` gives it, and
    ``velocities`` each robot's (vx, vy, ω)."""

    def __init__(self, game):
        physics = self.physics = game.physics
        self.game = game
        self.teams = game.teams
        self._space = physics.space._space
        self._robots = [body._body for body in physics.bodies]
        self._controls = [body._body for body in physics.controls]
        self._ball = physics.ball._body
        self.robot = physics.robot
        self.dt = physics.dt
        self.substeps = physics.substeps
        self._h = physics.dt / physics.substeps
        self._slow = physics.rolling * self._h
        #: The wheels' last commands, as ``Physics.wheels`` (the physics' own array is not
        #: kept up to date: the game is stepped here only).
        self.wheels = [(float(left), float(right)) for left, right in physics.wheels]
        self.velocities: list[tuple[float, float, float]] = []
        self._angles: list[float] = []
        self.read()

    def read(self) -> None:
        """The bodies' state into the game (``Physics.state()``'s) and ``velocities``."""
        position, angle, velocity, turn = _position, _angle, _velocity, _turn
        poses, angles, speeds = [], [], []
        for b in self._robots:
            p, a, v = position(b), angle(b), velocity(b)
            angles.append(a)
            poses.append((p.x, p.y, wrap(a)))
            speeds.append((v.x, v.y, turn(b)))
        p, v = position(self._ball), velocity(self._ball)
        game = self.game
        game.poses, game.ball, game.ball_velocity = poses, (p.x, p.y), (v.x, v.y)
        self.velocities, self._angles = speeds, angles

    def step(self, agent: tuple[float, float]) -> str | None:
        """One tick with robot 0's wheels ``agent`` (m/s): ``Game.tick({0: agent})``'s
        bodies, wanderers and referee; the referee's call."""
        game = self.game
        poses = game.poses
        blue, yellow = self.teams
        # Game.tick: each team's commands in its own view (blue on the left, yellow's
        # turned half round), robot 0's replaced by the agent's.
        commands = (blue.commands(poses[:3], agent=True)
                    + yellow.commands(mirror_poses(poses[3:])))
        commands[0] = agent
        # Physics.step: the wheels held to the robot's limits, the control bodies along
        # the chord of each arc, the engine's substeps with the ball's rolling friction.
        robot, dt, track = self.robot, self.dt, self.robot.track
        wheels, angles = self.wheels, self._angles
        set_velocity, set_turn, cos, sin = _set_velocity, _set_turn, math.cos, math.sin
        for k, control in enumerate(self._controls):
            last, command = wheels[k], commands[k]
            left, right = limit(float(command[0]), float(command[1]), last[0], last[1],
                                robot, dt)
            wheels[k] = (left, right)
            v, omega = 0.5 * (left + right), (right - left) / track
            a = angles[k] + 0.5 * omega * dt
            set_velocity(control, (v * cos(a), v * sin(a)))
            set_turn(control, omega)
        space, ball, h, slow = self._space, self._ball, self._h, self._slow
        space_step, velocity, hypot = _space_step, _velocity, math.hypot
        for _ in range(self.substeps):
            space_step(space, h)
            bv = velocity(ball)
            bvx, bvy = bv.x, bv.y
            s = hypot(bvx, bvy)
            if s > 0.0:
                kept = (s - slow) / s
                set_velocity(ball, (bvx * kept, bvy * kept) if kept > 0.0 else (0.0, 0.0))
        self.physics.tick += 1
        game.commands = commands
        self.read()
        game.ticks += 1
        return game.referee.judge(game.ball, game.ball_velocity, game.poses)
