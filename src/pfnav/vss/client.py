"""A client of FIRASim's wire protocol: vision in, a strategy, wheel commands out.

Each ``Environment`` packet received on the vision address becomes the team's
``TeamFrame`` (``frames.py``); the strategy's wheel speeds go back as one ``Packet`` of
three ``Command`` s (rad/s over the wheel's radius, ``wheel_radius``: FIRASim's 0.02 m by
default) to the commands address. What the wire may bring is survived: a packet that does
not parse, holds a number that is not finite or is absurd (a robot or the ball more than
``MAX_COORD`` = 10 m from the centre, faster than ``MAX_SPEED`` = 100 m/s) or comes late
(a step at or before the last one, by at most ``LATE``) is dropped and counted, the last
good frame kept; a robot or a ball missing from a frame stays where it was last seen; when
vision is silent for ``silence_s`` the robots are sent a stop. A jump of a robot or the
ball by more than 0.1 m in one frame is a restart (a kick-off, a free ball): the strategy
is reset.

``Environment.step`` is FIRASim's simulated time in milliseconds (``frames.STEP_S``), and
the frame's time ``t`` is it in seconds. It is trusted only so far: a step more than
``LATE`` (250 ms) before the last (FIRASim restarted, counting from 0 again; or the last
was a hostile 4294967295) or more than ``LEAP`` (10 s) after it is a resynchronisation,
not a late frame: the frame is taken, the counter (and the time) follows it, the strategy
is reset and ``resyncs`` counts it. So is a second frame in a row behind the last and
after the one before it (FIRASim restarted within 250 ms of its start). One bad step costs
at most one frame, never the rest of the run.

Both generations of FIRASim's messages are read: the 2021 one sends the robots' and the
ball's velocities, the 2020 one has the same field numbers but none (they read as 0). A
frame whose every velocity is exactly 0 is taken to carry none, and its velocities are
told from the positions, as pfnav's own camera does (``soccer/camera``): differenced over
up to ``SPAN`` frames back over the steps' time, (0, 0) on the first frame after a
restart or a resync. A 2021 frame where all is still reads much the same either way.

Addresses are unicast only: a multicast or broadcast address is refused (pfnav never sends
to one, and does not join a group to listen).
"""

from __future__ import annotations

import ipaddress
import math
import random
import select
import socket
import statistics
import time
from collections import deque
from collections.abc import Iterator
from typing import Any

from google.protobuf.message import DecodeError

from pfnav.errors import PfnavError
from pfnav.soccer.strategy import TeamFrame
from pfnav.soccer.teams import make
from pfnav.vss import messages as m
from pfnav.vss.frames import (
    FIRASIM_WHEEL_RADIUS,
    STEP_S,
    to_rad_s,
    to_view,
    velocity_to_view,
)
from pfnav.vss.frames import wheel_radius as _radius

#: FIRASim's defaults: vision (sent to a multicast group by FIRASim; pfnav listens on
#: unicast, so point FIRASim's vision at 127.0.0.1) and commands.
VISION = ("127.0.0.1", 10002)
COMMANDS = ("127.0.0.1", 20011)
JUMP = 0.1
MAX_PACKET = 65536
#: The most a frame's coordinates (m, from the field's centre) and speeds (m/s) may be;
#: the field is 1.5 m by 1.3 m, so anything beyond is a bad frame, not a position.
MAX_COORD = 10.0
MAX_SPEED = 100.0
#: Steps (ms of simulated time): at most LATE before the last is a late (or repeated)
#: frame, dropped; further back, or more than LEAP ahead, is a resynchronisation. 250 ms
#: and 10 s are 15 and 600 frames at 60 Hz.
LATE = 250
LEAP = 10_000
#: A frame without velocities (FIRASim's 2020 messages): differenced over this many frames
#: back, as pfnav's camera does.
SPAN = 3
#: The latency samples kept (a reservoir over the whole run: exact up to this many frames).
LATENCY_SAMPLES = 10_000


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


