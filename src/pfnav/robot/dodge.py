"""Out of the way of a robot that will run into ours.

The other robots are not ours to steer, and in the benchmark they move blindly: a field
that only steers toward the ball is run into from the side and from behind. Where a
moving robot will come within contact of ours within a horizon, at their present
velocities (the closest approach t* = −Δp·Δv / ‖Δv‖²), the Navigator leaves its field for
that frame and drives across the other's relative motion, to the side away from where it
would pass.
"""

from __future__ import annotations

import math


def way_out(x: float, y: float, vx: float, vy: float, centres: list[float],
            speeds: list[float], contact: float, horizon: float,
            still: float) -> tuple[float, float] | None:
    """The direction out of the path of the soonest robot that will pass within
    ``contact`` of (x, y) within ``horizon`` seconds, or None. ``centres`` and ``speeds``
    are flat [x0, y0, ...]; (vx, vy) is our robot's velocity; robots slower than
    ``still`` are left to the field."""
    worst = None
    for k in range(0, min(len(centres), len(speeds)), 2):
        if abs(speeds[k]) < still and abs(speeds[k + 1]) < still:
            continue  # a robot standing still is the field's to go round
        px, py = centres[k] - x, centres[k + 1] - y
        dvx, dvy = speeds[k] - vx, speeds[k + 1] - vy
        dv2 = dvx * dvx + dvy * dvy
        if dv2 <= 0.0:
            continue
        t = -(px * dvx + py * dvy) / dv2
        if not 0.0 < t < horizon:
            continue
        cx, cy = px + dvx * t, py + dvy * t  # where it passes, relative to us
        if math.hypot(cx, cy) < contact and (worst is None or t < worst[0]):
            nx, ny = -dvy, dvx  # across its relative motion, away from where it passes
            if nx * cx + ny * cy > 0.0:
                nx, ny = -nx, -ny
            worst = (t, nx, ny)
    return None if worst is None else (worst[1], worst[2])
