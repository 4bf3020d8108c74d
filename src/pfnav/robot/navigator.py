"""The Navigator: the paper's field, evaluated at the robot's pose once a camera frame,
turned into wheel speeds for a differential-drive robot.

Each :meth:`Navigator.step` is six short steps, each in the module that holds its part:

1. **Where to go**: the ball, or where a rolling one can be met
   (``frame.inputs``); with an approach direction, the one the walls allow nearest it
   (``univector.Fit``). Held (no net progress over ``stuck_s``): the approach's retry,
   else an escape by the higher layer's plan among robots standing still
   (``robot/escape.py``), else ``trapped``.
2. **Which direction**: the escape path while there is one; else the field's
   (``robot/field.py``: the other robots where they will be, the point a few steps of
   eq. (6) ahead) or, with an approach direction, the approach method's
   (``robot/approach.py``: staged, univector or the paper's ditch).
3. **The dodge** (``robot/dodge.py``): out of the way of a robot that will run into ours.
4. **Heading control with two faces** and 5. **the speed** (``robot/control.py``):
   ω = k e, backwards past 90° with a hysteresis; the cruising speed × cos e, slower near
   the ball, on an approach, on an escape path and among the robots.
6. **The window and the limits**: the dynamic window (``robot/safety.py``), given the
   robots' velocities, then wheel speeds at most ``max_speed``, changed by at most
   ``max_accel · dt`` a tick (``drive.limit``).

Everything is checked at construction, a frame's inputs cheaply (``robot/frame.py``); a
step is then plain float arithmetic on them and two compiled calls (the look-ahead and
the window; ``engine="reference"`` runs their Python), no objects made per obstacle, and
deterministic: the same inputs in the same order give the same commands. What it keeps
between ticks is the last command, the face it drives with, whether it is lined up
behind the ball (its approach method's), a progress window, and (for the viewer, never
read back) the last step's goal, approach and direction (``aim``). Every per-tick
threshold is a named constant with its unit in the module of its step.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, cast

from pfnav import checks
from pfnav.errors import ScenarioError
from pfnav.planners.engine import check_engine
from pfnav.planners.step import Progress, ProgressWindow
from pfnav.robot import approach as approaches
from pfnav.robot import frame
from pfnav.robot.approach import BALL_RADIUS, ApproachMethod
from pfnav.robot.control import Steering
from pfnav.robot.dodge import way_out
from pfnav.robot.drive import DiffDrive, limit, wheels
from pfnav.robot.escape import EscapePath
from pfnav.robot.field import Field
from pfnav.robot.safety import Window
from pfnav.robot.settings import (
    APPROACHES,  # noqa: F401 (re-exported: it was defined here)
    FLAT,
    GROUPS,
    Approach,
    Control,
    Escape,
    Potential,
    Prediction,
    Safety,
    Settings,
)
from pfnav.robot.univector import Fit
from pfnav.units import wrap

#: Escapes by the higher layer's plan at most, in one run.
MAX_ESCAPES = 3
#: Other robots slower than this (m/s, each velocity component) count as standing still:
#: an escape is planned among them, and the dodge leaves them to the field.
ROBOT_STILL = 0.05
#: The name it had (``ROBOT_STILL``).
STILL = ROBOT_STILL


@dataclass(frozen=True)
class WheelCommand:
    """Wheel speeds, m/s: positive drives the robot forward along its heading."""

    left: float
    right: float


class Navigator:
    """Drives a differential-drive robot to a ball, called once a camera frame.

    ``robot`` is a :class:`DiffDrive`; ``rate_hz`` the frame rate (60 in the league);
    ``field_size`` the field's (length, width) as in a scenario; ``engine`` the compiled
    kernels (``"auto"``) or their references (``"reference"``). The rest are six groups of
    settings (``robot/settings.py``, each a frozen dataclass checked at construction, its
    table of settings in its docstring): ``potential`` (:class:`Potential`: ξ, η, d0, the
    barrier, the walls, the look-ahead), ``control`` (:class:`Control`: cruise, turn gain,
    braking), ``prediction`` (:class:`Prediction`: the other robots' paths), ``safety``
    (:class:`Safety`: the dynamic window), ``approach`` (:class:`Approach`: the method and
    its settings) and ``escape`` (:class:`Escape`: the higher layer's plan, the dodge).
    Three shortcuts: ``approach="univector"`` is ``Approach(method="univector")``,
    ``safety=False`` is ``Safety(enabled=False)``, ``escape=False`` ``Escape(plan=False)``.
    ``nav.settings`` holds the groups (:class:`Settings`).

    Only the paper's field (``method="paper"``) drives a Navigator: the other methods
    plan whole paths.
    """

    def __init__(self, robot: DiffDrive | None = None, rate_hz: float = 60.0,
                 method: str = "paper", *, field_size: tuple[float, float] = (1.5, 1.3),
                 potential: Potential | None = None, control: Control | None = None,
                 prediction: Prediction | None = None, safety: Safety | bool | None = None,
                 approach: Approach | str | None = None, escape: Escape | bool | None = None,
                 engine: str = "auto", **moved):
        if moved:  # a flat keyword of the Navigator before its groups
            name = next(iter(moved))
            if name not in FLAT:
                raise TypeError(f"Navigator() got an unexpected keyword argument '{name}'")
            group, field = FLAT[name]
            raise TypeError(f"Navigator(): '{name}' is a setting of the {group} group: "
                            f"Navigator({group}={GROUPS[group].__name__}({field}=...))")
        # The shortcuts: a switch for a group (a bad one is refused by its check), a name.
        if not (safety is None or isinstance(safety, Safety)):
            safety = Safety(enabled=safety)
        if not (escape is None or isinstance(escape, Escape)):
            escape = Escape(plan=escape)
        if isinstance(approach, str):
            approach = Approach(method=approach)
        groups: dict[str, Any] = {"potential": potential, "control": control,
                                  "prediction": prediction, "safety": safety,
                                  "approach": approach, "escape": escape}
        self.settings = s = Settings(**{k: v for k, v in groups.items() if v is not None})
        self.robot = DiffDrive() if robot is None else robot
        if not isinstance(self.robot, DiffDrive):
            raise ScenarioError(f"expected a DiffDrive (got {type(self.robot).__name__})",
                                key="robot")
        if method != "paper":
            raise ScenarioError(f"the Navigator follows the paper's field; method '{method}' "
                                "plans whole paths (use pfnav.plan)", key="method")
        self.rate_hz = checks.number(rate_hz, "rate_hz", gt=0.0, le=10_000.0)
        self.dt = 1.0 / self.rate_hz
        size = checks.point(field_size, "field.size", 2)
        for k, v in enumerate(size):
            checks.number(v, f"field.size.{k}", gt=0.0, le=checks.MAX_LENGTH)
        self.field_size = size
        # The settings the methods read each tick, as plain attributes.
        p, c, a, e = s.potential, s.control, s.approach, s.escape
        self.xi, self.eta, self.d0, self.walls = p.xi, p.eta, p.d0, p.walls
        self.barrier, self.lookahead, self.lookahead_step = p.barrier, p.lookahead, p.lookahead_step
        self.horizon, self.relative_velocity = s.prediction.horizon, s.prediction.relative_velocity
        self.cruise, self.turn_gain = c.cruise * self.robot.max_speed, c.turn_gain
        self.brake = c.brake * self.robot.max_accel
        self.safety = s.safety.enabled
        self.approach_method, self.approach_fit = a.method, a.fit
        self.approach_run_up, self.approach_retry = a.run_up, a.retry
        self.approach_speed, self.ditch_gain = a.speed, a.ditch_gain
        self.stage_distance, self.stage_clear = a.stage_distance, a.stage_clear
        self.line_width = a.line_width
        # The univector field's constants, evolved by Lim et al. 2008: de, kr, dmin, σ.
        self.spiral_radius, self.spiral_gain = a.spiral_radius, a.spiral_gain
        self.avoid_distance, self.avoid_width = a.avoid_distance, a.avoid_width
        self.escape, self.escape_speed = e.plan, e.speed
        self.dodge, self.dodge_s, self.dodge_margin = e.dodge, e.dodge_s, e.dodge_margin
        # A window of frames; stuck when the robot moved less than half its size in it.
        ticks = max(1, int(round(e.stuck_s * self.rate_hz)))
        self._window = ProgressWindow(ticks, 0.5 * self.robot.size / (ticks * 1.0))
        self._max_omega = 2.0 * self.robot.max_speed / self.robot.track
        self._steps = max(1, int(round(self.lookahead / self.lookahead_step)))
        self._n = 0 if self.barrier == "paper" else int(self.barrier[-1])
        self.engine = "reference" if check_engine(engine) == "reference" else "kernel"
        # Built (and so checked) even where it is off: a bad setting is an error either way.
        w = s.safety
        self.window = Window(self.robot, self.field_size, horizon=w.rollout_s, steps=w.steps,
                             margin=w.margin, walls=w.walls_s, engine=engine)
        self._assemble()  # the parts a step runs through, from the settings above
        self.reset()

    def _assemble(self) -> None:
        """Make the parts a step runs through from the settings: the field
        (``robot/field.py``; with no approach asked, the method too), the approach method
        (``robot/approach.py``), the approach's fit to the walls (``univector.Fit``) and the escape
        (``robot/escape.py``)."""
        self.field = Field(xi=self.xi, eta=self.eta, d0=self.d0, barrier_n=self._n,
                           walls=self.walls, field_size=self.field_size,
                           horizon=self.horizon, relative_velocity=self.relative_velocity,
                           brake=self.brake, steps=self._steps, step=self.lookahead_step,
                           engine=self.engine)
        self.arrival = self._make_arrival(self.approach_method)
        self._fit = Fit(enabled=self.approach_fit, back=self.robot.half + BALL_RADIUS,
                        reach=self.robot.reach, field_size=self.field_size,
                        run_up=self.approach_run_up, retry=self.approach_retry)
        self._steer = Steering(self.robot, cruise=self.cruise, escape_speed=self.escape_speed,
                               approach_speed=self.approach_speed,
                               spiral_radius=self.spiral_radius, d0=self.d0, brake=self.brake)
        self._escape = EscapePath(xi=self.xi, eta=self.eta, d0=self.d0,
                                  field_size=self.field_size, walls=self.walls,
                                  size=self.robot.size, reach=self.robot.reach,
                                  lookahead=self.lookahead)

    def _make_arrival(self, method: str) -> ApproachMethod:
        """The approach method ``method`` on this Navigator's field, with its settings."""
        return approaches.make(
            method, self.field, self.robot, self.field_size, ditch_gain=self.ditch_gain,
            spiral_radius=self.spiral_radius, spiral_gain=self.spiral_gain,
            avoid_distance=self.avoid_distance, avoid_width=self.avoid_width,
            stage_distance=self.stage_distance, stage_clear=self.stage_clear,
            line_width=self.line_width)

    def reset(self) -> None:
        """Forget the last command, the face, the progress and any escape: a new run."""
        self.last = WheelCommand(0.0, 0.0)
        #: The last step's (pose as given, goal x, y, approach taken, direction x, y), or
        #: None since a reset: what the viewer draws (``server/intent``); never read here.
        self.aim: tuple | None = None
        self._steer.reset()
        self.trapped = False
        self._progress: Progress | None = None
        self.escapes = 0
        self._escape.reset()
        self._fit.reset()
        self.arrival.reset()

    @property
    def lined_up(self) -> bool:
        """Whether the robot is lined up behind the ball (its approach method's)."""
        return self.arrival.lined_up

    @lined_up.setter
    def lined_up(self, value: bool) -> None:
        self.arrival.lined_up = value

    @property
    def forward(self) -> bool:
        """Whether the robot drives with its front face (``control.Steering``)."""
        return self._steer.forward

    @property
    def retried(self) -> bool:
        """Whether the approach's retry was taken (``univector.Fit``) since the ball was
        last met."""
        return self._fit.retried

    def direction(self, pose: Sequence[float], goal: Sequence[float], obstacles=(),
                  obstacle_velocities=None, goal_velocity=None,
                  approach: float | None = None) -> tuple[float, float, float]:
        """Where the field leads from the pose: the vector to the point that ``lookahead``
        / δ steps of eq. (6) reach from it (δ = ``lookahead_step``), and the smallest
        distance from the robot's centre to an obstacle as it is taken (predicted).

        Following the descent a few centimetres ahead, rather than the force at the pose
        alone, is what lets a robot that moves a centimetre and more a frame ride a d0
        boundary: the force there flips from side to side at each step of δ, the point a
        few steps ahead does not. With ``approach``, the paper's ditch
        (``approach.Ditch``); neither changes what the Navigator keeps.
        """
        x, y, theta, _, _, gx, gy, flat, speeds, _ = self._inputs(
            pose, goal, obstacles, obstacle_velocities, goal_velocity)
        v = 0.5 * (self.last.left + self.last.right)
        if approach is None:
            return self.field.direction(x, y, theta, gx, gy, None, flat, speeds, v)
        ditch = cast(approaches.Ditch, self.arrival if isinstance(self.arrival, approaches.Ditch)
                     else self._make_arrival("ditch"))
        return ditch.aim(x, y, theta, gx, gy, frame.angle(approach, "approach"), flat,
                         speeds, v)

    #: A frame's inputs, checked (``frame.inputs``; a method, with no call in between).
    _inputs = frame.inputs

    def approach_direction(self, pose: Sequence[float], goal: Sequence[float],
                           approach: float, obstacles=(), obstacle_velocities=None,
                           goal_velocity=None) -> tuple[float, float, float]:
        """The univector field's direction at the pose, to arrive at the ball moving along
        ``approach`` (radians), composed with the avoidance of the nearest robot (Kim et
        al. 2001; Lim et al. 2008, ``docs/references.md#univector-field``; how:
        ``approach.Univector``), as a unit vector; and the nearest robot's distance."""
        x, y, theta, _, _, gx, gy, flat, speeds, _ = self._inputs(
            pose, goal, obstacles, obstacle_velocities, goal_velocity)
        univector = cast(approaches.Univector,
                         self.arrival if isinstance(self.arrival, approaches.Univector)
                         else self._make_arrival("univector"))
        return univector.aim(x, y, theta, gx, gy, frame.angle(approach, "approach"), flat,
                             speeds, 0.5 * (self.last.left + self.last.right))

    def step(self, pose: Sequence[float], goal: Sequence[float], obstacles=(),
             obstacle_velocities=None, goal_velocity=None,
             approach: float | None = None) -> WheelCommand:
        """The wheel speeds for this frame.

        ``pose`` (x, y, θ) in metres and radians in the field's frame (origin at a
        corner), ``goal`` the ball (x, y), ``obstacles`` the other robots' centres (a list
        of pairs or an (N, 2) array), ``obstacle_velocities`` and ``goal_velocity`` their
        velocities (m/s) where known; ``approach`` the direction (radians) the robot
        should move in when it meets the ball, or None: then the paper's field alone.

        A wrong shape, a string or None where numbers go, NaN, inf, or a value beyond ±1e4
        is a ScenarioError naming the argument (``robot/frame.py``): not driven on.
        """
        x, y, theta, bx, by, gx, gy, flat, speeds, gv = self._inputs(
            pose, goal, obstacles, obstacle_velocities, goal_velocity)
        if approach is not None and not (type(approach) is float and math.isfinite(approach)):
            approach = frame.angle(approach, "approach")
        # 1. Where to go: the approach the walls allow (``univector.Fit``); held, _held.
        asked, fit = approach, self._fit
        if approach is not None or fit.retried:
            approach = fit.allowed(x, y, gx, gy, approach)
        if self._progress is None:
            self._progress = self._window.tracker(x, y, 1.0)
        elif self._progress.push(x, y):
            approach = self._held(x, y, theta, bx, by, gx, gy, flat, speeds, asked, approach)
        last = self.last
        v = 0.5 * (last.left + last.right) if speeds is not None else 0.0
        # 2. Which direction: the escape path, the field or the approach method.
        follow = self._follow(x, y) if self._escape.path is not None else None
        if follow is not None:
            fx, fy = follow
            if approach is not None:
                self.arrival.watch(x, y, theta, gx, gy, approach)
            nearest = self.field.predicted(x, y, theta, flat, speeds, v)[1]
        else:
            fx, fy, nearest = (self.field if approach is None else self.arrival).direction(
                x, y, theta, gx, gy, approach, flat, speeds, v)
        # 3. The dodge.
        threat = self._threat(x, y, theta, flat, speeds) if speeds and self.dodge else None
        if threat is not None:
            fx, fy = threat
        self.aim = (pose, gx, gy, approach, fx, fy)  # read by the viewer (server/intent)
        norm = math.sqrt(fx * fx + fy * fy)
        if not (norm > 0.0 and math.isfinite(norm)):  # a minimum of U: hold still
            return self._hold_still(last)
        # 4. Heading control with two faces; 5. the speed.
        steer = self._steer
        e = steer.face(wrap(math.atan2(fy, fx) - theta))
        omega = self._turn_rate(e)
        speed = steer.speed(x, y, bx, by, e, nearest, follow is not None,
                            approach is not None, threat is not None)
        left, right = wheels(speed if steer.forward else -speed, omega, self.robot.track)
        # 6. The window and the limits.
        if speeds is not None and self.safety:
            left, right = self._window_wheels(x, y, theta, left, right, fx, fy, bx, by, flat,
                                              speeds, gv, approach is None or self.lined_up)
        left, right = limit(left, right, last.left, last.right, self.robot, self.dt)
        self.last = WheelCommand(left, right)
        return self.last

    def _hold_still(self, last: WheelCommand) -> WheelCommand:
        """At a minimum of U: the wheels brought towards 0 within the limits."""
        self.last = WheelCommand(*limit(0.0, 0.0, last.left, last.right, self.robot, self.dt))
        return self.last

    def _turn_rate(self, e: float) -> float:
        """Step 4's turn rate: the gain times the heading error ``e``, held to ±max_omega
        (min and max written out: top unless ω < top, NaN included, then −top likewise)."""
        top, omega = self._max_omega, self.turn_gain * e
        omega = omega if omega < top else top
        return omega if omega > -top else -top

    def _held(self, x, y, theta, bx, by, gx, gy, flat, speeds, asked, approach):
        """Step 1, held (no net progress over ``stuck_s``): where the walls barely allow
        the approach, once, the one they allow with the ``approach_retry`` run-up, where
        that is another; else an escape by the higher layer's plan, a few times at most,
        where the robots stand still (a plan among moving ones is stale at once); else
        ``trapped``. Returns the approach to take."""
        still = speeds is None or max(map(abs, speeds), default=0.0) < ROBOT_STILL
        again = self._fit.retry(gx, gy, asked, approach)
        if again != approach:
            approach = again
            self._progress = self._window.tracker(x, y, 1.0)
        elif (self.escape and still and self.escapes < MAX_ESCAPES
                and self._escape.plan(x, y, theta, (bx, by), flat)):
            self.escapes += 1
            self._progress = self._window.tracker(x, y, 1.0)
        else:
            self.trapped = True
        return approach

    def _follow(self, x: float, y: float) -> tuple[float, float] | None:
        """Step 2 on an escape: the vector to pursue (``EscapePath.follow``); None once
        the path is run out, and the field takes over again, its progress afresh."""
        aim = self._escape.follow(x, y)
        if aim is None:
            self._progress = None
        return aim

    def _threat(self, x, y, theta, flat, speeds) -> tuple[float, float] | None:
        """Step 3: the way out of a moving robot's path (``dodge.way_out``), or None."""
        v_last = 0.5 * (self.last.left + self.last.right)
        return way_out(x, y, v_last * math.cos(theta), v_last * math.sin(theta), flat,
                       speeds, 2.0 * self.robot.reach + self.dodge_margin, self.dodge_s,
                       ROBOT_STILL)

    def _window_wheels(self, x, y, theta, left, right, fx, fy, bx, by, flat, speeds, gv,
                       meet: bool) -> tuple[float, float]:
        """Step 6: the dynamic window's wheels (``safety.Window``). The ball ends the
        rollout where it may be met (``meet``: without an approach, or lined up behind
        it); else it is one more body to keep clear of."""
        robot = self.robot
        arrays = self.field.arrays  # this step's, made by the field's call: not made again
        if arrays is not None:
            given, moving, centres, velocities = arrays
            if given is flat and moving is speeds:
                flat, speeds = centres, velocities
        gv = (0.0, 0.0) if gv is None else gv
        ball = (bx, by, gv[0], gv[1], robot.half + BALL_RADIUS if meet else robot.reach
                + BALL_RADIUS + self.window.margin, meet)
        return self.window.wheels(x, y, theta, self.last.left, self.last.right, left, right,
                                  fx, fy, flat, speeds, ball)
