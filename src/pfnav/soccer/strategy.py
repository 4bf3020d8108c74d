"""Strategies: what a team does with a camera frame. The paper's "higher hierarchy control
instance" that sets each robot's intermediate goal above its fields.

A strategy is a class with this interface (see :class:`Strategy`), registered by name with
``@strategy("name")`` or given as ``module:Class``::

    class MyTeam:
        def __init__(self, rate_hz: float = 60.0, robot: DiffDrive | None = None): ...
        def reset(self) -> None: ...              # a kick-off or a free ball: a new play
        def act(self, frame: TeamFrame) -> list[tuple[float, float]]: ...
        def placement(self, foul, ours, ball): ...  # optional: where to stand at a restart

``act`` gets the frame as the team sees it, in its own view: its goal at x = 0, attacking
+x (the field turned half round for the team on the right; wheel speeds need no change).
It returns the (left, right) wheel speeds (m/s) of its three robots, in the order of
``frame.own``. It runs 60 times a second: keep it lean.

Built in: ``pfnav`` (roles, each driven by a :class:`pfnav.Navigator`; ``soccer/roles``),
``chaser`` (every robot straight at the ball, no fields: the naive baseline) and ``idle``
(robots that stand still, for drills).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple, Protocol

from pfnav.robot.drive import DiffDrive, held, wheels
from pfnav.units import wrap

Pose = tuple[float, float, float]
Point = tuple[float, float]


class TeamFrame(NamedTuple):
    """One camera frame as a team sees it (its own view; plain floats): the time (s), its
    robots' and the opponents' poses and velocities, the ball and its velocity, and the
    score (its own first).

    The team's own view is the field's frame (origin at a corner, metres, radians), turned
    half round for the team that defends the goal at x = LENGTH: its own goal is always
    at x = 0 and it attacks +x; y runs 0 to 1.3 m across; a heading θ is anticlockwise
    from +x, in [−π, π]. What it shows is the camera's (``soccer/camera``): the positions
    with their Gaussian noise (``noise_m``, per axis; headings exact) and ``delay_ticks``
    frames late; the velocities differenced from those frames, so (0, 0) for the first
    few frames after a restart. Field by field:

    | Field | Type | Unit | What |
    |-------|------|------|------|
    | `t` | float | s | the match's time at this tick (the frame shown may be older by the delay) |
    | `own` | list of 3 (x, y, θ) | m, m, rad | the team's robots, in the order ``act`` answers |
    | `opponents` | list of 3 (x, y, θ) | m, m, rad | the other team's robots |
    | `own_velocities` | list of 3 (vx, vy) | m/s | the team's robots' velocities, as `own` |
    | `opponent_velocities` | list of 3 (vx, vy) | m/s | the other team's robots' velocities |
    | `ball` | (x, y) | m | the ball's centre |
    | `ball_velocity` | (vx, vy) | m/s | the ball's velocity |
    | `score` | (int, int) | goals | the team's own score first, then the other's |
    """

    t: float
    own: list[Pose]
    opponents: list[Pose]
    own_velocities: list[Point]
    opponent_velocities: list[Point]
    ball: Point
    ball_velocity: Point
    score: tuple[int, int]


class Strategy(Protocol):
    """What a match asks of a strategy: ``reset`` and ``act``; the constructor it is made
    with is ``Cls(rate_hz, robot)`` (``soccer/teams.make``).

    - ``rate_hz``: the frames a second ``act`` is called at (60 in the league, 40 in the
      environments, the match's ``--rate``); a strategy that keeps time counts frames.
    - ``robot``: the :class:`~pfnav.robot.drive.DiffDrive` every robot of the match is
      (its size, wheel track, top wheel speed and acceleration), ``None`` for the default.

    A match calls ``reset()`` after each restart (a kick-off, a foul: the robots were
    carried, not driven), then ``act(frame)`` once a tick for as long as play goes on. The
    same instance plays a whole match, both halves; it is never shared between matches.

    Optional, ``placement(foul, ours, ball)``: where the team's robots stand at a restart,
    asked before it (``soccer/placement``; pfnav's referee and ``pfnav vss --referee``
    ask the same). ``foul`` is VSSRef's name (``"KICKOFF"``, ``"FREE_BALL"``,
    ``"PENALTY_KICK"``, ``"GOAL_KICK"``; ``"FREE_KICK"`` from the league's referee only),
    ``ours`` whether the team takes the kick, ``ball`` where the referee puts the ball (in
    the team's view). It returns three (x, y, θ) in the order of ``frame.own``, or None for
    the referee's default. A placement that ``placement.check`` finds illegal (outside the
    field, robots overlapping or on the ball, more than one in its own goal area, any in
    the opponent's, too near the ball when not taking the kick, on the wrong half at a
    kick-off or a penalty), or one that raises, is put on the default
    (``placement.default``, the goalkeeper's place to the robot longest in the goal area).
    A strategy without it always gets the default.
    """

    def reset(self) -> None:
        """A kick-off or a free ball: forget the play so far."""

    def act(self, frame: TeamFrame) -> list[tuple[float, float]]:
        """The (left, right) wheel speeds of each own robot (m/s, in the team's view, which
        leaves them as they are), in the order of ``frame.own``: three pairs of finite
        numbers, or the match stops with an error naming the team. The physics holds each
        wheel to the robot's top speed and acceleration."""


STRATEGIES: dict[str, Callable[..., Strategy]] = {}


def strategy(name: str):
    """Register a strategy class under ``name``."""
    def register(cls):
        STRATEGIES[name] = cls
        return cls
    return register


def drive_at(pose: Pose, target: Point, speed: float, robot: DiffDrive,
             gain: float = 10.0) -> tuple[float, float]:
    """Wheel speeds that head straight for ``target`` at ``speed`` with either face: ω the
    heading error times ``gain``, v the speed times its cosine; both wheels held to the
    top speed (``held``: a turn while at full speed asks one wheel for more)."""
    x, y, theta = pose
    error = wrap(math.atan2(target[1] - y, target[0] - x) - theta)
    forward = abs(error) <= 0.5 * math.pi
    e = error if forward else wrap(error - math.pi)
    top = 2.0 * robot.max_speed / robot.track
    omega = gain * e
    omega = omega if omega < top else top  # min(top, ω), max(−top, ω), written out
    omega = omega if omega > -top else -top
    c = math.cos(e)
    v = speed * (c if c > 0.0 else 0.0) * (1.0 if forward else -1.0)  # max(0, cos e)
    left, right = wheels(v, omega, robot.track)
    return held(left, right, robot.max_speed)


@strategy("chaser")
class Chaser:
    """Every robot drives straight at the ball at full speed: no fields, no roles."""

    def __init__(self, rate_hz: float = 60.0, robot: DiffDrive | None = None):
        self.robot = DiffDrive() if robot is None else robot

    def reset(self) -> None:
        """Nothing is kept."""

    def act(self, frame: TeamFrame) -> list[tuple[float, float]]:
        """Each robot at the ball."""
        top = self.robot.max_speed
        return [drive_at(pose, frame.ball, top, self.robot) for pose in frame.own]


@strategy("idle")
class Idle:
    """Every robot stands still: a sparring partner for drills and tests."""

    def __init__(self, rate_hz: float = 60.0, robot: DiffDrive | None = None):
        pass

    def reset(self) -> None:
        """Nothing is kept."""

    def act(self, frame: TeamFrame) -> list[tuple[float, float]]:
        """No wheel turns."""
        return [(0.0, 0.0)] * len(frame.own)
