"""A 3 v 3 match: the physics, the camera, the referee and two strategies, tick by tick.

Blue's robots are 0–2 and yellow's 3–5 everywhere (the physics, the record). Blue defends
the goal at x = 0 unless ``blue_left`` is False. Each team sees the camera's frame in its
own view (``strategy.TeamFrame``). The seed draws the camera's noise and a small jitter of
the places at each restart (±1 cm, ±0.2 rad), so that two seeds give two matches; the same
seed gives the same match, to the bit.
"""

from __future__ import annotations

import math
import operator
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field

import numpy as np

from pfnav import checks
from pfnav.errors import cut
from pfnav.robot.drive import DiffDrive
from pfnav.soccer.camera import Camera
from pfnav.soccer.field import LENGTH, WIDTH, mirror_poses
from pfnav.soccer.physics import Physics
from pfnav.soccer.record import report_text
from pfnav.soccer.referee import FREE_BALL, GOAL_LEFT, GOAL_RIGHT, Referee, free_ball, kick_off
from pfnav.soccer.strategy import TeamFrame
from pfnav.soccer.teams import make

TEAMS = ("blue", "yellow")
#: A match's length at most (s): an hour of play, 216,000 ticks at 60 Hz.
MAX_SECONDS = 3600.0
#: A match's ticks at most, whatever its rate: an hour at 60 Hz (a record of them all
#: takes about 60 MB, ``TickRecord``).
MAX_TICKS = 216_000
JITTER_M = 0.01
JITTER_RAD = 0.2


@dataclass(frozen=True)
class MatchConfig:
    """A match: its length, seed, the two strategies (registered names or module:Class),
    the camera's noise (m) and delay (frames), one or two periods, and which end blue
    defends."""

    seconds: float = 60.0
    seed: int = 0
    blue: str = "pfnav"
    yellow: str = "chaser"
    rate_hz: float = 60.0
    noise_m: float = 0.0
    delay_ticks: int = 0
    periods: int = 1
    blue_left: bool = True
    substeps: int = 4

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "seconds", checks.number(self.seconds, "seconds", gt=0.0, le=MAX_SECONDS))
        set_(self, "seed", checks.integer(self.seed, "seed", ge=0, le=2**63 - 1))
        set_(self, "rate_hz", checks.number(self.rate_hz, "rate_hz", ge=10.0, le=1000.0))
        set_(self, "noise_m", checks.number(self.noise_m, "noise_m", ge=0.0, le=0.1))
        set_(self, "delay_ticks", checks.integer(self.delay_ticks, "delay_ticks", ge=0,
                                                 le=60))
        set_(self, "periods", checks.integer(self.periods, "periods", ge=1, le=2))
        set_(self, "substeps", checks.integer(self.substeps, "substeps", ge=1, le=20))
        for key in ("blue", "yellow"):
            if not isinstance(getattr(self, key), str):
                raise checks.ScenarioError("expected a strategy name or module:Class", key=key)

    @property
    def ticks(self) -> int:
        """Ticks in the match."""
        return max(1, int(round(self.seconds * self.rate_hz)))


