"""The VSSS field in the field's frame (origin at a corner, x along the 1.5 m side): its
walls with the corner triangles and the goals, the goal areas, the marks, and the
mirror that shows a team the field as if it attacked +x.

Sources (``docs/references.md#field``): the league (field 1.5 × 1.3 m, goals 0.4 × 0.1 m,
goal area 0.7 m wide and 0.15 m deep, ball radius 0.0215 m, kick-off places); the IEEE VSSS
rules for the 7 cm corner triangles, the centre circle (0.2 m in radius) and the free-ball
marks (0.375 m from the centre along x and 0.4 m along y).
"""

from __future__ import annotations

import math

from pfnav.units import wrap

LENGTH = 1.5
WIDTH = 1.3
GOAL_WIDTH = 0.4
GOAL_DEPTH = 0.1
CORNER = 0.07
AREA_WIDTH = 0.7
AREA_DEPTH = 0.15
BALL_RADIUS = 0.0215
CENTRE = (0.5 * LENGTH, 0.5 * WIDTH)
#: The centre circle's radius (m).
CENTRE_RADIUS = 0.2
#: The posts' y: the goal mouth spans (POST_LOW, POST_HIGH) at x = 0 and x = LENGTH.
POST_LOW = 0.5 * (WIDTH - GOAL_WIDTH)
POST_HIGH = 0.5 * (WIDTH + GOAL_WIDTH)
#: Free-ball marks, from the centre.
FREE_BALL_X = 0.375
FREE_BALL_Y = 0.4
#: Kick-off places, distance from the centre along x in the team's own half (VSSReferee):
#: goalkeeper, supporter (the defender), attacker.
KICK_OFF = {"goalkeeper": 0.675, "defender": 0.4, "attacker": 0.2}


def outline() -> list[tuple[float, float]]:
    """The inside of the walls as one closed polygon, anticlockwise: the four walls with
    their corner triangles, and the two goals as pockets behind the goal lines."""
    L, W, c, d = LENGTH, WIDTH, CORNER, GOAL_DEPTH
    lo, hi = POST_LOW, POST_HIGH
    return [(c, 0.0), (L - c, 0.0), (L, c), (L, lo), (L + d, lo), (L + d, hi), (L, hi),
            (L, W - c), (L - c, W), (c, W), (0.0, W - c), (0.0, hi), (-d, hi), (-d, lo),
            (0.0, lo), (0.0, c)]


def inside(x: float, y: float, margin: float = 0.0) -> bool:
    """Whether (x, y) lies inside the walls (goals included) by at least ``margin``."""
    pts = outline()
    n = len(pts)
    hit = False
    for k in range(n):
        (x1, y1), (x2, y2) = pts[k], pts[(k + 1) % n]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            hit = not hit
    if not hit or margin <= 0.0:
        return hit
    for k in range(n):
        (x1, y1), (x2, y2) = pts[k], pts[(k + 1) % n]
        ex, ey = x2 - x1, y2 - y1
        t = min(max(((x - x1) * ex + (y - y1) * ey) / (ex * ex + ey * ey), 0.0), 1.0)
        if math.hypot(x - x1 - t * ex, y - y1 - t * ey) < margin:
            return False
    return True


def in_goal_area(x: float, y: float, left: bool) -> bool:
    """Whether (x, y) lies in the goal area in front of the left (x = 0) or right goal."""
    depth = x if left else LENGTH - x
    return -GOAL_DEPTH <= depth <= AREA_DEPTH and abs(y - CENTRE[1]) <= 0.5 * AREA_WIDTH


def mirror_poses(poses) -> list[tuple[float, float, float]]:
    """Poses (x, y, θ) seen from the other end: the half turn about the centre,
    (L − x, W − y, θ + π). A half turn keeps left and right, so wheel speeds are the same
    in both views. Plain floats: it runs each tick for the team on the right."""
    out = []
    for x, y, th in poses:
        out.append((LENGTH - x, WIDTH - y, wrap(th + math.pi)))
    return out