def _sane(x: float, y: float, vx: float, vy: float, theta: float = 0.0) -> bool:
    """Whether a robot's (or the ball's) numbers are a position: finite, within
    ``MAX_COORD`` of the centre, slower than ``MAX_SPEED``, an orientation that is finite.
    Written so that NaN fails each comparison."""
    return (-MAX_COORD <= x <= MAX_COORD and -MAX_COORD <= y <= MAX_COORD
            and -MAX_SPEED <= vx <= MAX_SPEED and -MAX_SPEED <= vy <= MAX_SPEED
            and math.isfinite(theta))


class Latency:
    """The client's latencies (s) in bounded memory: the count, sum and maximum of every
    sample, and a uniform reservoir of at most ``size`` of them (Vitter's algorithm R,
    seeded) for the median and p99 the report prints. Exact while the run has at most
    ``size`` frames (3,600 a minute at 60 Hz: the reservoir holds about 2.8 minutes);
    beyond, the quantiles are of a uniform sample of the whole run, not of its last
    minutes. Iterating gives the samples kept."""

    def __init__(self, size: int = LATENCY_SAMPLES, seed: int = 0):
        self.size = size
        self.samples: list[float] = []
        self.count = 0
        self.total = 0.0
        self.max = 0.0
        self._random = random.Random(seed)

    def add(self, value: float) -> None:
        """One sample."""
        self.count += 1
        self.total += value
        if value > self.max:
            self.max = value
        if len(self.samples) < self.size:
            self.samples.append(value)
        else:
            j = self._random.randrange(self.count)
            if j < self.size:
                self.samples[j] = value

    def __len__(self) -> int:
        return len(self.samples)

    def __iter__(self) -> Iterator[float]:
        return iter(self.samples)

    @property
    def median(self) -> float:
        """The median of the samples kept (NaN before the first)."""
        return statistics.median(self.samples) if self.samples else math.nan

    @property
    def mean(self) -> float:
        """The mean of every sample (NaN before the first)."""
        return self.total / self.count if self.count else math.nan

    def quantile(self, q: float) -> float:
        """The ``q`` quantile (0–1) of the samples kept, nearest rank (NaN before the
        first)."""
        if not self.samples:
            return math.nan
        ordered = sorted(self.samples)
        return ordered[min(len(ordered) - 1, int(q * len(ordered)))]


