"""A fake FIRASim for tests and benchmarks: pfnav's own match, speaking the protocol.

Each tick it sends an ``Environment`` (the frame the camera shows, in FIRASim's frame:
centre origin; blue defends −x) to the vision address, waits up to ``wait_s`` for a
``Packet`` on its commands address, drives the remote team's robots by the latest one
(rad/s → m/s over ``wheel_radius``, FIRASim's 0.02 m by default; the last commands held
where none came) and plays the other team by its strategy in-process. It runs in lockstep
with its client, not against the clock, so that a match through the sockets is the match
in-process. Unicast 127.0.0.1 by default. With ``realtime`` it paces its frames at the
simulator's rate against the wall clock, as FIRASim does (real teams take their time step
from the clock): frame k goes at k / rate s from the start, on absolute deadlines, so a
slow frame is caught up and a long run does not drift; the wait for a frame's commands
then ends at the next frame's deadline at the latest.

While the league's referee (``vss.fakeref``) holds play, STOP or HALT, :meth:`hold` sends
frames with the match's clock standing: the remote team's robots move by its commands
(the league's simulator does not stop a team; a team stops its own robots on STOP and
HALT), the in-process team's stand still, and while halted the ball is held where it is
(VSSReferee's). ``step`` counts the held frames too (FIRASim's simulated time runs on
while the referee's clock stands).

Its frames are FIRASim's (2021 generation): ``step`` the simulated time in milliseconds,
the ball's centre at its height (z = its radius, 0.0215 m: a team that reads frames
through protobuf's JSON conversion, which drops fields at their defaults, still finds the
ball at the centre mark), the robots' and the ball's velocities those the camera tells.

A wheel command that is not finite or is beyond ``MAX_COMMAND`` (1,000 rad/s, 20 m/s on
FIRASim's wheel: league teams send up to about 190 rad/s, FIRASim's motors' target
speed) is refused: that robot is held at (0, 0) and ``refused`` counts it, so nothing a
sender puts on the wire brings NaN into the physics. Commands within the bound are held to
the robot's limits by the physics (1.2 m/s), as any. The remote team is named ``remote``
in the result (its config's strategy is not played).
"""

from __future__ import annotations

import dataclasses
import math
import select
import socket
import time
from typing import Any

from google.protobuf.message import DecodeError

from pfnav.errors import PfnavError
from pfnav.soccer.field import CENTRE, GOAL_DEPTH, GOAL_WIDTH, LENGTH, WIDTH
from pfnav.soccer.match import Game, MatchConfig, MatchResult
from pfnav.units import wrap
from pfnav.vss import messages as m
from pfnav.vss.client import MAX_PACKET, listen
from pfnav.vss.frames import BALL_RADIUS, FIRASIM_WHEEL_RADIUS, from_field, step_ms, to_m_s
from pfnav.vss.frames import wheel_radius as _radius

#: The largest wheel command taken (rad/s); anything beyond, or not finite, is refused.
MAX_COMMAND = 1000.0
#: At most this many command packets are read a frame: a flood from the team cannot hold a
#: frame back without end (the rest wait for the next frame).
PACKETS_A_FRAME = 64


