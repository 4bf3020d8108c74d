"""Looking ahead of a late camera: the frame a team acts on, brought forward to when its
commands will act.

The camera shows the field ``delay`` frames late, and a command sent now acts over the
next tick. A strategy that steers by the frame as shown steers where its robots were:
it turns too late, overshoots and runs into robots it thought clear. :class:`Lead`
brings a :class:`~pfnav.soccer.strategy.TeamFrame` ``ticks`` ahead (a Smith predictor):

- each own robot along the wheel speeds the team sent over the last ``ticks`` ticks (as
  the robot's limits let them act: ``limit``), a chord a tick at the heading half way
  through it, as the physics moves a robot; its velocity, that of the last;
- each opponent and the ball along its velocity as seen, for as long.

``ticks`` is the camera's delay plus one, the tick the command takes: 1 for a frame on
time (``pfnav[lead=N]``; its default, 0, plays the frame as it is). After a restart it
looks only as far back as the commands it has (the robots were carried there, not
driven). Plain floats, no objects per robot: it runs every tick.
"""

from __future__ import annotations

import math
from collections import deque

from pfnav.robot.drive import DiffDrive, limit
from pfnav.soccer.strategy import TeamFrame
from pfnav.units import wrap


class Lead:
    """A team's frame brought ``ticks`` ahead by the commands it sent (see the module);
    ``ticks`` 0 gives the frame as it is."""

    def __init__(self, robot: DiffDrive, rate_hz: float, ticks: int):
        self.robot = robot
        self.dt = 1.0 / rate_hz
        self.ticks = ticks
        self.reset()

    def reset(self) -> None:
        """A restart: no command sent since the robots were put down."""
        self.sent: deque[list[tuple[float, float]]] = deque(maxlen=max(1, self.ticks))
        self.wheels: list[tuple[float, float]] = [(0.0, 0.0)] * 3

    def ahead(self, frame: TeamFrame) -> TeamFrame:
        """The frame as it will be when this tick's commands act."""
        if not self.ticks or not self.sent:
            return frame
        dt, track = self.dt, self.robot.track
        own, speeds = [], []
        for k, (x, y, theta) in enumerate(frame.own):
            for commands in self.sent:  # the oldest first
                left, right = commands[k]
                v, omega = 0.5 * (left + right), (right - left) / track
                a = theta + 0.5 * omega * dt
                x += v * math.cos(a) * dt
                y += v * math.sin(a) * dt
                theta += omega * dt
            own.append((x, y, wrap(theta)))
            left, right = self.wheels[k]
            v = 0.5 * (left + right)
            speeds.append((v * math.cos(theta), v * math.sin(theta)))
        h = len(self.sent) * dt
        opponents = [(p[0] + u * h, p[1] + w * h, p[2])
                     for p, (u, w) in zip(frame.opponents, frame.opponent_velocities)]
        (bx, by), (u, w) = frame.ball, frame.ball_velocity
        return frame._replace(own=own, own_velocities=speeds, opponents=opponents,
                              ball=(bx + u * h, by + w * h))

    def sent_now(self, commands: list[tuple[float, float]]) -> None:
        """Note this tick's commands (as the robots' limits will let them act)."""
        if not self.ticks:
            return
        robot, dt = self.robot, self.dt
        self.wheels = [limit(left, right, last_left, last_right, robot, dt)
                       for (left, right), (last_left, last_right)
                       in zip(commands, self.wheels)]
        self.sent.append(self.wheels)
