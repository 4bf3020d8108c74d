"""A 3 v 3 match: the physics, the camera, the referee and two strategies, tick by tick.

Blue's robots are 0–2 and yellow's 3–5 everywhere (the physics, the record). Blue defends
the goal at x = 0 unless ``blue_left`` is False. Each team sees the camera's frame in its
own view (``strategy.TeamFrame``). The seed draws the camera's noise and a small jitter of
the places at each restart (±1 cm, ±0.2 rad), so that two seeds give two matches; the same
seed gives the same match, to the bit.

The referee is ``soccer/referee`` (VSSReferee's rules). At each restart (the kick-off,
after a goal, each foul, half time) each team's strategy places its robots
(``Strategy.placement``, in its own view; ``soccer/placement``); a missing or illegal
placement is put on the referee's default, the goalkeeper's place given to the team's
goalkeeper by VSSReferee's rule (the robot longest in its goal area). With two periods
the teams change ends at half time and the team that did not kick off first kicks off.
"""

from __future__ import annotations

import math
import time

import numpy as np

from pfnav import checks
from pfnav.robot.drive import DiffDrive
from pfnav.soccer import placement
from pfnav.soccer.camera import Camera
from pfnav.soccer.commands import checked
from pfnav.soccer.field import (
    CENTRE,
    FREE_BALL_X,
    FREE_BALL_Y,
    LENGTH,
    WIDTH,
    mirror_poses,
)
from pfnav.soccer.physics import Physics
from pfnav.soccer.referee import (
    FREE_BALL,
    GOAL_LEFT,
    GOAL_RIGHT,
    VSSREF_FOULS,
    Referee,
    kick_off,
)
from pfnav.soccer.result import MAX_SECONDS, MAX_TICKS, TEAMS, MatchConfig, MatchResult, TickRecord
from pfnav.soccer.strategy import TeamFrame
from pfnav.soccer.teams import make

__all__ = ["JITTER_M", "JITTER_RAD", "MAX_SECONDS", "MAX_TICKS", "TEAMS", "Game", "MatchConfig",
           "MatchResult", "TickRecord", "play"]

#: The jitter of the places at each restart (m, rad; uniform, ±).
JITTER_M = 0.01
JITTER_RAD = 0.2

def _frame(t, poses, ball, speeds, ball_speed, score, team: int, left: bool) -> TeamFrame:
    """The frame in team ``team``'s view (turned half round for the team on the right)."""
    own, opp = slice(3 * team, 3 * team + 3), slice(3 * (1 - team), 3 * (1 - team) + 3)
    mine, theirs = (score[team], score[1 - team])
    if left:
        return TeamFrame(t, poses[own], poses[opp], speeds[own], speeds[opp], ball,
                         ball_speed, (mine, theirs))
    return TeamFrame(t, mirror_poses(poses[own]), mirror_poses(poses[opp]),
                     [(-u, -v) for u, v in speeds[own]], [(-u, -v) for u, v in speeds[opp]],
                     (LENGTH - ball[0], WIDTH - ball[1]), (-ball_speed[0], -ball_speed[1]),
                     (mine, theirs))


