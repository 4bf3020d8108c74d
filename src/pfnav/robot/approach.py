"""How the Navigator arrives at the ball along an approach direction: each method an
object behind one protocol, :class:`ApproachMethod`.

* ``univector`` (:class:`Univector`): the univector field (Kim et al. 2001), turned away
  from the nearest robot as Lim et al. (2008) compose it;
* ``stage`` (:class:`Stage`): round the ball by the side the robot is on, to a point
  behind it by the paper's field (so every robot's repulsion is kept), then along the
  line through the ball from within a cone behind it (:meth:`LineUp.line_up`);
* ``ditch`` (:class:`Ditch`): the paper's own proposal (section 4), a ditch on the
  approach side and a barrier beyond the ball, terms of the field's look-ahead;
* none: no approach asked, the field alone (``robot/field.py``'s :class:`Field` itself).

Each holds its settings and what it keeps between frames (whether the robot is lined up
behind the ball, with hysteresis) and reads the field through the :class:`Field` the
Navigator hands it; each gives the direction to go (fx, fy) and the nearest robot's
distance, as the field does. The thresholds of the cone are named below, once.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Protocol

from pfnav.robot.field import Field
from pfnav.robot.univector import move_to_goal
from pfnav.units import wrap

#: IEEE VSSS: a golf ball's radius (m).
BALL_RADIUS = 0.0215
#: On the line behind the ball, the pull back onto it fades over the last this much of
#: the way (m): met off centre, the ball is still met by the face, but met turned, it is
#: not.
LINE_FADE = 0.05
#: A rolling ball's speed and the robot's differ by less than this (m²/s², of their
#: squares' difference): the meeting time is the linear equation's.
SAME_SPEED = 1e-12
#: The cone behind the ball, in the robot's depth behind the point where its face meets
#: the ball (m) and its lateral offset from the line through it (m). Lined up on entering
#: it: no more than ``ENTER_PAST`` past that point, within ``ENTER_WIDTH`` +
#: ``ENTER_SPREAD`` · depth of the line, and turned along it within ``ENTER_TURN`` (rad,
#: either face) unless ``TURN_ROOM`` (m) behind, room to turn on the way.
ENTER_PAST = 0.01
ENTER_WIDTH = 0.015
ENTER_SPREAD = 0.47
ENTER_TURN = 0.6
TURN_ROOM = 0.04
#: Once lined up, it stays so (the hysteresis) within a wider cone: up to ``HOLD_PAST``
#: past the contact point (m), within ``HOLD_WIDTH`` + ``HOLD_SPREAD`` · depth (m).
HOLD_PAST = 0.03
HOLD_WIDTH = 0.03
HOLD_SPREAD = 0.7
#: The staged approach from in front of the ball: "in front" is less than
#: ``STAGE_FRONT`` behind its centre along the approach (m); it goes first to beside the
#: ball, ``stage_clear`` to its side and ``STAGE_BACK`` behind it (m).
STAGE_FRONT = 0.02
STAGE_BACK = 0.05
#: A component of the approach direction smaller than this counts as none (the walls
#: along it do not bound the point behind the ball).
PARALLEL = 1e-9
#: The ditch's barrier beyond the ball reaches this many times the contact distance: it
#: stops short of the goal (twice that distance away), or the goal would lie in it.
DITCH_REACH = 1.5


class ApproachMethod(Protocol):
    """What the Navigator asks of an approach method once a frame (plain floats, the
    obstacles flat [x0, y0, ...], ``v`` the robot's speed along its heading)."""

    #: Whether the robot is lined up behind the ball (``Navigator.lined_up``).
    lined_up: bool

    def direction(self, x: float, y: float, theta: float, gx: float, gy: float,
                  approach: float | None, flat: list[float], speeds: list[float] | None,
                  v: float) -> tuple[float, float, float]:
        """The direction to go from the pose to arrive at the ball (gx, gy) moving along
        ``approach`` (radians; None, and unread, for the field alone), and the nearest
        robot's distance; keeps its state."""
        ...

    def watch(self, x: float, y: float, theta: float, gx: float, gy: float,
              approach: float) -> None:
        """Keep its state while something else steers (an escape path)."""
        ...

    def reset(self) -> None:
        """Forget what it keeps: a new run."""
        ...


def intercept(x: float, y: float, gx: float, gy: float, vx: float, vy: float, speed: float,
              horizon: float, field_size: Sequence[float], margin: float):
    """Where a ball rolling at (vx, vy) from (gx, gy) can be met from (x, y) at ``speed``:
    the first t > 0 with ‖g + v t − q‖ = s t, within the field (``margin`` inside its
    edges); the ball's place in ``horizon`` seconds when it outruns the robot."""
    dx, dy = gx - x, gy - y
    a = vx * vx + vy * vy - speed * speed
    b = 2.0 * (dx * vx + dy * vy)
    c = dx * dx + dy * dy
    t = horizon
    if abs(a) < SAME_SPEED:
        if b < 0.0:
            t = min(t, -c / b)
    else:
        disc = b * b - 4.0 * a * c
        if disc >= 0.0:
            roots = [(-b - math.sqrt(disc)) / (2 * a), (-b + math.sqrt(disc)) / (2 * a)]
            ahead = [r for r in roots if r > 0.0]
            if ahead:
                t = min(t, min(ahead))
    length, width = field_size
    return (min(max(gx + vx * t, margin), length - margin),
            min(max(gy + vy * t, margin), width - margin))


class LineUp:
    """Whether the robot is lined up behind the ball (``lined_up``, with hysteresis), for
    a robot whose centre is ``back`` behind the ball when its face meets it."""

    def __init__(self, back: float):
        self.back = back
        self.lined_up = False

    def reset(self) -> None:
        """Not lined up: a new run."""
        self.lined_up = False

    def line_up(self, x, y, theta, gx, gy, approach) -> tuple[float, float]:
        """Update ``lined_up``: within the cone behind where the face meets the ball along
        the approach, and turned along it (either face) unless there is room to turn.
        Returns the robot's place in the ball's frame: (along the approach, lateral)."""
        ux, uy = math.cos(approach), math.sin(approach)
        ax, ay = x - gx, y - gy
        along, lateral = ax * ux + ay * uy, -ax * uy + ay * ux
        depth = -along - self.back  # behind the contact point
        if self.lined_up:
            self.lined_up = (depth > -HOLD_PAST
                             and abs(lateral) <= HOLD_WIDTH + HOLD_SPREAD * max(depth, 0.0))
        else:
            heading = abs(wrap(theta - approach))
            heading = min(heading, math.pi - heading)  # either face
            self.lined_up = (depth >= -ENTER_PAST
                             and abs(lateral) <= ENTER_WIDTH + ENTER_SPREAD * depth
                             and (heading < ENTER_TURN or depth > TURN_ROOM))
        return along, lateral

    def watch(self, x, y, theta, gx, gy, approach) -> None:
        """Keep ``lined_up`` while something else steers."""
        self.line_up(x, y, theta, gx, gy, approach)


class Ditch(LineUp):
    """The paper's proposal (section 4): the goal where the robot's centre is when its
    face meets the ball along the approach (``back`` behind it); a ditch, ½ ``gain``
    (distance from the approach line)², on the approach side; a barrier, eq. (3), about a
    point beyond the ball, so that the robot does not come round it from the front."""

    def __init__(self, field: Field, back: float, gain: float):
        super().__init__(back)
        self.field, self.gain = field, gain

    def aim(self, x, y, theta, gx, gy, approach, flat, speeds, v):
        """The field with the ditch (its state untouched: ``Navigator.direction``)."""
        ux, uy = math.cos(approach), math.sin(approach)
        back = self.back
        bx, by = gx + back * ux, gy + back * uy
        return self.field.direction(x, y, theta, gx - back * ux, gy - back * uy, approach,
                                    flat, speeds, v, (ux, uy, bx, by, DITCH_REACH * back,
                                                      self.gain))

    def direction(self, x, y, theta, gx, gy, approach, flat, speeds, v):
        """Lined up or not, then the field with the ditch."""
        self.line_up(x, y, theta, gx, gy, approach)
        return self.aim(x, y, theta, gx, gy, approach, flat, speeds, v)


class Univector(LineUp):
    """The univector field's direction, turned away from the nearest robot (Lim et al.
    2008), for a robot of side ``size``: ``spiral_radius`` de and ``spiral_gain`` kr of
    the spirals, ``avoid_distance`` dmin and ``avoid_width`` σ of the avoidance."""

    def __init__(self, field: Field, back: float, size: float, spiral_radius: float,
                 spiral_gain: float, avoid_distance: float, avoid_width: float):
        super().__init__(back)
        self.field, self.size = field, size
        self.spiral_radius, self.spiral_gain = spiral_radius, spiral_gain
        self.avoid_distance, self.avoid_width = avoid_distance, avoid_width

    def aim(self, x, y, theta, gx, gy, approach, flat, speeds, v):
        """``Navigator.approach_direction`` on a frame's plain inputs (its state
        untouched).

        In the ball's frame (x along the approach), a hyperbolic spiral about (0, +de),
        anticlockwise, holds the points above it and one about (0, −de), clockwise, those
        below: both arrive at the ball along +x; between them the two directions are
        blended by height. Spiral: φ = θ ± (π/2)(2 − (de + kr)/(ρ + kr)) for ρ > de,
        θ ± (π/2)√(ρ/de) within, about the spiral's centre. A robot at distance R (taken
        at its closest approach, as the field's are) turns the direction away from it by
        the weight G = exp(−(R − dmin)² / 2σ²) (1 within dmin)."""
        c, s = math.cos(approach), math.sin(approach)
        # The spirals meet where the robot's centre is when its front face touches the
        # ball moving along the approach: half a body and the ball's radius behind it.
        back = self.back
        tx, ty = gx - back * c, gy - back * s
        px = c * (x - tx) + s * (y - ty)
        py = -s * (x - tx) + c * (y - ty)
        phi = move_to_goal(px, py, self.spiral_radius, self.spiral_gain) + approach
        centres, nearest, _ = self.field.predicted(x, y, theta, flat, speeds, v)
        if centres:
            k = min(range(0, len(centres), 2),
                    key=lambda j: (x - centres[j]) ** 2 + (y - centres[j + 1]) ** 2)
            away = math.atan2(y - centres[k + 1], x - centres[k])
            # R: the gap between the two robots' faces (centres a body's side apart).
            r = math.hypot(x - centres[k], y - centres[k + 1]) - self.size
            dmin, sigma = self.avoid_distance, self.avoid_width
            g = 1.0 if r <= dmin else math.exp(-((r - dmin) ** 2) / (2.0 * sigma * sigma))
            phi += g * wrap(away - phi)
        return math.cos(phi), math.sin(phi), nearest

    def direction(self, x, y, theta, gx, gy, approach, flat, speeds, v):
        """Lined up or not, then the univector field's direction."""
        self.line_up(x, y, theta, gx, gy, approach)
        return self.aim(x, y, theta, gx, gy, approach, flat, speeds, v)


class Stage(LineUp):
    """The staged approach: round the ball by the side the robot is on, to a point
    ``stage_distance`` behind where its face meets the ball, by the paper's field
    (which keeps every robot's repulsion); from within the cone behind the ball, along
    the line through it (``lined_up``), a line-following field: u − n (lateral /
    ``line_width``), the pull fading over the last ``LINE_FADE``. The places it goes by
    are kept inside the field (``field_size``, ``reach`` from the walls): the other side
    of the ball where the robot's own is against a wall, and the point behind it no
    further back than the walls leave room for its square (``half`` its side)."""

    def __init__(self, field: Field, back: float, half: float, reach: float,
                 field_size: Sequence[float], stage_distance: float, stage_clear: float,
                 line_width: float):
        super().__init__(back)
        self.field, self.half, self.reach = field, half, reach
        self.length, self.width = field_size
        self.stage_distance, self.stage_clear = stage_distance, stage_clear
        self.line_width = line_width

    def watch(self, x, y, theta, gx, gy, approach) -> None:
        """Nothing: the stage's cone is kept only while it steers (as it always was)."""

    def _inside(self, px: float, py: float, margin: float) -> bool:
        return margin <= px <= self.length - margin and margin <= py <= self.width - margin

    def direction(self, x, y, theta, gx, gy, approach, flat, speeds, v):
        """Along the line when lined up, else to beside or behind the ball by the field."""
        ux, uy = math.cos(approach), math.sin(approach)
        nx, ny = -uy, ux
        along, lateral = self.line_up(x, y, theta, gx, gy, approach)
        if self.lined_up:
            depth = -along - self.back
            pull = lateral / self.line_width * min(1.0, max(depth, 0.0) / LINE_FADE)
            _, nearest, _ = self.field.predicted(x, y, theta, flat, speeds, v)
            return ux - nx * pull, uy - ny * pull, nearest
        if along > -STAGE_FRONT:  # in front of the ball: to beside it, a little behind
            tx, ty = self._beside(gx, gy, ux, uy, 1.0 if lateral >= 0.0 else -1.0)
        else:
            tx, ty = self._behind(gx, gy, ux, uy)
        return self.field.direction(x, y, theta, tx, ty, None, flat, speeds, v)

    def _beside(self, gx, gy, ux, uy, side):
        """The point beside the ball on ``side`` (+1: left of the approach), a little
        behind it; against a wall, the other side's, or the nearest inside the field."""
        c, m, nx, ny = self.stage_clear, self.reach, -uy, ux
        tx, ty = gx + side * c * nx - STAGE_BACK * ux, gy + side * c * ny - STAGE_BACK * uy
        if self._inside(tx, ty, m):
            return tx, ty
        ox, oy = gx - side * c * nx - STAGE_BACK * ux, gy - side * c * ny - STAGE_BACK * uy
        if self._inside(ox, oy, m):
            return ox, oy
        return min(max(tx, m), self.length - m), min(max(ty, m), self.width - m)

    def _behind(self, gx, gy, ux, uy):
        """The point ``stage_distance`` behind the contact point, no further back than the
        walls leave room for the robot's square along the approach."""
        e = self.half * (abs(ux) + abs(uy))
        back = self.back + self.stage_distance
        for g, u, top in ((gx, ux, self.length), (gy, uy, self.width)):
            if u > PARALLEL:
                back = min(back, (g - e) / u)
            elif u < -PARALLEL:
                back = min(back, (g - (top - e)) / u)
        back = max(back, self.back)
        return gx - back * ux, gy - back * uy


def make(method: str, field: Field, robot, field_size: Sequence[float], *,
         ditch_gain: float, spiral_radius: float, spiral_gain: float,
         avoid_distance: float, avoid_width: float, stage_distance: float,
         stage_clear: float, line_width: float) -> ApproachMethod:
    """The approach method ``method`` ("ditch", "univector", else "stage") for ``robot``
    (a DiffDrive) on ``field``, with its settings (checked by the Navigator)."""
    back = robot.half + BALL_RADIUS
    if method == "ditch":
        return Ditch(field, back, ditch_gain)
    if method == "univector":
        return Univector(field, back, robot.size, spiral_radius, spiral_gain,
                         avoid_distance, avoid_width)
    return Stage(field, back, robot.half, robot.reach, field_size, stage_distance,
                 stage_clear, line_width)
