"""A client of FIRASim's wire protocol: vision in, a strategy, wheel commands out.

Each ``Environment`` packet received on the vision address becomes the team's
``TeamFrame`` (``frames.py``); the strategy's wheel speeds go back as one ``Packet`` of
three ``Command`` s (rad/s) to the commands address. What the wire may bring is survived:
a packet that does not parse, holds a number that is not finite or comes late (a step at
or before the last one) is dropped and counted, the last good frame kept; a robot missing
from a frame stays where it was last seen; when vision is silent for ``silence_s`` the
robots are sent a stop. A jump of a robot or the ball by more than 0.1 m in one frame is a
restart (a kick-off, a free ball): the strategy is reset.

Addresses are unicast only: a multicast or broadcast address is refused (pfnav never sends
to one, and does not join a group to listen).
"""

from __future__ import annotations

import ipaddress
import math
import select
import socket
import time

from google.protobuf.message import DecodeError

from pfnav.errors import PfnavError
from pfnav.soccer.strategy import TeamFrame
from pfnav.soccer.teams import make
from pfnav.vss import messages as m
from pfnav.vss.frames import to_rad_s, to_view, velocity_to_view

#: FIRASim's defaults: vision (sent to a multicast group by FIRASim; pfnav listens on
#: unicast, so point FIRASim's vision at 127.0.0.1) and commands.
VISION = ("127.0.0.1", 10002)
COMMANDS = ("127.0.0.1", 20011)
JUMP = 0.1
MAX_PACKET = 65536


def address(text: str, option: str) -> tuple[str, int]:
    """``HOST:PORT`` as (host, port): an IPv4 unicast address or ``localhost``, a port
    1–65535; a PfnavError naming ``option`` else."""
    host, sep, port = str(text).rpartition(":")
    if not sep or not host:
        raise PfnavError(f"{option}: expected HOST:PORT (got '{text}')")
    if host == "localhost":
        host = "127.0.0.1"
    try:
        ip = ipaddress.IPv4Address(host)
    except ValueError:
        raise PfnavError(f"{option}: expected an IPv4 address (got '{host}')") from None
    if ip.is_multicast or ip == ipaddress.IPv4Address("255.255.255.255") or ip.is_unspecified:
        raise PfnavError(f"{option}: {host} is not a unicast address; pfnav talks to unicast "
                         "addresses only (point FIRASim's vision at 127.0.0.1)")
    if not port.isdigit() or not 1 <= int(port) <= 65535:
        raise PfnavError(f"{option}: expected a port from 1 to 65535 (got '{port}')")
    return host, int(port)


def listen(where: tuple[str, int], option: str) -> socket.socket:
    """A UDP socket bound to ``where``; a PfnavError naming ``option`` if it cannot be."""
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind(where)
    except OSError as exc:
        sock.close()
        raise PfnavError(f"{option}: cannot listen on {where[0]}:{where[1]} "
                         f"({exc.strerror or exc})") from None
    return sock


def _finite(*values: float) -> bool:
    return all(math.isfinite(v) for v in values)