class VssClient:
    """One team on FIRASim's protocol: ``team`` blue or yellow, ``strategy`` by name or
    ``module:Class``; ``wheel_radius`` (m, or ``firasim`` / ``rsoccer``) the simulator's
    robots' wheels, which the strategy's m/s are sent over as rad/s."""

    def __init__(self, team: str = "blue", strategy: str = "pfnav",
                 vision: tuple[str, int] = VISION, commands: tuple[str, int] = COMMANDS,
                 rate_hz: float = 60.0, silence_s: float = 0.5,
                 wheel_radius: float | str = FIRASIM_WHEEL_RADIUS):
        if team not in ("blue", "yellow"):
            raise PfnavError(f"--team: expected 'blue' or 'yellow' (got '{team}')")
        if not 10.0 <= rate_hz <= 1000.0:
            raise PfnavError(f"--rate: expected the simulator's frame rate, 10 to 1000 Hz "
                             f"(got {rate_hz})")
        if not 0.0 < silence_s <= 60.0:
            raise PfnavError(f"--silence: expected a number of seconds in (0, 60] (got "
                             f"{silence_s})")
        self.wheel_radius = _radius(wheel_radius)
        self.team = team
        self.yellow = team == "yellow"
        self.strategy = make(strategy, rate_hz, option="--strategy")
        self.vision, self.target = vision, commands
        self.rate_hz = rate_hz
        self.silence_s = silence_s
        self.own: list | None = None  # the last good frame, in the team's view
        self.step = -1
        self._behind = -1  # the step of the last frame dropped as late, while in a row
        # The last frames taken since a restart (step, six poses, ball), for frames that
        # carry no velocities.
        self._history: deque = deque(maxlen=SPAN)
        self.stats = {"received": 0, "dropped": 0, "sent": 0, "stops": 0, "restarts": 0,
                      "resyncs": 0, "bad_commands": 0}
        self.latency = Latency()
        self._in: socket.socket | None = None
        self._out: socket.socket | None = None
        self.referee: Any = None  # a vss.referee.RefereeLink where the league's referee plays

    # -- the pure part: bytes in, bytes out --------------------------------------------

    def frame(self, data: bytes) -> TeamFrame | None:
        """The team's frame from a vision packet, or None where it is to be dropped."""
        try:
            env = m.Environment.FromString(data)
        except (DecodeError, ValueError, RuntimeError):
            return None
        resync = False
        if self.step >= 0:
            ahead = env.step - self.step
            if -LATE <= ahead <= 0:
                # Late or repeated; unless it is the second behind the last in a row and
                # after the first: FIRASim restarted, its steps counting up again.
                again = ahead < 0 and 0 <= self._behind < env.step
                self._behind = env.step
                if not again:
                    return None
            resync = not 0 < ahead <= LEAP
        f = env.frame
        last = self.own
        if last is None and not f.HasField("ball"):
            return None
        ball = f.ball
        if not _sane(ball.x, ball.y, ball.vx, ball.vy):
            return None
        mine, theirs = (f.robots_yellow, f.robots_blue) if self.yellow else \
            (f.robots_blue, f.robots_yellow)
        moving = ball.vx != 0.0 or ball.vy != 0.0  # whether the frame has velocities
        poses, speeds, seen = [], [], []
        for robots, offset in ((mine, 0), (theirs, 3)):
            by_id = {r.robot_id: r for r in robots}
            for k in range(3):
                r = by_id.get(k)
                if r is not None and not _sane(r.x, r.y, r.vx, r.vy, r.orientation):
                    return None
                if r is None:
                    if last is None:
                        return None  # a robot never seen: nothing to keep
                    poses.append(last[0][offset + k])
                    speeds.append((0.0, 0.0))
                    seen.append(False)
                    continue
                poses.append(to_view(r.x, r.y, r.orientation, self.yellow))
                speeds.append(velocity_to_view(r.vx, r.vy, self.yellow))
                seen.append(True)
                moving = moving or r.vx != 0.0 or r.vy != 0.0
        if f.HasField("ball"):
            bx, by, _ = to_view(ball.x, ball.y, 0.0, self.yellow)
            bv = velocity_to_view(ball.vx, ball.vy, self.yellow)
        else:  # FIRASim's vanishing ball: where it was last seen
            assert last is not None
            (bx, by), bv = last[1], (0.0, 0.0)
        if resync:
            self.strategy.reset()  # the counter is not to be trusted: a new play
            self.stats["resyncs"] += 1
            self._history.clear()
        elif last is not None and any(
                math.hypot(p[0] - q[0], p[1] - q[1]) > JUMP
                for p, q in zip(poses + [(bx, by)], last[0] + [last[1]])):
            self.strategy.reset()  # carried, not driven: a restart
            self.stats["restarts"] += 1
            self._history.clear()
        if not moving:  # no velocities on the wire (2020): told from the frames
            speeds, bv = self._derived(env.step, poses, (bx, by), seen,
                                       f.HasField("ball"))
        self._history.append((env.step, poses, (bx, by)))
        self.own = [poses, (bx, by)]
        self.step = env.step
        self._behind = -1
        goals = (env.goals_yellow, env.goals_blue) if self.yellow else \
            (env.goals_blue, env.goals_yellow)
        return TeamFrame(env.step * STEP_S, poses[:3], poses[3:], speeds[:3],
                         speeds[3:], (bx, by), bv, (int(goals[0]), int(goals[1])))

    def _derived(self, step: int, poses: list, ball: tuple[float, float], seen: list,
                 ball_seen: bool) -> tuple[list, tuple[float, float]]:
        """Velocities (the six robots', the ball's) differenced from the oldest frame held
        (up to ``SPAN`` back) over the steps' time; (0, 0) where none is held or the robot
        or ball is not in this frame."""
        if not self._history:
            return [(0.0, 0.0)] * 6, (0.0, 0.0)
        then, old, old_ball = self._history[0]
        inv = 1.0 / ((step - then) * STEP_S)  # steps rise within the history: > 0
        speeds = [((p[0] - q[0]) * inv, (p[1] - q[1]) * inv) if s else (0.0, 0.0)
                  for p, q, s in zip(poses, old, seen)]
        bv = ((ball[0] - old_ball[0]) * inv, (ball[1] - old_ball[1]) * inv) if ball_seen \
            else (0.0, 0.0)
        return speeds, bv

    def packet(self, wheels) -> bytes:
        """Three robots' wheel speeds (m/s) as a Packet (rad/s). A robot whose speeds are
        not two finite numbers is sent a stop and counted (``bad_commands``): what goes on
        the wire is always finite."""
        p = m.Packet()
        for k, (left, right) in enumerate(wheels):
            try:
                left, right = float(left), float(right)
            except (TypeError, ValueError):
                left = right = math.nan
            if not (math.isfinite(left) and math.isfinite(right)):
                self.stats["bad_commands"] += 1
                left = right = 0.0
            p.cmd.robot_commands.add(id=k, yellowteam=self.yellow,
                                     wheel_left=to_rad_s(left, self.wheel_radius),
                                     wheel_right=to_rad_s(right, self.wheel_radius))
        return p.SerializeToString()

    def handle(self, data: bytes) -> bytes | None:
        """A vision packet's reply, or None (dropped)."""
        self.stats["received"] += 1
        frame = self.frame(data)
        if frame is None:
            self.stats["dropped"] += 1
            return None
        if self.referee is not None and self.referee.stopped:
            return self.packet([(0.0, 0.0)] * 3)
        wheels = self.strategy.act(frame)
        return self.packet(wheels)

    # -- the sockets --------------------------------------------------------------------

    def open(self) -> None:
        """Bind the vision address; a socket to send from."""
        self._in = listen(self.vision, "--vision")
        self._out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        if self.referee is not None:
            self.referee.open()

    def close(self) -> None:
        """Close the sockets."""
        for s in (self._in, self._out):
            if s is not None:
                s.close()
        self._in = self._out = None
        if self.referee is not None:
            self.referee.close()

    def _send(self, data: bytes) -> None:
        assert self._out is not None
        try:
            self._out.sendto(data, self.target)
            self.stats["sent"] += 1
        except OSError:
            pass  # nobody listening yet: UDP, the next frame tries again

    def run(self, seconds: float | None = None, until=None) -> dict:
        """Serve frames for ``seconds`` (or until ``until()`` is true); the counts. The
        latencies (s, packet received to commands sent) are in ``latency``."""
        if self._in is None:
            self.open()
        assert self._in is not None
        end = math.inf if seconds is None else time.monotonic() + seconds
        heard = time.monotonic()
        stopped = False
        while time.monotonic() < end and not (until is not None and until()):
            link = self.referee
            ref = link.socket if link is not None else None
            ready, _, _ = select.select([self._in] + ([ref] if ref is not None else []), [], [],
                                        min(0.05, self.silence_s))
            now = time.monotonic()
            if link is not None and ref in ready:
                was = link.stopped
                link.serve()
                if link.stopped and not was:
                    self._send(self.packet([(0.0, 0.0)] * 3))  # at once, not next frame
            if self._in not in ready:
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
                self.latency.add(time.perf_counter() - started)
                heard, stopped = now, False
        return dict(self.stats)
