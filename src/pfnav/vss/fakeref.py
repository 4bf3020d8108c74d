"""The league's referee in the fake simulator: pfnav's referee's calls sent as VSSRef
commands to the remote team, its placements taken, in VSSReferee's order.

pfnav's own referee (``soccer/referee.py``) calls goals, the fouls and half time; the
game puts both teams down on its own places. :class:`FakeReferee` then tells the remote
team (``VSSRef_Command`` to ``--referee-to``) as VSSReferee does (its ``Referee::loop``
and ``halfPassed``, docs/references.md#referee):

- at the start STOP, then KICKOFF for the team that kicks off; at half time STOP, then
  KICKOFF for the other team (VSSReferee's long stop between them is cut short);
- after a goal KICKOFF for the team that conceded; FREE_BALL with the ball's quadrant;
  PENALTY_KICK and GOAL_KICK with the team that takes it (FREE_KICK is never called in
  3 v 3: no checker of VSSReferee's calls it and its 3 v 3 places for it are off the field);
- after each of those, it waits up to ``wait_s`` for the team's ``VSSRef_Placement`` on
  ``--placements`` (in lockstep, as the frames; paced by the clock, frames held go on
  meanwhile), puts the robots down, sends STOP and
  holds ``transition_s`` of frames (the referee's transition time, 4 s: robots placed,
  play stopped), then GAME_ON;
- at the end of the match HALT, and ``transition_s`` of frames with the game halted (the
  ball held where it is); HALT too where the team's placement collides with the other
  team's robots (VSSReferee's ``checkIfCollides``), then the foul again, and the
  referee's own places (``collisions``).

A placement of the remote team's three robots, in its colour, finite and legal by
``placement.check``, puts them where it says; anything else leaves pfnav's places and is
counted (``bad_placements``; none in time: ``no_placements``). A goal kick's ball goes
beside the goal area on the side of the kicking team's robot placed in its goal area
(VSSReferee's ``placeFrame``), the remote team's as for pfnav's own. Packets are bounded
as the client's: at most ``MAX_PACKET`` bytes, ``BURST`` read a wait. The command's
timestamp is the half's clock (s), which stands while play is held, as VSSReferee's.
"""

from __future__ import annotations

import math
import select
import socket
import time

import numpy as np
from google.protobuf.message import DecodeError

from pfnav.errors import PfnavError
from pfnav.soccer.field import CENTRE
from pfnav.soccer.placement import goal_kick_ball, keeper_side
from pfnav.soccer.referee import FREE_BALL, GOAL_KICK, GOAL_LEFT, GOAL_RIGHT, PENALTY_KICK
from pfnav.vss import messages as m
from pfnav.vss.client import listen
from pfnav.vss.frames import to_view
from pfnav.vss.placement import SEPARATION, check
from pfnav.vss.referee import BURST, MAX_PACKET, TRANSITION_S

#: The longest transition taken (s): a minute of frames at most.
MAX_TRANSITION_S = 60.0
_COLOR = {0: "BLUE", 1: "YELLOW", -1: "NONE"}


def quadrant(x: float, y: float) -> int:
    """The quadrant of a point in FIRASim's frame (VSSReferee's: 1 is x > 0, y > 0, then
    counter-clockwise; a point on an axis goes to the side of x ≤ 0, y ≤ 0)."""
    if y > 0.0:
        return 1 if x > 0.0 else 2
    return 4 if x > 0.0 else 3


def transition_frames(seconds: float, rate_hz: float) -> int:
    """The frames a transition of ``seconds`` holds at ``rate_hz``; a number outside
    [0, ``MAX_TRANSITION_S``] (or not one) is a one-line error naming --transition."""
    if not 0.0 <= seconds <= MAX_TRANSITION_S:
        raise PfnavError(f"--transition: expected a number of seconds in [0, "
                         f"{MAX_TRANSITION_S:g}] (got {seconds})")
    return int(round(seconds * rate_hz))