class FakeSimulator:
    """pfnav's match as a FIRASim: ``remote`` (blue or yellow) is played by a client over
    the sockets; the config's strategy for that team is not used. ``wheel_radius`` (m, or
    ``firasim`` / ``rsoccer``) is its robots' wheels', which the remote team's rad/s turn
    into m/s over."""

    def __init__(self, config: MatchConfig, remote: str = "blue",
                 vision: tuple[str, int] = ("127.0.0.1", 10002),
                 commands: tuple[str, int] = ("127.0.0.1", 20011), wait_s: float = 0.5,
                 wheel_radius: float | str = FIRASIM_WHEEL_RADIUS, realtime: bool = False):
        if remote not in ("blue", "yellow"):
            raise PfnavError(f"--remote: expected 'blue' or 'yellow' (got '{remote}')")
        self.wheel_radius = _radius(wheel_radius)
        self.game = Game(config)
        self.remote = remote
        self.robots = range(0, 3) if remote == "blue" else range(3, 6)
        self.vision, self.commands = vision, commands
        self.wait_s = wait_s
        self.held = {k: (0.0, 0.0) for k in self.robots}
        self.stats = {"frames": 0, "packets": 0, "dropped": 0, "waits": 0, "refused": 0,
                      "held": 0}
        self.realtime = realtime
        self.period = 1.0 / config.rate_hz
        self._start = 0.0  # time.monotonic() at frame 0 (realtime)
        self.done = False
        self._in = listen(commands, "--commands")
        self._out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.referee: Any = None  # a vss.fakeref.FakeReferee where it plays the league's referee

    @property
    def turned(self) -> bool:
        """Whether FIRASim's frame is pfnav's field turned half round: while yellow defends
        the field's x = 0 (from the start with ``blue_left`` false, or after half time),
        since FIRASim's blue defends −x in every half (VSSReferee does not change ends)."""
        return self.game.left_team == 1

    def to_firasim(self, x: float, y: float, theta: float = 0.0) -> tuple[float, float, float]:
        """A pose in pfnav's field frame in FIRASim's (centre origin, blue defending −x)."""
        fx, fy, ft = from_field(x, y, theta)
        return (-fx, -fy, wrap(ft + math.pi)) if self.turned else (fx, fy, ft)

    def from_firasim(self, x: float, y: float, theta: float = 0.0) -> tuple[float, float, float]:
        """A pose in FIRASim's frame in pfnav's field frame."""
        if self.turned:
            x, y, theta = -x, -y, wrap(theta + math.pi)
        return x + CENTRE[0], y + CENTRE[1], theta

    def environment(self) -> bytes:
        """This frame's vision packet."""
        game = self.game
        poses, ball, speeds, ball_v = game.view()
        sign = -1.0 if self.turned else 1.0
        ticks = game.ticks + self.stats["held"]  # the simulator's: held frames too
        env = m.Environment(step=step_ms(ticks, game.config.rate_hz),
                            goals_blue=game.score[0], goals_yellow=game.score[1])
        env.field.length, env.field.width = LENGTH, WIDTH
        env.field.goal_width, env.field.goal_depth = GOAL_WIDTH, GOAL_DEPTH
        bx, by, _ = self.to_firasim(ball[0], ball[1])
        env.frame.ball.x, env.frame.ball.y, env.frame.ball.z = bx, by, BALL_RADIUS
        env.frame.ball.vx, env.frame.ball.vy = sign * ball_v[0], sign * ball_v[1]
        for k, (pose, v) in enumerate(zip(poses, speeds)):
            x, y, th = self.to_firasim(*pose)
            team = env.frame.robots_blue if k < 3 else env.frame.robots_yellow
            team.add(robot_id=k % 3, x=x, y=y, orientation=th, vx=sign * v[0],
                     vy=sign * v[1])
        return env.SerializeToString()

    def _take(self, data: bytes) -> bool:
        """A command packet for the remote team: hold its wheels; False if not one."""
        try:
            packet = m.Packet.FromString(data)
        except (DecodeError, ValueError, RuntimeError):
            return False
        yellow = self.remote == "yellow"
        taken = False
        for c in packet.cmd.robot_commands:
            if c.yellowteam == yellow and c.id < 3:
                k = c.id + (3 if yellow else 0)
                left, right = c.wheel_left, c.wheel_right
                # Written so that NaN fails the comparisons: refused, as ±inf and 1e300.
                if -MAX_COMMAND <= left <= MAX_COMMAND and -MAX_COMMAND <= right <= MAX_COMMAND:
                    self.held[k] = (to_m_s(left, self.wheel_radius),
                                    to_m_s(right, self.wheel_radius))
                else:
                    self.held[k] = (0.0, 0.0)
                    self.stats["refused"] += 1
                taken = True
        return taken

    def _exchange(self) -> None:
        """One frame out (at its deadline, with ``realtime``) and the remote team's commands
        in: the first packet within ``wait_s`` (or before the next frame's deadline) and
        any already behind it; the last commands held where none came."""
        if self.realtime:
            early = self._start + self.stats["frames"] * self.period - time.monotonic()
            if early > 0.0:
                time.sleep(early)
        self._out.sendto(self.environment(), self.vision)
        self.stats["frames"] += 1
        deadline = time.monotonic() + self.wait_s
        if self.realtime:  # the next frame's deadline
            deadline = min(deadline, self._start + self.stats["frames"] * self.period)
        got = False
        for _ in range(PACKETS_A_FRAME):
            left = deadline - time.monotonic() if not got else 0.0
            ready, _, _ = select.select([self._in], [], [], max(0.0, left))
            if not ready:
                break
            data = self._in.recv(MAX_PACKET)
            if self._take(data):
                self.stats["packets"] += 1
                got = True
            else:
                self.stats["dropped"] += 1
        if not got:
            self.stats["waits"] += 1

    def hold(self, frames: int, halted: bool = False) -> None:
        """``frames`` frames while the referee holds play (STOP; HALT with ``halted``):
        the match's clock stands, the remote team drives by its commands, the in-process
        team stands still, a halted game's ball stays where it is."""
        game = self.game
        ball = game.ball if halted else None
        for _ in range(frames):
            self._exchange()
            commands = [(0.0, 0.0)] * 6
            for k in self.robots:
                commands[k] = self.held[k]
            game.hold(commands, ball)
            self.stats["held"] += 1

    def play(self, record: bool = False) -> MatchResult:
        """The whole match, in lockstep with the client (paced by the clock with
        ``realtime``)."""
        game = self.game
        ticks: list[tuple] = []
        started = time.perf_counter()
        self._start = time.monotonic()
        try:
            if self.referee is not None:
                self.referee.start()
            for _ in range(game.config.ticks):
                self._exchange()
                call = game.tick(dict(self.held))
                if record:
                    ticks.append((game.ticks * game.dt, game.poses, game.ball,
                                  game.commands, tuple(game.score)))
                game.settle(call)
                if self.referee is not None:
                    self.referee.settled(call)
            if self.referee is not None:
                self.referee.end()
        finally:
            self.done = True
        result = game.result(time.perf_counter() - started, ticks)
        if self.remote == "blue":
            result.config = dataclasses.replace(result.config, blue="remote")
        else:
            result.config = dataclasses.replace(result.config, yellow="remote")
        return result

    def close(self) -> None:
        """Close the sockets."""
        self._in.close()
        self._out.close()
        if self.referee is not None:
            self.referee.close()
