"""The Navigator: the paper's field, evaluated at the robot's pose once a camera frame,
turned into wheel speeds for a differential-drive robot.

Each :meth:`Navigator.step`:

1. **Where to go.** The ball, or, given its velocity, the point where the robot can meet
   it: the first t > 0 with ‖g + v_g t − q‖ = s t (s the robot's cruising speed).
2. **Where the robots will be.** Given their velocities, each obstacle is taken at its
   closest approach within the horizon T (``REFERENCES.md``, moving obstacles):
   t* = clamp(−Δp·Δv / ‖Δv‖², 0, T), Δp = p_obs − q, Δv = v_obs − v_robot, and repelled
   from p_obs + v_obs t*.
3. **The field's direction at the pose**, F = −∇U with the paper's U = U_at + U_rep
   (eq. 2–5, the centre distance; the walls too when asked): the direction of one step of
   eq. (6), as the descent takes it.
4. **Heading control with two faces.** The heading error e to that direction; past 90°
   (with a hysteresis) the robot drives backwards instead of turning round, as VSS teams
   do. ω = k e; v = the cruising speed × cos e, slower near the ball
   (v ≤ √(2 a d)) and near the robots (by their clearance over d0).
5. **The dynamic window** (``robot/safety.py``), given the robots' velocities: the
   command rolled 0.6 s forward against them and the walls, and one of a grid of wheel
   speeds taken instead where it comes within contact.
6. **The limits**: wheel speeds at most ``max_speed``, changed by at most
   ``max_accel · dt`` a tick (``drive.limit``).

With an approach direction, step 3 is the staged approach, the univector field or the
paper's ditch (``approach_method``; ``robot/approach.py``), fitted to the walls.

Everything is checked at construction, a frame's inputs cheaply (``robot/frame.py``); a
step is then plain float arithmetic on them and two compiled calls (the look-ahead of step
3 and the window, each a twin of its reference here, ``engine="reference"``), no objects
made per obstacle, and deterministic: the same inputs in the same order give the same
commands. What it keeps between ticks is the last command, the face it drives with,
whether it is lined up behind the ball, and a progress window (``trapped``: no net
progress over ``stuck_s``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from pfnav import checks
from pfnav.errors import ScenarioError
from pfnav.fields.repulsive import MIN_DISTANCE, barrier_slope
from pfnav.planners.engine import check_engine, compiled
from pfnav.planners.step import Goal, Progress, ProgressWindow, step
from pfnav.robot import approach as approaches
from pfnav.robot import frame
from pfnav.robot.approach import BALL_RADIUS
from pfnav.robot.dodge import way_out
from pfnav.robot.drive import DiffDrive, limit, wheels
from pfnav.robot.escape import plan_escape, pursue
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
from pfnav.units import wrap

#: No margins (the compiled look-ahead's stand-in for None).
_NONE = np.zeros(0)
#: Escapes by the higher layer's plan at most, in one run.
MAX_ESCAPES = 3
#: Robots slower than this (m/s) count as standing still.
STILL = 0.05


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
        self._inv_d0 = 1.0 / self.d0
        self._n = 0 if self.barrier == "paper" else int(self.barrier[-1])
        self.engine = "reference" if check_engine(engine) == "reference" else "kernel"
        self._lookahead = None
        # Built (and so checked) even where it is off: a bad setting is an error either way.
        w = s.safety
        self.window = Window(self.robot, self.field_size, horizon=w.rollout_s, steps=w.steps,
                             margin=w.margin, walls=w.walls_s, engine=engine)
        self.reset()

    def reset(self) -> None:
        """Forget the last command, the face, the progress and any escape: a new run."""
        self.last = WheelCommand(0.0, 0.0)
        self.forward = True
        self.trapped = False
        self._progress: Progress | None = None
        self.escapes = 0
        self._escape: list[tuple[float, float]] | None = None
        self._escape_at = 0
        self.lined_up = False
        self.retried = False

    def _plan_escape(self, x: float, y: float, theta: float, goal, flat) -> bool:
        """Plan the higher layer's escape (``escape.plan_escape``); False where none."""
        path = plan_escape(self, x, y, theta, goal, flat)
        self._escape, self._escape_at = path, 0
        return path is not None

    def _follow(self, x: float, y: float) -> tuple[float, float] | None:
        """Pursue the escape path (``escape.pursue``); None once it is run out, and the
        field takes over again."""
        if self._escape is None:
            return None
        aim, self._escape_at = pursue(self._escape, self._escape_at, x, y, self.lookahead)
        if aim is None:
            self._escape = None
            self._progress = None
        return aim

    def direction(self, pose: Sequence[float], goal: Sequence[float], obstacles=(),
                  obstacle_velocities=None, goal_velocity=None,
                  approach: float | None = None) -> tuple[float, float, float]:
        """Where the field leads from the pose: the vector to the point that ``lookahead``
        / δ steps of eq. (6) reach from it (δ = ``lookahead_step``), and the smallest
        distance from the robot's centre to an obstacle as it is taken (predicted).

        Following the descent a few centimetres ahead, rather than the force at the pose
        alone, is what lets a robot that moves a centimetre and more a frame ride a d0
        boundary: the force there flips from side to side at each step of δ, the point a
        few steps ahead does not. With ``approach``, the paper's ditch (``_field``).
        """
        x, y, theta, _, _, gx, gy, flat, speeds, _ = self._inputs(
            pose, goal, obstacles, obstacle_velocities, goal_velocity)
        if approach is not None:
            approach = frame.angle(approach, "approach")
        return self._field(x, y, theta, gx, gy, flat, speeds, approach)

    #: A frame's inputs, checked (``frame.inputs``; a method, with no call in between).
    _inputs = frame.inputs

    def _field(self, x, y, theta, gx, gy, flat, speeds, approach):
        """``direction`` on a frame's plain inputs."""
        centres, nearest, margins = self._predicted(x, y, theta, flat, speeds)
        if approach is not None:
            # The paper's proposal (section 4): the goal where the robot's centre is when
            # its face meets the ball along the approach; a ditch, ½ k (distance from the
            # approach line)², on the approach side; a barrier, eq. (3), about a point
            # beyond the ball, so that the robot does not come round it from the front.
            ux, uy = math.cos(approach), math.sin(approach)
            back = self.robot.half + BALL_RADIUS
            bx, by = gx + back * ux, gy + back * uy
            gx, gy = gx - back * ux, gy - back * uy
            # Its reach stops short of the goal (2 back away), or the goal would lie in it.
            d0b = 1.5 * back
        elif self.engine == "kernel":  # the compiled twin of the loop below
            kernel = self._lookahead
            if kernel is None:
                kernel = self._lookahead = compiled("lookahead").lookahead
            length, width = self.field_size
            px, py = kernel(x, y, gx, gy, np.array(centres, dtype=np.float64).reshape(-1, 2),
                            _NONE if margins is None else np.array(margins, dtype=np.float64),
                            margins is not None, self.xi, self.eta, self.d0, self._n,
                            self.walls, length, width, self._steps, self.lookahead_step,
                            MIN_DISTANCE)
            return px - x, py - y, nearest
        target = Goal(gx, gy, self.lookahead_step)
        force, delta = self._force, self.lookahead_step
        px, py = x, y
        for _ in range(self._steps):
            if target.reached(px, py):
                break
            fx, fy = force(px, py, gx, gy, centres, margins)
            if approach is not None:
                ax, ay = px - gx, py - gy
                along = ax * ux + ay * uy
                if along < 0.0:  # behind the goal, on the approach side: the ditch
                    k = self.ditch_gain
                    fx -= k * (ax - along * ux)
                    fy -= k * (ay - along * uy)
                vx, vy = px - bx, py - by
                r = math.sqrt(vx * vx + vy * vy)
                if 0.0 < r <= d0b:
                    d = max(r, MIN_DISTANCE)
                    slope = self.eta * (1.0 / d - 1.0 / d0b) / (d * d * r)
                    fx += slope * vx
                    fy += slope * vy
            moved = step(px, py, fx, fy, delta)
            if moved is None:
                break
            px, py = moved
        return px - x, py - y, nearest

    def _predicted(self, x, y, theta, flat, speeds):
        """The obstacles' centres as the field takes them (flat [x0, y0, ...]): each at
        its closest approach to the robot within the horizon, given velocities; the
        nearest one's distance; and, with ``relative_velocity``, each one's braking
        distance ρm = v_RO² / 2a while it comes closer (Ge & Cui 2002: v_RO the speed at
        which robot and obstacle approach, a the braking deceleration), else None."""
        centres = list(flat)
        margins = None
        if speeds is not None:
            v_last = 0.5 * (self.last.left + self.last.right)
            vrx, vry = v_last * math.cos(theta), v_last * math.sin(theta)
            if self.relative_velocity:
                margins = []
                for k in range(0, len(flat), 2):
                    ox, oy = flat[k] - x, flat[k + 1] - y
                    r = math.hypot(ox, oy)
                    closing = ((vrx - speeds[k]) * ox + (vry - speeds[k + 1]) * oy) / r \
                        if r > 0.0 else 0.0
                    margins.append(closing * closing / (2.0 * self.brake) if closing > 0.0
                                   else 0.0)
            horizon = self.horizon
            for k in range(0, len(flat), 2):
                ovx, ovy = speeds[k], speeds[k + 1]
                dvx, dvy = ovx - vrx, ovy - vry
                dv2 = dvx * dvx + dvy * dvy
                if dv2 > 0.0:
                    t = -((flat[k] - x) * dvx + (flat[k + 1] - y) * dvy) / dv2
                    t = min(max(t, 0.0), horizon)
                    centres[k] += ovx * t
                    centres[k + 1] += ovy * t
        nearest = math.inf
        for k in range(0, len(centres), 2):
            nearest = min(nearest, math.hypot(x - centres[k], y - centres[k + 1]))
        return centres, nearest, margins

    def _force(self, x: float, y: float, gx: float, gy: float, centres: list[float],
               margins: list[float] | None = None):
        """F = −∇U at (x, y): eq. (2) toward (gx, gy), eq. (3) about each centre (and each
        wall when asked), d floored at MIN_DISTANCE. With ``margins`` (one a centre), each
        barrier is felt that much earlier: d = r − margin (Ge & Cui's braking distance)."""
        xi, eta, d0 = self.xi, self.eta, self.d0
        inv_d0 = self._inv_d0
        fx = -xi * (x - gx)
        fy = -xi * (y - gy)
        for k in range(0, len(centres), 2):
            vx = x - centres[k]
            vy = y - centres[k + 1]
            r2 = vx * vx + vy * vy
            margin = 0.0 if margins is None else margins[k >> 1]
            if r2 > (d0 + margin) * (d0 + margin) or r2 == 0.0:
                continue
            r = math.sqrt(r2)
            d = r - margin
            d = d if d > MIN_DISTANCE else MIN_DISTANCE
            slope = eta * (1.0 / d - inv_d0) / (d * d * r)  # −∂U/∂d / r, eq. (3)
            if self._n:  # Ge & Cui: F1 n_OR + F2 n_RG, the barrier scaled by ρgⁿ
                ex, ey = gx - x, gy - y
                rho_g = math.sqrt(ex * ex + ey * ey)
                if rho_g > 0.0:
                    n = self._n
                    excess = 1.0 / d - inv_d0
                    f2 = 0.5 * n * eta * excess * excess * rho_g ** (n - 1) / rho_g
                    fx += slope * rho_g ** n * vx + f2 * ex
                    fy += slope * rho_g ** n * vy + f2 * ey
                continue
            fx += slope * vx
            fy += slope * vy
        if self.walls:
            length, width = self.field_size
            for d, nx, ny in ((x, 1.0, 0.0), (length - x, -1.0, 0.0), (y, 0.0, 1.0),
                              (width - y, 0.0, -1.0)):
                d = max(d, MIN_DISTANCE)
                if d <= d0:
                    slope = -barrier_slope(d, eta, d0)  # the push, η (1/d − 1/d0) / d²
                    fx += slope * nx
                    fy += slope * ny
        return fx, fy

    def approach_direction(self, pose: Sequence[float], goal: Sequence[float],
                           approach: float, obstacles=(), obstacle_velocities=None,
                           goal_velocity=None) -> tuple[float, float, float]:
        """The univector field's direction at the pose, to arrive at the ball moving along
        ``approach`` (radians), composed with the avoidance of the nearest robot (Kim et
        al. 2001; Lim et al. 2008, ``REFERENCES.md``; how: ``approach.univector``), as a
        unit vector; and the nearest robot's distance."""
        x, y, theta, _, _, gx, gy, flat, speeds, _ = self._inputs(
            pose, goal, obstacles, obstacle_velocities, goal_velocity)
        return approaches.univector(self, x, y, theta, gx, gy, frame.angle(approach, "approach"),
                                    flat, speeds)

    def _threat(self, x, y, theta, flat, speeds) -> tuple[float, float] | None:
        """The way out of a moving robot's path (``dodge.way_out``), or None."""
        v_last = 0.5 * (self.last.left + self.last.right)
        return way_out(x, y, v_last * math.cos(theta), v_last * math.sin(theta), flat,
                       speeds, 2.0 * self.robot.reach + self.dodge_margin, self.dodge_s,
                       STILL)

    def step(self, pose: Sequence[float], goal: Sequence[float], obstacles=(),
             obstacle_velocities=None, goal_velocity=None,
             approach: float | None = None) -> WheelCommand:
        """The wheel speeds for this frame.

        ``pose`` (x, y, θ) in metres and radians in the field's frame (origin at a
        corner), ``goal`` the ball (x, y), ``obstacles`` the other robots' centres (a list
        of pairs or an (N, 2) array), ``obstacle_velocities`` and ``goal_velocity`` their
        velocities (m/s) where known; ``approach`` the direction (radians) the robot
        should move in when it meets the ball, or None: then the paper's field alone.

        A wrong shape, a string or None where numbers go, NaN or inf, or a position or a
        velocity beyond ±1e4 is a ScenarioError (a ValueError) naming the argument
        (``robot/frame.py``): a bad camera frame is not driven on silently.
        """
        x, y, theta, bx, by, gx, gy, flat, speeds, gv = self._inputs(
            pose, goal, obstacles, obstacle_velocities, goal_velocity)
        if approach is not None and not (type(approach) is float and math.isfinite(approach)):
            approach = frame.angle(approach, "approach")
        asked, fit = approach, approach is not None and self.approach_fit
        if self.retried and (gx - x) ** 2 + (gy - y) ** 2 < self.robot.reach ** 2 * 4.0:
            self.retried = False  # the ball met: the next approach is tried afresh
        if fit:  # the approach the walls allow nearest the one asked (None: the field alone)
            approach = approaches.fit(self, gx, gy, asked, self.retried)
        if self._progress is None:
            self._progress = self._window.tracker(x, y, 1.0)
        elif self._progress.push(x, y):
            # Held by the field: escape by the higher layer's plan, a few times at most,
            # where the robots stand still (a plan among moving ones is stale at once).
            # Held on an approach the walls barely allow: once, the one they allow with
            # the ``approach_retry`` run-up, where that is another.
            still = speeds is None or max(map(abs, speeds), default=0.0) < STILL
            again = approaches.fit(self, gx, gy, asked, True) if (
                fit and not self.retried and self.approach_retry is not None) else approach
            if again != approach:
                self.retried, approach = True, again
                self._progress = self._window.tracker(x, y, 1.0)
            elif (self.escape and still and self.escapes < MAX_ESCAPES
                    and self._plan_escape(x, y, theta, (bx, by), flat)):
                self.escapes += 1
                self._progress = self._window.tracker(x, y, 1.0)
            else:
                self.trapped = True
        follow = self._follow(x, y) if self._escape is not None else None
        if approach is not None and self.approach_method != "stage":
            approaches.line_up(self, x, y, theta, gx, gy, approach)
        if follow is not None:
            fx, fy = follow
            _, nearest, _ = self._predicted(x, y, theta, flat, speeds)
        elif approach is None:
            fx, fy, nearest = self._field(x, y, theta, gx, gy, flat, speeds, None)
        elif self.approach_method == "stage":
            fx, fy, nearest = approaches.stage(self, x, y, theta, gx, gy, approach, flat,
                                               speeds)
        elif self.approach_method == "ditch":
            fx, fy, nearest = self._field(x, y, theta, gx, gy, flat, speeds, float(approach))
        else:
            fx, fy, nearest = approaches.univector(self, x, y, theta, gx, gy, approach,
                                                   flat, speeds)
        robot = self.robot
        threat = None
        if self.dodge and speeds is not None:
            threat = self._threat(x, y, theta, flat, speeds)
            if threat is not None:
                fx, fy = threat
        norm = math.sqrt(fx * fx + fy * fy)
        if not (norm > 0.0 and math.isfinite(norm)):  # a minimum of U: hold still
            left, right = limit(0.0, 0.0, self.last.left, self.last.right, robot, self.dt)
            self.last = WheelCommand(left, right)
            return self.last
        error = wrap(math.atan2(fy, fx) - theta)
        # Two faces: drive backwards when that turn is the shorter, with 20° of hysteresis
        # so that the face does not flicker about 90°.
        back_error = wrap(error - math.pi)
        if self.forward and abs(error) > 0.5 * math.pi + 0.35:
            self.forward = False
        elif not self.forward and abs(back_error) > 0.5 * math.pi + 0.35:
            self.forward = True
        e = error if self.forward else back_error
        omega = max(-self._max_omega, min(self._max_omega, self.turn_gain * e))
        speed = self.cruise * max(0.0, math.cos(e))
        # Slower near the ball (able to stop on it at half the wheels' acceleration) and
        # among the robots (by the clearance left inside d0).
        to_goal = math.hypot(bx - x, by - y)
        speed = min(speed, math.sqrt(robot.max_accel * max(to_goal - robot.half, 0.0))
                    + 0.1 * robot.max_speed)
        if follow is not None:
            # The escape path passes close to the robots it goes round: at a walk.
            speed = min(speed, self.escape_speed * robot.max_speed)
        elif approach is not None:
            # On the spirals: no faster than the turn their curvature asks can follow,
            # ω = v / de within the wheels' reach, near the ball.
            near = max(0.0, to_goal - 3.0 * self.spiral_radius)
            speed = min(speed, self.approach_speed * robot.max_speed
                        + math.sqrt(robot.max_accel * near))
        # Able to stop short of the nearest robot (two bodies' reach apart) at half the
        # wheels' acceleration: v ≤ √(a (r − 2 reach)), and a floor so it still turns.
        room = nearest - 2.0 * robot.reach
        if room < self.d0:
            speed = min(speed, max(0.15 * robot.max_speed,
                                   math.sqrt(self.brake * max(room, 0.0))))
        if threat is not None:  # out of the way at full speed
            speed = self.cruise * max(0.0, math.cos(e))
        v = speed if self.forward else -speed
        left, right = wheels(v, omega, robot.track)
        if self.safety and speeds is not None:
            gv = (0.0, 0.0) if gv is None else gv
            # The ball ends the rollout where it may be met: without an approach, or lined
            # up behind it; else it is one more body to keep clear of.
            meet = approach is None or self.lined_up
            ball = (bx, by, gv[0], gv[1],
                    robot.half + BALL_RADIUS if meet else robot.reach + BALL_RADIUS
                    + self.window.margin, meet)
            left, right = self.window.wheels(x, y, theta, self.last.left, self.last.right,
                                             left, right, fx, fy, flat, speeds, ball)
        left, right = limit(left, right, self.last.left, self.last.right, robot, self.dt)
        self.last = WheelCommand(left, right)
        return self.last

