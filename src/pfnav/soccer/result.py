"""What a match is and what it gives back: its config (``MatchConfig``), what happened
(``MatchResult``, its report) and every tick, kept compactly (``TickRecord``). The match
itself is ``soccer/match``, which these are importable from as before.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field

import numpy as np

from pfnav import checks
from pfnav.soccer.record import report_text
from pfnav.soccer.recordcheck import FOUL_KINDS

TEAMS = ("blue", "yellow")

#: A match's length at most (s): an hour of play, 216,000 ticks at 60 Hz.
MAX_SECONDS = 3600.0
#: A match's ticks at most, whatever its rate: an hour at 60 Hz (a record of them all
#: takes about 60 MB, ``TickRecord``).
MAX_TICKS = 216_000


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
    times, the robot–robot contacts (tick, a, b, at fault: a robot or −1 for both, begun
    away from the ball: ``physics.Physics.contacts``), the distance each robot ran (m),
    the time the ball was slower than the referee's stuck speed (s), how fast it ran
    (``wall_s``, not part of the record), and the fouls the referee called (time, kind:
    ``FOUL_KINDS``, the team that takes the kick or "")."""

    config: MatchConfig
    score: list[int]
    goals: list[tuple[float, str]]
    free_balls: list[float]
    contacts: list[tuple[int, int, int, int, bool]]
    distance_m: list[float]
    ball_stuck_s: float
    wall_s: float = 0.0
    ticks: Sequence[tuple] = field(default_factory=list, repr=False)
    fouls: list[tuple[float, str, str]] = field(default_factory=list)

    @property
    def time_s(self) -> float:
        """Match time played (s)."""
        return self.config.ticks / self.config.rate_hz

    @property
    def real_time_factor(self) -> float:
        """Match time over the wall time it took."""
        return self.time_s / self.wall_s if self.wall_s > 0.0 else math.inf

    def caused(self, team: int, *, away: bool = False) -> int:
        """Contacts a team's robots drove into (both at fault counts for each); with
        ``away``, only those that began away from the ball (both robots' centres farther
        than ``physics.AWAY_FROM_BALL_M`` from the ball's)."""
        span = range(3 * team, 3 * team + 3)
        return sum(1 for c in self.contacts if (c[4] or not away) and (c[3] in span or (
            c[3] == -1 and (c[1] in span or c[2] in span))))

    def caused_away(self, team: int) -> int:
        """``caused(team, away=True)``: the touches away from the ball a team's robots
        drove into, what its navigation controls (issue 30 item 7)."""
        return self.caused(team, away=True)

    def committed(self, team: int) -> int:
        """Fouls a team committed: the penalty kicks and goal kicks the other team takes
        (a free ball is nobody's)."""
        other = TEAMS[1 - team]
        return sum(1 for _, kind, by in self.fouls if by == other)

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
            "fouls": [{"t": round(t, 4), "kind": kind, "team": team}
                      for t, kind, team in self.fouls],
            "fouls_by_kind": {kind: sum(1 for f in self.fouls if f[1] == kind)
                              for kind in FOUL_KINDS},
            "fouls_committed": {"blue": self.committed(0), "yellow": self.committed(1)},
            "contacts": {  # who drove into whom: the three parts add up to the total
                "total": len(self.contacts),
                "blue_drove_into": sum(1 for c in self.contacts if 0 <= c[3] < 3),
                "yellow_drove_into": sum(1 for c in self.contacts if c[3] >= 3),
                "both_at_fault": sum(1 for c in self.contacts if c[3] == -1),
                "blue_caused": self.caused(0), "yellow_caused": self.caused(1),
                "blue_per_minute": round(self.per_minute(0), 3),
                "yellow_per_minute": round(self.per_minute(1), 3),
                # begun away from the ball, and each team's of those (both for each)
                "away_from_ball": sum(1 for c in self.contacts if c[4]),
                "blue_caused_away": self.caused_away(0),
                "yellow_caused_away": self.caused_away(1),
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
