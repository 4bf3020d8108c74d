"""The closed loop: sense, ``Navigator.step``, move the robot by the exact arc, judge.

A run of a scenario at a frame rate: each tick the Navigator sees the robot's pose, the
ball and the other robots, its wheel speeds move the robot for one frame (``drive.arc``),
and the run ends when the ball touches the robot's footprint (``reached``), the footprint
overlaps a robot or leaves the field (``collision``), the robot has made no progress for
the Navigator's ``stuck_s`` (``local_minimum``), or the time is up (``timeout``). The
other robots may move at constant velocities, bouncing off the field's edges.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from pfnav import checks
from pfnav.errors import ScenarioError
from pfnav.robot.drive import DiffDrive, arc
from pfnav.robot.navigator import Navigator
from pfnav.robot.scene import Robots, roll
from pfnav.robot.settings import Settings, from_mapping
from pfnav.scenarios import limits
from pfnav.units import to_degrees, wrap

#: IEEE VSSS: a golf ball.
BALL_RADIUS = 0.0215


class RunOutcome(str, Enum):
    """How a simulated run ended. Only ``reached`` is a success."""

    REACHED = "reached"
    COLLISION = "collision"
    LOCAL_MINIMUM = "local_minimum"
    TIMEOUT = "timeout"

    def __str__(self) -> str:
        return self.value


@dataclass(frozen=True, eq=False)
class Run:
    """A simulated run: how it ended, and every tick (time, pose, wheels, obstacles).

    The ticks are kept as arrays, a few dozen bytes a tick; still obstacles once, seen
    through a read-only (T, M, 2) view that takes no memory a tick.
    """

    scenario: str
    outcome: RunOutcome
    rate_hz: float
    times: np.ndarray  # (T,) s
    poses: np.ndarray  # (T, 3): x, y, θ (rad)
    wheels: np.ndarray  # (T, 2): left, right (m/s), the command given at that tick
    obstacles: np.ndarray  # (T, M, 2)
    balls: np.ndarray  # (T, 2)
    min_clearance: float | None
    collisions: int
    #: |the direction of travel at the ball − the approach asked|, degrees; None without
    #: an approach direction or when the ball was not reached.
    arrival_heading_error: float | None = None
    diagnostics: dict = field(default_factory=dict)

    @property
    def ticks(self) -> int:
        """Frames run."""
        return len(self.times) - 1

    @property
    def time(self) -> float:
        """Seconds run."""
        return float(self.times[-1])

    def summary(self) -> str:
        """One line for a person."""
        x, y, th = self.poses[-1]
        clearance = ("" if self.min_clearance is None
                     else f", min clearance {self.min_clearance:.3f} m")
        return (f"{self.scenario}: {self.outcome.value.replace('_', ' ')} after "
                f"{self.time:.2f} s ({self.ticks} frames at {self.rate_hz:g} Hz){clearance}, "
                f"final ({x:.4f}, {y:.4f}, {to_degrees(th):.1f}°)")

    def to_dict(self, include_ticks: bool = True) -> dict:
        """JSON-ready, angles in degrees."""
        out: dict[str, object] = {
            "scenario": self.scenario,
            "outcome": self.outcome.value,
            "time_s": self.time,
            "ticks": self.ticks,
            "rate_hz": self.rate_hz,
            "collisions": self.collisions,
            "min_clearance_m": self.min_clearance,
            "arrival_heading_error_deg": self.arrival_heading_error,
        }
        if include_ticks:
            out["per_tick"] = list(self.iter_ticks())
        return out

    def iter_ticks(self):
        """Each tick as the JSON's mapping (``to_dict``'s ``per_tick``), one at a time, so
        that a long run is written out without a list of them all."""
        for t, p, w, o, b in zip(self.times, self.poses, self.wheels, self.obstacles,
                                 self.balls):
            yield {"t": float(t), "robot": [float(p[0]), float(p[1]), to_degrees(float(p[2]))],
                   "wheels": [float(w[0]), float(w[1])],
                   "obstacles": o.tolist(), "ball": [float(b[0]), float(b[1])]}


def ball_gap(x: float, y: float, c: float, s: float, half: float, bx: float,
              by: float) -> float:
    """The gap between the robot's square (centre (x, y), heading (c, s), half side) and
    the ball's disc."""
    vx, vy = bx - x, by - y
    lx = abs(c * vx + s * vy) - half
    ly = abs(-s * vx + c * vy) - half
    outside = math.hypot(max(lx, 0.0), max(ly, 0.0))
    return outside + min(max(lx, ly), 0.0) - BALL_RADIUS


