"""How the Navigator arrives at the ball along an approach direction, besides the
paper's ditch (which is part of its field, ``Navigator._field``).

* ``univector``: the univector field (Kim et al. 2001), turned away from the nearest
  robot as Lim et al. (2008) compose it;
* ``stage``: round the ball by the side the robot is on, to a point behind it by the
  paper's field (so every robot's repulsion is kept), then along the line through the
  ball from within a cone behind it (``line_up``).

Each is a function of the Navigator (its settings and what it keeps between frames) and
a frame's plain inputs; each returns the direction to go (fx, fy) and the nearest
robot's distance, as the field does.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from pfnav.robot.univector import feasible_approach, move_to_goal
from pfnav.units import wrap

#: IEEE VSSS: a golf ball's radius (m).
BALL_RADIUS = 0.0215
#: On the line behind the ball, the pull back onto it fades over the last this much of
#: the way (m): met off centre, the ball is still met by the face, but met turned, it is
#: not.
LINE_FADE = 0.05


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
    if abs(a) < 1e-12:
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


def univector(nav, x, y, theta, gx, gy, approach, flat, speeds):
    """``Navigator.approach_direction`` on a frame's plain inputs: the univector field's
    direction, turned away from the nearest robot (Lim et al. 2008).

    In the ball's frame (x along the approach), a hyperbolic spiral about (0, +de),
    anticlockwise, holds the points above it and one about (0, −de), clockwise, those
    below: both arrive at the ball along +x; between them the two directions are blended
    by height. Spiral: φ = θ ± (π/2)(2 − (de + kr)/(ρ + kr)) for ρ > de, θ ± (π/2)√(ρ/de)
    within, about the spiral's centre. A robot at distance R (taken at its closest
    approach, as the field's are) turns the direction away from it by the weight
    G = exp(−(R − dmin)² / 2σ²) (1 within dmin)."""
    c, s = math.cos(approach), math.sin(approach)
    # The spirals meet where the robot's centre is when its front face touches the
    # ball moving along the approach: half a body and the ball's radius behind it.
    back = nav.robot.half + BALL_RADIUS
    tx, ty = gx - back * c, gy - back * s
    px = c * (x - tx) + s * (y - ty)
    py = -s * (x - tx) + c * (y - ty)
    phi = move_to_goal(px, py, nav.spiral_radius, nav.spiral_gain) + approach
    centres, nearest, _ = nav._predicted(x, y, theta, flat, speeds)
    if centres:
        k = min(range(0, len(centres), 2),
                key=lambda j: (x - centres[j]) ** 2 + (y - centres[j + 1]) ** 2)
        away = math.atan2(y - centres[k + 1], x - centres[k])
        # R: the gap between the two robots' faces (centres a body's side apart).
        r = math.hypot(x - centres[k], y - centres[k + 1]) - nav.robot.size
        dmin, sigma = nav.avoid_distance, nav.avoid_width
        g = 1.0 if r <= dmin else math.exp(-((r - dmin) ** 2) / (2.0 * sigma * sigma))
        phi += g * wrap(away - phi)
    return math.cos(phi), math.sin(phi), nearest


def fit(nav, gx: float, gy: float, approach: float | None, retry: bool) -> float | None:
    """The approach the walls allow nearest ``approach`` (``univector.feasible_approach``)
    with the Navigator's first run-up, or its retry's (None: none asked)."""
    if approach is None:
        return None
    run_up = nav.approach_retry if retry else nav.approach_run_up
    return feasible_approach(gx, gy, float(approach), nav.robot.half + BALL_RADIUS, run_up,
                             nav.robot.reach, *nav.field_size)


def _inside(nav, px: float, py: float, margin: float) -> bool:
    length, width = nav.field_size
    return margin <= px <= length - margin and margin <= py <= width - margin


def line_up(nav, x, y, theta, gx, gy, approach):
    """Whether the robot is lined up behind the ball (``lined_up``, with hysteresis):
    within a cone behind where its face meets the ball along the approach, and turned
    along it (either face) unless there is room to turn. Returns the robot's place in
    the ball's frame: (along the approach, lateral)."""
    ux, uy = math.cos(approach), math.sin(approach)
    ax, ay = x - gx, y - gy
    along, lateral = ax * ux + ay * uy, -ax * uy + ay * ux
    depth = -along - (nav.robot.half + BALL_RADIUS)  # behind the contact point
    heading = abs(wrap(theta - approach))
    heading = min(heading, math.pi - heading)  # either face
    if nav.lined_up:
        nav.lined_up = depth > -0.03 and abs(lateral) <= 0.03 + 0.7 * max(depth, 0.0)
    else:
        nav.lined_up = (depth >= -0.01 and abs(lateral) <= 0.015 + 0.47 * depth
                         and (heading < 0.6 or depth > 0.04))
    return along, lateral


def stage(nav, x, y, theta, gx, gy, approach, flat, speeds):
    """The staged approach: round the ball by the side the robot is on, to a point
    ``stage_distance`` behind where its face meets the ball, by the paper's field
    (which keeps every robot's repulsion); from within the cone behind the ball, along
    the line through it (``lined_up``), a line-following field: u − n (lateral /
    ``line_width``), the pull fading over the last ``LINE_FADE``. The places it goes by
    are kept inside the field: the other side of the ball where the robot's own is
    against a wall, and the point behind it no further back than the walls allow."""
    ux, uy = math.cos(approach), math.sin(approach)
    nx, ny = -uy, ux
    along, lateral = line_up(nav, x, y, theta, gx, gy, approach)
    if nav.lined_up:
        depth = -along - (nav.robot.half + BALL_RADIUS)
        pull = lateral / nav.line_width * min(1.0, max(depth, 0.0) / LINE_FADE)
        fx, fy = ux - nx * pull, uy - ny * pull
        _, nearest, _ = nav._predicted(x, y, theta, flat, speeds)
        return fx, fy, nearest
    side = 1.0 if lateral >= 0.0 else -1.0
    if along > -0.02:  # in front of the ball: to beside it, a little behind, first
        c, m = nav.stage_clear, nav.robot.reach
        tx, ty = gx + side * c * nx - 0.05 * ux, gy + side * c * ny - 0.05 * uy
        if not _inside(nav, tx, ty, m):  # against a wall: by the other side, or inside
            ox, oy = gx - side * c * nx - 0.05 * ux, gy - side * c * ny - 0.05 * uy
            length, width = nav.field_size
            tx, ty = (ox, oy) if _inside(nav, ox, oy, m) else (
                min(max(tx, m), length - m), min(max(ty, m), width - m))
    else:
        # No further back than the walls leave room for its square along the approach.
        e, (length, width) = nav.robot.half * (abs(ux) + abs(uy)), nav.field_size
        back = nav.robot.half + BALL_RADIUS + nav.stage_distance
        for g, u, top in ((gx, ux, length), (gy, uy, width)):
            if u > 1e-9:
                back = min(back, (g - e) / u)
            elif u < -1e-9:
                back = min(back, (g - (top - e)) / u)
        back = max(back, nav.robot.half + BALL_RADIUS)
        tx, ty = gx - back * ux, gy - back * uy
    return nav._field(x, y, theta, tx, ty, flat, speeds, None)

