"""The league's referee on the client's side: VSSReferee's commands in, placements out.

The referee (VSSReferee, docs/references.md#referee) sends each team a ``VSSRef_Command``
when play changes: a foul (FREE_KICK, PENALTY_KICK, GOAL_KICK, FREE_BALL, KICKOFF, with
the team that takes it and the ball's quadrant), STOP, HALT or GAME_ON, and the half. The
team answers a foul with a ``VSSRef_Placement``: its robots where it wants them, which the
referee takes within its transition time (4 s) and replaces where missing or illegal.

:class:`RefereeLink` is that part of a team: it listens on the referee's address, stops
the robots on STOP, HALT and each foul (the client sends zero wheel speeds while
``stopped``), answers a foul at once with the placement of ``placement.place`` (the
strategy's ``placement`` where it has a legal one, pfnav's default else), resumes on
GAME_ON and keeps the half. What the wire may bring is bounded: a packet over
``MAX_PACKET`` bytes, one that does not parse, or names a foul, colour, quadrant or half
the protocol does not have is dropped and counted (``ref_dropped``); at most ``BURST``
packets are read at a time, so a flood cannot starve the vision. Nothing in a packet names
code: the foul is looked up in a fixed table. Before the first command the team plays.
"""

from __future__ import annotations

import math
import socket
import time
from typing import Any

from google.protobuf.message import DecodeError

from pfnav.soccer.field import CENTRE
from pfnav.units import wrap
from pfnav.vss import messages as m
from pfnav.vss.client import listen
from pfnav.vss.placement import FOULS, place

#: VSSReferee sends its commands to a multicast group and takes placements on port 10004
#: (docs/references.md#referee); pfnav listens and sends on unicast only.
REPLACER = ("127.0.0.1", 10004)
#: The referee's transition time (s): a placement must reach it within this.
TRANSITION_S = 4.0
#: The largest referee packet taken (a command is about 20 bytes), and the packets read at
#: a time.
MAX_PACKET = 1024
BURST = 16

_FOULS = {number: name for name, number in m.FOUL.items()}
_HALVES = {number: name for name, number in m.HALF.items()}
_COLORS = set(m.COLOR.values())
_QUADRANTS = set(m.QUADRANT.values())


class RefereeLink:
    """One team's link with the referee: ``yellow`` its colour, ``strategy`` the one its
    placements come from, ``stats`` the dict its counts go in (the client's)."""

    def __init__(self, strategy: Any, yellow: bool, referee: tuple[str, int],
                 replacer: tuple[str, int] = REPLACER, stats: dict | None = None):
        self.strategy = strategy
        self.yellow = yellow
        self.color = m.COLOR["YELLOW" if yellow else "BLUE"]
        self.referee, self.replacer = referee, replacer
        self.stopped = False
        self.foul: str | None = None  # the last command's name
        self.half = "NO_HALF"
        self.stats = stats if stats is not None else {}
        for key in ("ref_commands", "ref_dropped", "placements", "own_placements"):
            self.stats.setdefault(key, 0)
        self._in: socket.socket | None = None
        self._out: socket.socket | None = None

    # -- the pure part: bytes in, bytes out --------------------------------------------

    def command(self, data: bytes) -> bytes | None:
        """A referee packet taken: the placement to send back (for a foul), or None."""
        self.stats["ref_commands"] += 1
        cmd = None
        if len(data) <= MAX_PACKET:
            try:
                cmd = m.RefCommand.FromString(data)
            except (DecodeError, ValueError, RuntimeError):
                cmd = None
        if (cmd is None or cmd.foul not in _FOULS or cmd.teamcolor not in _COLORS
                or cmd.foulQuadrant not in _QUADRANTS or cmd.gameHalf not in _HALVES
                or not math.isfinite(cmd.timestamp)):
            self.stats["ref_dropped"] += 1
            return None
        foul = _FOULS[cmd.foul]
        self.foul = foul
        if cmd.gameHalf != m.HALF["NO_HALF"]:
            self.half = _HALVES[cmd.gameHalf]
        if foul == "GAME_ON":
            self.stopped = False
            return None
        self.stopped = True
        if foul not in FOULS:  # STOP, HALT
            return None
        self.strategy.reset()  # a new play once the robots are placed
        poses, own = place(self.strategy, foul, cmd.teamcolor == self.color,
                           cmd.foulQuadrant, self.yellow)
        self.stats["placements"] += 1
        self.stats["own_placements"] += own
        return self.placement(poses)

    def placement(self, poses) -> bytes:
        """Three poses in the team's view as a ``VSSRef_Placement`` in FIRASim's frame
        (metres from the centre, the orientation in degrees)."""
        p = m.RefPlacement()
        p.world.teamColor = self.color
        for k, (x, y, theta) in enumerate(poses):
            if self.yellow:
                x, y, theta = CENTRE[0] - x, CENTRE[1] - y, theta + math.pi
            else:
                x, y = x - CENTRE[0], y - CENTRE[1]
            p.world.robots.add(robot_id=k, x=x, y=y, orientation=math.degrees(wrap(theta)))
        return p.SerializeToString()

    # -- the sockets --------------------------------------------------------------------

    def open(self) -> None:
        """Bind the referee's address; a socket to send placements from."""
        self._in = listen(self.referee, "--referee")
        self._in.setblocking(False)
        self._out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)

    def close(self) -> None:
        """Close the sockets."""
        for s in (self._in, self._out):
            if s is not None:
                s.close()
        self._in = self._out = None

    @property
    def socket(self) -> socket.socket | None:
        """The socket the referee's commands come in on (None before ``open``)."""
        return self._in

    def serve(self) -> float:
        """Take the referee's waiting packets (at most ``BURST``) and answer each foul;
        the seconds the slowest answer took (0 where none)."""
        assert self._in is not None and self._out is not None
        slowest = 0.0
        for _ in range(BURST):
            try:
                data = self._in.recv(MAX_PACKET + 1)
            except (BlockingIOError, InterruptedError):
                break
            except OSError:
                self.stats["ref_dropped"] += 1
                break
            started = time.perf_counter()
            out = self.command(data)
            if out is not None:
                try:
                    self._out.sendto(out, self.replacer)
                except OSError:
                    pass  # nobody listening: the referee puts the team on its defaults
                slowest = max(slowest, time.perf_counter() - started)
        return slowest
