"""The league's referee in the fake simulator: pfnav's referee's calls sent as VSSRef
commands to the remote team, its placements taken.

pfnav's own referee (``soccer/referee.py``) calls goals, the fouls and half time; the
game puts both teams down on its own places. :class:`FakeReferee` then tells the remote
team (``VSSRef_Command`` to ``--referee-to``): KICKOFF (the team that kicks off) after a
goal, at the start and at half time, FREE_BALL with the ball's quadrant, PENALTY_KICK and
GOAL_KICK with the team that takes it, and waits up to
``wait_s`` (in lockstep, as the frames) for its ``VSSRef_Placement`` on ``--placements``.
A placement of the remote team's three robots, in its colour, finite and legal by
``placement.check``, puts them where it says; anything else leaves pfnav's places and is
counted (``bad_placements``; none in time: ``no_placements``). Then GAME_ON. Packets are
bounded as the client's: at most ``MAX_PACKET`` bytes, ``BURST`` read a wait.
"""

from __future__ import annotations

import math
import select
import socket
import time

import numpy as np
from google.protobuf.message import DecodeError

from pfnav.soccer.field import CENTRE
from pfnav.soccer.referee import FREE_BALL, GOAL_KICK, GOAL_LEFT, GOAL_RIGHT, PENALTY_KICK
from pfnav.vss import messages as m
from pfnav.vss.client import listen
from pfnav.vss.frames import to_view
from pfnav.vss.placement import check
from pfnav.vss.referee import BURST, MAX_PACKET


def quadrant(x: float, y: float) -> int:
    """The quadrant of a point in FIRASim's frame (VSSReferee's: 1 is x > 0, y > 0, then
    counter-clockwise; a point on an axis goes to the side of x ≤ 0, y ≤ 0)."""
    if y > 0.0:
        return 1 if x > 0.0 else 2
    return 4 if x > 0.0 else 3


class FakeReferee:
    """The referee's half of the fake simulator ``fake`` (a ``vss.fake.FakeSimulator``):
    commands to ``to``, placements heard on ``placements``."""

    def __init__(self, fake, to: tuple[str, int], placements: tuple[str, int]):
        self.fake = fake
        self.to = to
        self.yellow = fake.remote == "yellow"
        self.color = m.COLOR["YELLOW" if self.yellow else "BLUE"]
        self.stats = {"commands": 0, "placements": 0, "bad_placements": 0,
                      "no_placements": 0}
        self._in = listen(placements, "--placements")
        self._in.setblocking(False)
        self.placements = placements
        self._out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)

    def _send(self, foul: str, color: str = "NONE", where: int = 0) -> None:
        game = self.fake.game
        c = game.config
        half = "SECOND_HALF" if c.periods == 2 and game.ticks >= c.ticks // 2 else "FIRST_HALF"
        cmd = m.RefCommand(foul=m.FOUL[foul], teamcolor=m.COLOR[color], foulQuadrant=where,
                           timestamp=game.ticks * game.dt, gameHalf=m.HALF[half])
        try:
            self._out.sendto(cmd.SerializeToString(), self.to)
            self.stats["commands"] += 1
        except OSError:
            pass  # nobody listening yet: UDP

    def start(self) -> None:
        """The match's first kick-off (blue's)."""
        self._call("KICKOFF", "BLUE", 0)

    def settled(self, call: str | None) -> None:
        """After the game settled ``call``: the command for the restart it made, if any."""
        game = self.fake.game
        c = game.config
        if call in (GOAL_LEFT, GOAL_RIGHT):  # the team whose goal it is kicks off
            self._call("KICKOFF", "BLUE" if call == GOAL_LEFT else "YELLOW", 0)
        elif call == FREE_BALL:
            bx, by = game.ball
            self._call("FREE_BALL", "NONE", quadrant(bx - CENTRE[0], by - CENTRE[1]))
        elif call in (PENALTY_KICK, GOAL_KICK):  # the team that takes it
            foul, team = game.last_restart
            self._call(foul, "BLUE" if team == 0 else "YELLOW", 0)
        elif c.periods == 2 and game.ticks == c.ticks // 2:
            self._call("KICKOFF", "YELLOW", 0)

    def _call(self, foul: str, color: str, where: int) -> None:
        """Send the foul, take the remote team's placement (or leave pfnav's), GAME_ON."""
        self._send(foul, color, where)
        poses = self._wait(foul, color == ("YELLOW" if self.yellow else "BLUE"))
        if poses is not None:
            game = self.fake.game
            placed = list(game.poses)
            first = 3 if self.yellow else 0
            for k, pose in enumerate(poses):
                placed[first + k] = pose
            game.physics.place(np.asarray(placed), game.ball)
            game.camera.reset()
            game.poses, game.ball, game.ball_velocity = game.physics.state()
        self._send("GAME_ON")

    def _wait(self, foul: str, ours: bool):
        """The remote team's placement (its three poses in pfnav's field frame), or None."""
        deadline = time.monotonic() + self.fake.wait_s
        reads = 0
        while reads < BURST:
            left = deadline - time.monotonic()
            ready, _, _ = select.select([self._in], [], [], max(0.0, left))
            if not ready:
                break
            try:
                data = self._in.recv(MAX_PACKET + 1)
            except (BlockingIOError, InterruptedError):
                continue
            reads += 1
            poses = self._poses(data, foul, ours)
            if poses is not None:
                self.stats["placements"] += 1
                return poses
            self.stats["bad_placements"] += 1
        self.stats["no_placements"] += 1
        return None

    def _poses(self, data: bytes, foul: str, ours: bool):
        """A placement packet's three poses in the field frame, if it is the remote team's
        and legal; None else."""
        if len(data) > MAX_PACKET:
            return None
        try:
            p = m.RefPlacement.FromString(data)
        except (DecodeError, ValueError, RuntimeError):
            return None
        robots = {r.robot_id: r for r in p.world.robots}
        if p.world.teamColor != self.color or sorted(robots) != [0, 1, 2] \
                or len(p.world.robots) != 3:
            return None
        field, view = [], []
        for k in range(3):
            r = robots[k]
            if not all(math.isfinite(v) for v in (r.x, r.y, r.orientation)) \
                    or abs(r.orientation) > 1e6:
                return None
            theta = math.radians(r.orientation)
            field.append((r.x + CENTRE[0], r.y + CENTRE[1], theta))
            view.append(to_view(r.x, r.y, theta, self.yellow))
        bx, by = self.fake.game.ball
        ball = to_view(bx - CENTRE[0], by - CENTRE[1], 0.0, self.yellow)[:2]
        return field if check(view, foul, ours, ball) is None else None

    def close(self) -> None:
        """Close the sockets."""
        self._in.close()
        self._out.close()