class VssClient:
    """One team on FIRASim's protocol: ``team`` blue or yellow, ``strategy`` by name or
    ``module:Class``."""

    def __init__(self, team: str = "blue", strategy: str = "pfnav",
                 vision: tuple[str, int] = VISION, commands: tuple[str, int] = COMMANDS,
                 rate_hz: float = 60.0, silence_s: float = 0.5):
        if team not in ("blue", "yellow"):
            raise PfnavError(f"--team: expected 'blue' or 'yellow' (got '{team}')")
        self.team = team
        self.yellow = team == "yellow"
        self.strategy = make(strategy, rate_hz, option="--strategy")
        self.vision, self.target = vision, commands
        self.rate_hz = rate_hz
        self.silence_s = silence_s
        self.own: list | None = None  # the last good frame, in the team's view
        self.step = -1
        self.stats = {"received": 0, "dropped": 0, "sent": 0, "stops": 0, "restarts": 0}
        self.latency: list[float] = []
        self._in: socket.socket | None = None
        self._out: socket.socket | None = None

    # -- the pure part: bytes in, bytes out --------------------------------------------

    def frame(self, data: bytes) -> TeamFrame | None:
        """The team's frame from a vision packet, or None where it is to be dropped."""
        try:
            env = m.Environment.FromString(data)
        except (DecodeError, ValueError, RuntimeError):
            return None
        if self.step >= 0 and env.step <= self.step:
            return None  # late or repeated
        f = env.frame
        if not f.HasField("ball") and self.own is None:
            return None
        ball = f.ball
        if not _finite(ball.x, ball.y, ball.vx, ball.vy):
            return None
        mine, theirs = (f.robots_yellow, f.robots_blue) if self.yellow else \
            (f.robots_blue, f.robots_yellow)
        last = self.own
        poses, speeds = [], []
        for robots, offset in ((mine, 0), (theirs, 3)):
            by_id = {r.robot_id: r for r in robots}
            for k in range(3):
                r = by_id.get(k)
                if r is not None and not _finite(r.x, r.y, r.orientation, r.vx, r.vy):
                    return None
                if r is None:
                    if last is None:
                        return None  # a robot never seen: nothing to keep
                    poses.append(last[0][offset + k])
                    speeds.append((0.0, 0.0))
                    continue
                poses.append(to_view(r.x, r.y, r.orientation, self.yellow))
                speeds.append(velocity_to_view(r.vx, r.vy, self.yellow))
        bx, by, _ = to_view(ball.x, ball.y, 0.0, self.yellow)
        bv = velocity_to_view(ball.vx, ball.vy, self.yellow)
        if last is not None and any(
                math.hypot(p[0] - q[0], p[1] - q[1]) > JUMP
                for p, q in zip(poses + [(bx, by)], last[0] + [last[1]])):
            self.strategy.reset()  # carried, not driven: a restart
            self.stats["restarts"] += 1
        self.own = [poses, (bx, by)]
        self.step = env.step
        goals = (env.goals_yellow, env.goals_blue) if self.yellow else \
            (env.goals_blue, env.goals_yellow)
        return TeamFrame(env.step / self.rate_hz, poses[:3], poses[3:], speeds[:3],
                         speeds[3:], (bx, by), bv, (int(goals[0]), int(goals[1])))

    def packet(self, wheels) -> bytes:
        """Three robots' wheel speeds (m/s) as a Packet (rad/s)."""
        p = m.Packet()
        for k, (left, right) in enumerate(wheels):
            p.cmd.robot_commands.add(id=k, yellowteam=self.yellow,
                                     wheel_left=to_rad_s(float(left)),
                                     wheel_right=to_rad_s(float(right)))
        return p.SerializeToString()

    def handle(self, data: bytes) -> bytes | None:
        """A vision packet's reply, or None (dropped)."""
        self.stats["received"] += 1
        frame = self.frame(data)
        if frame is None:
            self.stats["dropped"] += 1
            return None
        wheels = self.strategy.act(frame)
        return self.packet(wheels)

    # -- the sockets --------------------------------------------------------------------

    def open(self) -> None:
        """Bind the vision address; a socket to send from."""
        self._in = listen(self.vision, "--vision")
        self._out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)

    def close(self) -> None:
        """Close the sockets."""
        for s in (self._in, self._out):
            if s is not None:
                s.close()
        self._in = self._out = None

    def _send(self, data: bytes) -> None:
        assert self._out is not None
        try:
            self._out.sendto(data, self.target)
            self.stats["sent"] += 1
        except OSError:
            pass  # nobody listening yet: UDP, the next frame tries again

    def run(self, seconds: float | None = None, until=None) -> dict:
        """Serve frames for ``seconds`` (or until ``until()`` is true); the counts and the
        latencies (s, packet received to commands sent)."""
        if self._in is None:
            self.open()
        assert self._in is not None
        end = math.inf if seconds is None else time.monotonic() + seconds
        heard = time.monotonic()
        stopped = False
        while time.monotonic() < end and not (until is not None and until()):
            ready, _, _ = select.select([self._in], [], [], min(0.05, self.silence_s))
            now = time.monotonic()
            if not ready:
                if not stopped and now - heard > self.silence_s:
                    self._send(self.packet([(0.0, 0.0)] * 3))
                    self.stats["stops"] += 1
                    stopped = True
                continue
            data = self._in.recv(MAX_PACKET)
            started = time.perf_counter()
            out = self.handle(data)
            if out is not None:
                self._send(out)
                self.latency.append(time.perf_counter() - started)
                heard, stopped = now, False
        return dict(self.stats)