@dataclass
class MatchResult:
    """What happened: the score (blue, yellow), the goals (time, team), the free balls'
    times, the robot–robot contacts (tick, a, b, at fault: a robot or −1 for both), the
    distance each robot ran (m), the time the ball was slower than the referee's stuck
    speed (s), and how fast it ran (``wall_s``, not part of the record)."""

    config: MatchConfig
    score: list[int]
    goals: list[tuple[float, str]]
    free_balls: list[float]
    contacts: list[tuple[int, int, int, int]]
    distance_m: list[float]
    ball_stuck_s: float
    wall_s: float = 0.0
    ticks: Sequence[tuple] = field(default_factory=list, repr=False)

    @property
    def time_s(self) -> float:
        """Match time played (s)."""
        return self.config.ticks / self.config.rate_hz

    @property
    def real_time_factor(self) -> float:
        """Match time over the wall time it took."""
        return self.time_s / self.wall_s if self.wall_s > 0.0 else math.inf

    def caused(self, team: int) -> int:
        """Contacts a team's robots drove into (both at fault counts for each)."""
        span = range(3 * team, 3 * team + 3)
        return sum(1 for c in self.contacts if c[3] in span or (c[3] == -1 and (
            c[1] in span or c[2] in span)))

    def per_minute(self, team: int) -> float:
        """``caused(team)`` a minute of play."""
        return self.caused(team) * 60.0 / self.time_s

    def report(self, timing: bool = True) -> dict:
        """The report as a mapping (the JSON's); without ``timing``, nothing that depends
        on the machine (the record's, equal byte for byte for a seed)."""
        c = self.config
        out = {
            "blue": c.blue, "yellow": c.yellow, "seed": c.seed, "seconds": self.time_s,
            "rate_hz": c.rate_hz, "noise_m": c.noise_m, "delay_ticks": c.delay_ticks,
            "periods": c.periods, "blue_left": c.blue_left,
            "score": {"blue": self.score[0], "yellow": self.score[1]},
            "goals": [{"t": round(t, 4), "team": team} for t, team in self.goals],
            "free_balls": [round(t, 4) for t in self.free_balls],
            "contacts": {  # who drove into whom: the three parts add up to the total
                "total": len(self.contacts),
                "blue_drove_into": sum(1 for c in self.contacts if 0 <= c[3] < 3),
                "yellow_drove_into": sum(1 for c in self.contacts if c[3] >= 3),
                "both_at_fault": sum(1 for c in self.contacts if c[3] == -1),
                "blue_caused": self.caused(0), "yellow_caused": self.caused(1),
                "blue_per_minute": round(self.per_minute(0), 3),
                "yellow_per_minute": round(self.per_minute(1), 3),
            },
            "ball_stuck_s": round(self.ball_stuck_s, 4),
            "distance_m": {TEAMS[k // 3] + str(k % 3): round(d, 4)
                           for k, d in enumerate(self.distance_m)},
        }
        if timing:
            out["wall_s"] = round(self.wall_s, 4)
            out["real_time_factor"] = round(self.real_time_factor, 2)
        return out

    def summary(self) -> str:
        """A few lines for the terminal: the report as ``record.report_text`` writes it
        (``pfnav replay`` prints a record's the same way)."""
        return report_text(self.report())

    def to_dict(self) -> dict:
        """The report, with the config."""
        out = self.report()
        out["config"] = asdict(self.config)
        return out


class TickRecord(Sequence):
    """Every tick of a match, kept compactly: arrays of times (T,), poses (T, 6, 3), balls
    (T, 2), wheel commands (T, 6, 2) and scores (T, 2), 280 bytes a tick, made once for
    ``capacity`` ticks. Read as a sequence of (time, poses, ball, wheels, score) tuples of
    plain floats, as ``write_record`` does."""

    def __init__(self, capacity: int):
        self.times = np.empty(capacity)
        self.poses = np.empty((capacity, 6, 3))
        self.balls = np.empty((capacity, 2))
        self.wheels = np.empty((capacity, 6, 2))
        self.scores = np.empty((capacity, 2), dtype=np.int64)
        self._n = 0

    def append(self, t: float, poses, ball, wheels, score) -> None:
        """Keep one more tick (a PfnavError past the capacity)."""
        k = self._n
        if k >= len(self.times):
            raise checks.ScenarioError(f"a record of {len(self.times):,} ticks is full")
        self.times[k] = t
        self.poses[k] = poses
        self.balls[k] = ball
        self.wheels[k] = wheels
        self.scores[k] = score
        self._n = k + 1

    @property
    def nbytes(self) -> int:
        """Bytes the arrays hold (for all the capacity, used or not)."""
        return sum(a.nbytes for a in (self.times, self.poses, self.balls, self.wheels,
                                      self.scores))

    def __len__(self) -> int:
        return self._n

    def _tick(self, k: int) -> tuple:
        return (float(self.times[k]), [tuple(p) for p in self.poses[k].tolist()],
                tuple(self.balls[k].tolist()), [tuple(w) for w in self.wheels[k].tolist()],
                tuple(self.scores[k].tolist()))

    def __getitem__(self, index):
        if isinstance(index, slice):
            return [self._tick(k) for k in range(*index.indices(self._n))]
        k = operator.index(index)
        if k < 0:
            k += self._n
        if not 0 <= k < self._n:
            raise IndexError("tick index out of range")
        return self._tick(k)

    def __iter__(self):
        return (self._tick(k) for k in range(self._n))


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
        seeds = np.random.SeedSequence(c.seed).spawn(2)
        self._jitter = np.random.default_rng(seeds[0])
        self.camera = Camera(c.rate_hz, c.noise_m, c.delay_ticks,
                             seed=int(seeds[1].generate_state(1)[0]))
        self.physics = Physics(robot, c.rate_hz, substeps=c.substeps,
                               first=(0, 1, 2) if c.blue_left else (3, 4, 5))
        self.referee = Referee(c.rate_hz)
        self.dt = 1.0 / c.rate_hz
        self.left_team = 0 if c.blue_left else 1
        self.score = [0, 0]
        self.goals: list[tuple[float, str]] = []
        self.frees: list[float] = []
        self.distance = [0.0] * 6
        self.slow = 0
        self.ticks = 0
        self._half = c.ticks // 2 if c.periods == 2 else -1
        if start is None:
            self._restart(*kick_off(left_kicks=True))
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
            wheels = self.teams[team].act(frame)
            try:  # one cheap check of the three commands: never a NaN into the physics
                given_wheels = np.asarray(wheels, dtype=float)
                good = given_wheels.shape == (3, 2) and bool(np.isfinite(given_wheels).all())
            except (TypeError, ValueError):
                good = False
            if not good:
                raise self._bad_wheels(team, wheels)
            commands.extend(map(tuple, given_wheels.tolist()))
        if given:
            for k, w in given.items():
                commands[k] = (float(w[0]), float(w[1]))
        physics = self.physics
        physics.step(commands)
        self.commands = commands
        last = self.poses
        poses, ball, ball_v = self.poses, self.ball, self.ball_velocity = physics.state()
        for k in range(6):
            self.distance[k] += math.hypot(poses[k][0] - last[k][0],
                                           poses[k][1] - last[k][1])
        if ball_v[0] * ball_v[0] + ball_v[1] * ball_v[1] < self.referee.stuck_speed ** 2:
            self.slow += 1
        self.ticks += 1
        return self.referee.judge(ball, ball_v)

    def _bad_wheels(self, team: int, wheels) -> checks.ScenarioError:
        """The error for a team's ``act()`` that did not give 3 pairs of finite wheel speeds:
        it names the strategy and the first robot whose pair is wrong."""
        spec = self.config.blue if team == 0 else self.config.yellow
        what = f"the strategy '{cut(spec, 80)}'"
        try:
            count = len(wheels)
        except TypeError:
            count = -1
        if count != 3 or isinstance(wheels, (str, bytes)):
            got = f"{count} commands" if count >= 0 and not isinstance(wheels, (str, bytes)) \
                else checks.show(wheels)
            return checks.ScenarioError(f"{what}: act() returned {got} for 3 robots; expected "
                                        "3 pairs of wheel speeds (m/s)", key=TEAMS[team])
        for k, pair in enumerate(wheels):
            try:
                left, right = (float(v) for v in pair)
                if math.isfinite(left) and math.isfinite(right):
                    continue
            except (TypeError, ValueError):
                pass
            return checks.ScenarioError(f"{what}: act() gave robot {TEAMS[team]}{k} the wheel "
                                        f"speeds {checks.show(pair)}; expected 2 finite "
                                        "numbers (m/s)", key=TEAMS[team])
        return checks.ScenarioError(f"{what}: act() returned {checks.show(wheels)}; "
                                    "expected 3 pairs of finite wheel speeds (m/s)",
                                    key=TEAMS[team])

    def settle(self, call: str | None) -> None:
        """Act on the referee's call (and half time): the score, a kick-off, a free ball."""
        now = self.ticks * self.dt
        left = self.left_team
        if call in (GOAL_LEFT, GOAL_RIGHT):
            # The team defending the goal the ball is in concedes, and kicks off.
            scorer = (1 - left) if call == GOAL_LEFT else left
            self.score[scorer] += 1
            self.goals.append((now, TEAMS[scorer]))
            self._restart(*kick_off(left_kicks=(call == GOAL_LEFT)))
        elif call == FREE_BALL:
            self.frees.append(now)
            poses = self.poses
            placed, spot = free_ball(poses if left == 0 else poses[3:] + poses[:3], self.ball)
            self._restart(placed, spot)
        elif self.ticks == self._half:  # half time: the other team kicks off
            self._restart(*kick_off(left_kicks=False))
        else:
            return
        self.poses, self.ball, self.ball_velocity = self.physics.state()

    def result(self, wall: float = 0.0, ticks=None) -> MatchResult:
        """What happened so far; ``ticks`` the record kept (a TickRecord, or a list of
        (time, poses, ball, wheels, score) tuples)."""
        return MatchResult(self.config, list(self.score), list(self.goals), list(self.frees),
                           list(self.physics.contacts), list(self.distance),
                           self.slow * self.dt, wall, ticks or [])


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