#: The potential's settings a scenario sets itself, and the keys it sets them by.
_FROM_SCENARIO = {"potential.xi": "params.xi", "potential.eta": "params.eta",
                  "potential.d0": "params.d0", "potential.walls": "field.walls",
                  "potential.barrier": "barrier"}


def navigator_settings(scenario) -> Settings:
    """The Navigator's settings for a scenario: its Table I, walls and barrier, and its
    ``navigator:`` section (``robot/settings.py``), which may not set those again."""
    p = scenario.params
    section: dict = {}
    for group, name, value in scenario.navigator:
        section.setdefault(group, {})[name] = value
    base = {"potential": {"xi": p.xi, "eta": p.eta, "d0": p.d0,
                          "walls": scenario.walls is not None, "barrier": scenario.barrier}}
    return from_mapping(section, source=scenario.source, fixed=_FROM_SCENARIO, base=base)


def simulate(scenario, navigator: Navigator | None = None, *, rate_hz: float | None = None,
             seconds: float | None = None, obstacle_velocities=None) -> Run:
    """Run the closed loop on a scenario: its start, ball, obstacles, field and motion.

    The other robots move at the scenario's ``obstacle_velocities`` (or the ones given
    here, (M, 2)) and the ball at its ``goal_velocity``, slowing by ``goal_deceleration``;
    both bounce off the field's edges. The Navigator sees each frame as a camera would:
    with ``sim.noise_m`` of Gaussian noise on every position (seeded by the scenario's
    ``seed``) and ``sim.delay_ticks`` frames late; it is told the velocities as they are.
    ``rate_hz`` and ``seconds`` default to ``sim.rate_hz`` and ``sim.time_limit_s``;
    ``navigator`` to one with the scenario's robot, Table I, walls and barrier and its
    ``navigator:`` section (``navigator_settings``; a bad key or value there is a ScenarioError
    naming the file and the key, before the run starts). A run whose ticks times
    the robots on the field passes ``limits.MAX_SIM_ROBOT_TICKS`` is refused before it
    starts (a ScenarioError naming the keys).
    """
    sim = scenario.sim
    rate_key, time_key = "sim.rate_hz", "sim.time_limit_s"
    if rate_hz is not None:
        rate_hz, rate_key = checks.number(rate_hz, "--rate", ge=limits.MIN_SIM_RATE_HZ,
                                          le=limits.MAX_SIM_RATE_HZ), "--rate"
    else:
        rate_hz = sim.rate_hz
    if seconds is not None:
        seconds, time_key = checks.number(seconds, "--seconds", gt=0.0,
                                          le=limits.MAX_SIM_SECONDS), "--seconds"
    else:
        seconds = sim.time_limit_s
    ticks = int(math.ceil(seconds * rate_hz))
    limits.check_run_size(ticks, len(scenario.obstacles), rate_key, time_key,
                          scenario.source)
    nav = navigator or Navigator(
        DiffDrive(size=scenario.robot_size, track=scenario.wheel_track,
                  max_speed=scenario.max_speed, max_accel=scenario.max_accel),
        rate_hz, field_size=scenario.field_size, **navigator_settings(scenario).groups())
    if abs(nav.rate_hz - rate_hz) > 1e-9:
        raise ScenarioError(f"the Navigator runs at {nav.rate_hz:g} Hz, the run at "
                            f"{rate_hz:g} Hz", key="--rate")
    nav.reset()
    robot = nav.robot
    dt = 1.0 / rate_hz
    others = Robots(scenario, obstacle_velocities)
    world, centers, speeds, moving = others.world, others.centers, others.speeds, others.moving
    length, width = scenario.field_size
    bx, by = scenario.goal
    bvx, bvy = scenario.goal_velocity or (0.0, 0.0)
    rolling = scenario.goal_velocity is not None
    rng = np.random.default_rng(scenario.seed)
    noise = sim.noise_m
    x, y, th = scenario.start
    # What the camera saw, oldest first. A centres array is never changed once made (a
    # moving robot's are made anew each tick), so the frames share them uncopied.
    frames = [((x, y, th), centers, (bx, by))]
    # Every tick, in arrays made once (pages a run ends before are never touched); the
    # obstacles a tick only when they move, else the one array seen at every tick.
    poses = np.empty((ticks + 1, 3))
    commands = np.empty((ticks + 1, 2))
    balls = np.empty((ticks + 1, 2))
    seen = np.empty((ticks + 1, *centers.shape)) if moving else None
    poses[0] = x, y, th
    balls[0] = bx, by
    if seen is not None:
        seen[0] = centers
    k = 0
    outcome = RunOutcome.TIMEOUT
    heading_error: float | None = None
    collisions = 0
    best = math.inf
    for k in range(1, ticks + 1):
        (sx, sy, sth), scentres, (sbx, sby) = frames[max(0, len(frames) - 1 - sim.delay_ticks)]
        if noise > 0.0:
            jitter = rng.normal(0.0, noise, 4 + scentres.size)
            sx, sy, sbx, sby = sx + jitter[0], sy + jitter[1], sbx + jitter[2], sby + jitter[3]
            scentres = scentres + jitter[4:].reshape(scentres.shape)
        cmd = nav.step((sx, sy, sth), (sbx, sby), scentres,
                       obstacle_velocities=speeds if moving else None,
                       goal_velocity=(bvx, bvy) if rolling else None,
                       approach=scenario.approach)
        commands[k - 1] = cmd.left, cmd.right
        x, y, th = arc(x, y, th, cmd.left, cmd.right, robot.track, dt)
        if moving:
            others.move(dt)
            world, centers = others.world, others.centers
        if rolling:
            bx, by, bvx, bvy = roll(bx, by, bvx, bvy, scenario.goal_deceleration, dt,
                                     length, width)
        frames.append(((x, y, th), centers, (bx, by)))
        if len(frames) > sim.delay_ticks + 1:
            frames.pop(0)
        poses[k] = x, y, th
        balls[k] = bx, by
        if seen is not None:
            seen[k] = centers
        if len(world.obstacles):
            best = min(best, float(world.clearance(np.array([x, y, th]))))
        if world.collision((x, y, th)) is not None:
            collisions += 1
            outcome = RunOutcome.COLLISION
            break
        if ball_gap(x, y, math.cos(th), math.sin(th), robot.half, bx, by) <= 0.0:
            outcome = RunOutcome.REACHED
            if scenario.approach is not None:  # the way it moved when it met the ball
                moving_dir = th if cmd.left + cmd.right >= 0.0 else th + math.pi
                heading_error = abs(math.degrees(wrap(moving_dir - scenario.approach)))
            break
        if nav.trapped:
            outcome = RunOutcome.LOCAL_MINIMUM
            break
    n = k + 1  # ticks recorded, the start's included
    commands[n - 1] = commands[n - 2] if n > 1 else (0.0, 0.0)
    if seen is None:
        seen = np.broadcast_to(centers, (n, *centers.shape))
    return Run(
        scenario=scenario.name, outcome=outcome, rate_hz=rate_hz,
        times=np.arange(n, dtype=float) * dt, poses=poses[:n], wheels=commands[:n],
        obstacles=seen[:n], balls=balls[:n], min_clearance=None if math.isinf(best) else best,
        collisions=collisions, arrival_heading_error=heading_error)