class Game:
    """A match one tick at a time: ``tick()`` asks both strategies for their commands (any
    robot's may be given instead: a learner's, in ``envs``), steps the physics and judges.
    ``play`` runs one to its end. Blue's robots are 0–2, yellow's 3–5."""

    def __init__(self, config: MatchConfig | None = None, *, robot: DiffDrive | None = None,
                 start=None):
        c = self.config = MatchConfig() if config is None else config
        if c.ticks > MAX_TICKS:
            raise checks.ScenarioError(f"{c.seconds:g} s at {c.rate_hz:g} Hz is {c.ticks:,} "
                                       f"ticks; a match may have at most {MAX_TICKS:,} (an "
                                       "hour at 60 Hz)", key="seconds")
        robot = self.robot = DiffDrive() if robot is None else robot
        self.teams = [make(c.blue, c.rate_hz, robot, option="blue"),
                      make(c.yellow, c.rate_hz, robot, option="yellow")]
        seeds = np.random.SeedSequence(c.seed).spawn(3)  # the first two as before a third
        self._jitter = np.random.default_rng(seeds[0])
        self._coin = np.random.default_rng(seeds[2])  # a goal kick's side (VSSReferee's)
        self.camera = Camera(c.rate_hz, c.noise_m, c.delay_ticks,
                             seed=int(seeds[1].generate_state(1)[0]))
        self.physics = Physics(robot, c.rate_hz, substeps=c.substeps,
                               first=(0, 1, 2) if c.blue_left else (3, 4, 5))
        self.dt = 1.0 / c.rate_hz
        self.left_team = 0 if c.blue_left else 1
        self.referee = Referee(c.rate_hz, left_team=self.left_team)
        self.score = [0, 0]
        self.goals: list[tuple[float, str]] = []
        self.frees: list[float] = []
        #: The fouls called: (time, kind, the team that takes the kick or "" for a free ball).
        self.fouls: list[tuple[float, str, str]] = []
        #: The last restart: (VSSRef's foul name, the team that takes it or -1).
        self.last_restart: tuple[str, int] = ("KICKOFF", self.left_team)
        self.distance = [0.0] * 6
        self.slow = 0
        self.ticks = 0
        self._half = c.ticks // 2 if c.periods == 2 else -1
        self._first = self.left_team  # the team that kicks off the match
        self.poses, self.ball, self.ball_velocity = self.physics.state()
        if start is None:
            self._place("KICKOFF", 0)
        else:
            if len(start[0]) != 6:
                raise checks.ScenarioError(f"expected 6 poses (got {len(start[0])})",
                                           key="start.poses")
            given = [checks.point(p, f"start.poses.{k}", 3) for k, p in enumerate(start[0])]
            self.physics.place(np.asarray(given), checks.point(start[1], "start.ball", 2),
                               checks.point(start[2], "start.ball_velocity", 2)
                               if len(start) > 2 else (0.0, 0.0))
        self.poses, self.ball, self.ball_velocity = self.physics.state()
        self.commands: list[tuple[float, float]] = [(0.0, 0.0)] * 6
        self._view = None

    def _restart(self, places, ball) -> None:
        """Places (the left team's three, then the right team's) put down, jittered."""
        ordered = places if self.left_team == 0 else places[3:] + places[:3]
        shake = self._jitter.uniform(-1.0, 1.0, size=(6, 3)) * (JITTER_M, JITTER_M,
                                                                 JITTER_RAD)
        self.physics.place(np.asarray(ordered) + shake, ball)
        self.camera.reset()
        self.referee.restart()
        for team in self.teams:
            team.reset()

    def view(self):
        """What the camera shows this tick (poses, ball, robot velocities, ball velocity,
        in the field's frame): taken once a tick, so that a caller (the fake simulator)
        and the strategies see the same frame."""
        if self._view is None:
            self._view = self.camera.see(self.poses, self.ball)
        return self._view

    def tick(self, given: dict[int, tuple[float, float]] | None = None) -> str | None:
        """One tick; ``given`` maps robot indices to wheel commands used in place of their
        strategy's. The referee's call (GOAL_LEFT, GOAL_RIGHT, FREE_BALL or None)."""
        t = self.ticks * self.dt
        seen, seen_ball, speeds, seen_ball_v = self.view()
        self._view = None
        commands: list[tuple[float, float]] = []
        for team in (0, 1):
            frame = _frame(t, seen, seen_ball, speeds, seen_ball_v, self.score, team,
                           left=(team == self.left_team))
            spec = self.config.blue if team == 0 else self.config.yellow
            commands.extend(checked(self.teams[team].act(frame), team, spec))
        if given:
            for k, w in given.items():
                commands[k] = (float(w[0]), float(w[1]))
        physics = self.physics
        physics.step(commands)
        self.commands = commands
        last = self.poses
        poses, ball, ball_v = self.poses, self.ball, self.ball_velocity = physics.state()
        distance, hypot = self.distance, math.hypot
        for k, (p, q) in enumerate(zip(poses, last)):
            distance[k] += hypot(p[0] - q[0], p[1] - q[1])
        if ball_v[0] * ball_v[0] + ball_v[1] * ball_v[1] < self.referee.stuck_speed ** 2:
            self.slow += 1
        self.ticks += 1
        return self.referee.judge(ball, ball_v, poses)

    def hold(self, commands, ball: tuple[float, float] | None = None) -> None:
        """One frame while the league's referee holds play (STOP, HALT; the fake
        simulator's): the physics stepped on ``commands`` (six wheel pairs, m/s), the
        match's clock, its referee and the strategies standing; ``ball`` where given is
        put back there at rest after the step (a halted game's ball, as VSSReferee holds
        it)."""
        physics = self.physics
        tick = physics.tick
        physics.step(commands)
        physics.tick = tick  # the touches while held stand on the match's clock too
        if ball is not None:
            physics.ball.position = (float(ball[0]), float(ball[1]))
            physics.ball.velocity = (0.0, 0.0)
            physics.space.reindex_shapes_for_body(physics.ball)
        self.commands = [tuple(c) for c in commands]
        self.poses, self.ball, self.ball_velocity = physics.state()
        self._view = None

    def settle(self, call: str | None) -> None:
        """Act on the referee's call (and half time): the score, the foul, each team's
        placement for the restart."""
        now = self.ticks * self.dt
        left = self.left_team
        if call in (GOAL_LEFT, GOAL_RIGHT):
            # The team defending the goal the ball is in concedes, and kicks off.
            scorer = (1 - left) if call == GOAL_LEFT else left
            self.score[scorer] += 1
            self.goals.append((now, TEAMS[scorer]))
        elif call in VSSREF_FOULS:
            side = self.referee.kicker
            team = -1 if side < 0 else (left if side == 0 else 1 - left)
            self.fouls.append((now, call, TEAMS[team] if team >= 0 else ""))
            if call == FREE_BALL:
                self.frees.append(now)
        if self.ticks == self._half:  # half time: ends change, the other team kicks off
            self.referee.swap()
            self.left_team = 1 - left
            self._place("KICKOFF", 0 if self.left_team != self._first else 1)
        elif call in (GOAL_LEFT, GOAL_RIGHT):
            self._place("KICKOFF", 0 if call == GOAL_LEFT else 1)
        elif call in VSSREF_FOULS:
            self._place(VSSREF_FOULS[call], self.referee.kicker)
        else:
            return
        self.poses, self.ball, self.ball_velocity = self.physics.state()

    def _ball_place(self, foul: str, kicker: int) -> tuple[float, float]:
        """Where the referee puts the ball for ``foul`` (field frame; ``kicker`` the side
        that takes it, 0 left, 1 right): the centre, the free ball's quadrant mark, the
        penalty mark before the other side's goal, beside the kicker's goal area."""
        cx, cy = CENTRE
        if foul == "FREE_BALL":
            bx, by = self.ball
            return (cx + (FREE_BALL_X if bx >= cx else -FREE_BALL_X),
                    cy + (FREE_BALL_Y if by >= cy else -FREE_BALL_Y))
        if foul == "KICKOFF":
            return cx, cy
        if foul == "PENALTY_KICK":
            x, y = cx + placement.PENALTY_X, cy
        else:  # a goal kick: the side the referee's goalkeeper would take, at random
            x, y = placement.goal_kick_ball(bool(self._coin.random() < 0.5))
        return (x, y) if kicker == 0 else (LENGTH - x, WIDTH - y)

    def _place(self, foul: str, kicker: int) -> None:
        """Both teams placed for ``foul`` (VSSRef's name; ``kicker`` the side that takes
        it, −1 none), each by its strategy where it gives a legal placement, by the
        referee's default else, then put down."""
        ball = self._ball_place(foul, kicker)
        placed: list[list[tuple[float, float, float]]] = [[], []]
        for side in ((kicker, 1 - kicker) if foul == "GOAL_KICK" else (0, 1)):
            team = self.left_team if side == 0 else 1 - self.left_team
            seen = ball if side == 0 else (LENGTH - ball[0], WIDTH - ball[1])
            ours = side == kicker
            poses = placement.own(self.teams[team], foul, ours, seen)
            if foul == "GOAL_KICK" and ours and poses is not None:
                upper = placement.keeper_side(poses)  # the ball to its goalkeeper's side
                if upper is not None and upper != (seen[1] >= CENTRE[1]):
                    moved = placement.goal_kick_ball(upper)
                    if placement.check(poses, foul, True, moved) is None:
                        seen = moved
                        ball = moved if side == 0 else (LENGTH - moved[0], WIDTH - moved[1])
                    else:
                        poses = None
            if poses is None:
                poses = self._default(foul, ours, seen, team, side)
            placed[side] = poses if side == 0 else mirror_poses(poses)
        team = -1 if kicker < 0 else (self.left_team if kicker == 0 else 1 - self.left_team)
        self.last_restart = (foul, team)
        self._restart(placed[0] + placed[1], ball)

    def _default(self, foul: str, ours: bool, ball, team: int, side: int) -> list:
        """The referee's placement of ``team`` (on ``side``) in its view: the goalkeeper's
        place to its goalkeeper (``Referee.goalkeeper``), the attacker's to the nearer of
        the other two to the ball (at a kick-off, the supporter's to the lower-numbered),
        the supporter's to the last. A kick-off is ``referee.kick_off``'s places (the
        kicker 0.1 m from the ball), the rest ``placement.default``'s."""
        if foul == "KICKOFF":
            keeper, first, second = kick_off(left_kicks=ours)[0][:3]
        else:
            keeper, first, second = placement.default(foul, ours, ball)
        k = self.referee.goalkeeper(team)
        a, b = [j for j in range(3) if j != k]
        if foul != "KICKOFF":  # the attacker's place (first) to the nearer of a and b
            now = self.poses[3 * team:3 * team + 3]
            if side == 1:
                now = mirror_poses(now)
            if math.dist(now[b][:2], ball) < math.dist(now[a][:2], ball):
                a, b = b, a
        out = [keeper, keeper, keeper]
        out[a], out[b] = first, second
        return out

    def result(self, wall: float = 0.0, ticks=None) -> MatchResult:
        """What happened so far; ``ticks`` the record kept (a TickRecord, or a list of
        (time, poses, ball, wheels, score) tuples)."""
        return MatchResult(self.config, list(self.score), list(self.goals), list(self.frees),
                           list(self.physics.contacts), list(self.distance),
                           self.slow * self.dt, wall, ticks or [], list(self.fouls))


def play(config: MatchConfig | None = None, *, robot: DiffDrive | None = None,
         record: bool = True, start=None) -> MatchResult:
    """Play a match; with ``record``, every tick is kept (``MatchResult.ticks``, a
    TickRecord: time, poses, ball, wheel commands, score). ``start`` = (poses, ball[, ball
    velocity]) sets up a scene in place of the kick-off (six poses, blue's first, in the
    field's frame; no jitter): a drill."""
    game = Game(config, robot=robot, start=start)
    ticks = TickRecord(game.config.ticks if record else 0)
    started = time.perf_counter()
    for _ in range(game.config.ticks):
        call = game.tick()
        if record:
            ticks.append(game.ticks * game.dt, game.poses, game.ball, game.commands,
                         game.score)
        game.settle(call)
    return game.result(time.perf_counter() - started, ticks if record else None)