class FakeReferee:
    """The referee's half of the fake simulator ``fake`` (a ``vss.fake.FakeSimulator``):
    commands to ``to``, placements heard on ``placements``; ``transition_s`` (s) of frames
    held under STOP before each GAME_ON and under HALT at the end."""

    def __init__(self, fake, to: tuple[str, int], placements: tuple[str, int],
                 transition_s: float = TRANSITION_S):
        self.frames = transition_frames(transition_s, fake.game.config.rate_hz)
        self.fake = fake
        self.to = to
        self.yellow = fake.remote == "yellow"
        self.color = m.COLOR["YELLOW" if self.yellow else "BLUE"]
        self.stats = {"commands": 0, "placements": 0, "bad_placements": 0,
                      "no_placements": 0, "collisions": 0}
        self.half = "NO_HALF"
        self._in = listen(placements, "--placements")
        self._in.setblocking(False)
        self.placements = placements
        self._out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)

    def _send(self, foul: str, color: str = "NONE", where: int = 0) -> None:
        game = self.fake.game
        c = game.config
        second = c.periods == 2 and game.ticks >= c.ticks // 2
        self.half = "SECOND_HALF" if second else "FIRST_HALF"
        clock = game.ticks - (c.ticks // 2 if second else 0)  # the half's, as VSSReferee's
        cmd = m.RefCommand(foul=m.FOUL[foul], teamcolor=m.COLOR[color], foulQuadrant=where,
                           timestamp=clock * game.dt, gameHalf=m.HALF[self.half])
        try:
            self._out.sendto(cmd.SerializeToString(), self.to)
            self.stats["commands"] += 1
        except OSError:
            pass  # nobody listening yet: UDP

    def start(self) -> None:
        """The match's start: STOP, then the first kick-off, for the team the game placed
        to kick off."""
        self._send("STOP")
        self._call("KICKOFF", _COLOR[self.fake.game.last_restart[1]], 0)

    def settled(self, call: str | None) -> None:
        """After the game settled ``call``: the commands for the restart it made, if any."""
        game = self.fake.game
        c = game.config
        if c.periods == 2 and game.ticks == c.ticks // 2:  # half time: the other team
            self._send("STOP")
            self._call("KICKOFF", _COLOR[game.last_restart[1]], 0)
        elif call in (GOAL_LEFT, GOAL_RIGHT):  # the team whose goal it is kicks off
            self._call("KICKOFF", _COLOR[game.last_restart[1]], 0)
        elif call == FREE_BALL:
            bx, by, _ = self.fake.to_firasim(*game.ball)
            self._call("FREE_BALL", "NONE", quadrant(bx, by))
        elif call in (PENALTY_KICK, GOAL_KICK):  # the team that takes it
            foul, team = game.last_restart
            self._call(foul, _COLOR[team], 0)

    def end(self) -> None:
        """The match's end: HALT, and the frames held with the game halted."""
        self._send("HALT")
        self.fake.hold(self.frames, halted=True)

    def _call(self, foul: str, color: str, where: int) -> None:
        """Send the foul, take the remote team's placement (or leave pfnav's), STOP while
        the robots stand placed, then GAME_ON. A placement that collides with the other
        team's robots is VSSReferee's collision: HALT, then the foul again with the
        referee's own places (its operator's call, ``processCollisionDecision``)."""
        self._drain()
        self._send(foul, color, where)
        placed = self._wait(foul, color == ("YELLOW" if self.yellow else "BLUE"))
        game = self.fake.game
        if placed is not None and self._collides(placed[0]):
            self.stats["collisions"] += 1
            self._send("HALT")
            self.fake.hold(self.frames, halted=True)
            self._send(foul, color, where)  # its answer is not taken (drained next time)
            placed = None
        if placed is not None:
            poses, ball = placed
            now = list(game.poses)
            first = 3 if self.yellow else 0
            for k, pose in enumerate(poses):
                now[first + k] = pose
            game.physics.place(np.asarray(now), ball)
            game.camera.reset()
            game.poses, game.ball, game.ball_velocity = game.physics.state()
        self._send("STOP")
        self.fake.hold(self.frames)
        self._send("GAME_ON")

    def _collides(self, poses) -> bool:
        """Whether a remote robot placed at ``poses`` (field frame) would stand within
        ``SEPARATION`` of one of the other team's (VSSReferee's ``checkIfCollides``)."""
        others = self.fake.game.poses[0:3] if self.yellow else self.fake.game.poses[3:6]
        return any(math.dist(p[:2], q[:2]) <= SEPARATION for p in poses for q in others)

    def _drain(self) -> None:
        """Pass over the placements left waiting (late, or answers to a foul re-sent)."""
        for _ in range(BURST):
            try:
                self._in.recv(MAX_PACKET + 1)
            except (BlockingIOError, InterruptedError):
                return

    def _wait(self, foul: str, ours: bool):
        """The remote team's placement (its three poses in pfnav's field frame, and the
        ball's place), or None. In lockstep the frames wait for it; paced by the clock
        (``realtime``) they go on, held, while the team places, as FIRASim's do."""
        deadline = time.monotonic() + self.fake.wait_s
        reads = 0
        while reads < BURST:
            left = deadline - time.monotonic()
            if self.fake.realtime:
                ready, _, _ = select.select([self._in], [], [], 0.0)
                if not ready and left > 0.0:
                    self.fake.hold(1)
                    continue
            else:
                ready, _, _ = select.select([self._in], [], [], max(0.0, left))
            if not ready:
                break
            try:
                data = self._in.recv(MAX_PACKET + 1)
            except (BlockingIOError, InterruptedError):
                continue
            reads += 1
            placed = self._poses(data, foul, ours)
            if placed is not None:
                self.stats["placements"] += 1
                return placed
            self.stats["bad_placements"] += 1
        self.stats["no_placements"] += 1
        return None

    def _poses(self, data: bytes, foul: str, ours: bool):
        """A placement packet's three poses in the field frame and the ball's place, if it
        is the remote team's and legal; None else. At its goal kick the ball goes to the
        side of its robot in its goal area (VSSReferee's)."""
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
            field.append(self.fake.from_firasim(r.x, r.y, theta))
            view.append(to_view(r.x, r.y, theta, self.yellow))
        ball = self.fake.game.ball
        bx, by, _ = self.fake.to_firasim(*ball)
        seen = to_view(bx, by, 0.0, self.yellow)[:2]
        if foul == "GOAL_KICK" and ours:
            upper = keeper_side(view)
            if upper is not None and upper != (seen[1] >= CENTRE[1]):
                seen = goal_kick_ball(upper)
                x, y = (CENTRE[0] - seen[0], CENTRE[1] - seen[1]) if self.yellow else \
                    (seen[0] - CENTRE[0], seen[1] - CENTRE[1])
                ball = self.fake.from_firasim(x, y)[:2]
        return (field, ball) if check(view, foul, ours, seen) is None else None

    def close(self) -> None:
        """Close the sockets."""
        self._in.close()
        self._out.close()
