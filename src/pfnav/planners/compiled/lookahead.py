"""The Navigator's look-ahead compiled: the twin of ``Navigator._field`` without an
approach (``robot/navigator.py``), the same arithmetic in the same order, so that the
point the field leads to is the reference's to the bit.

``lookahead`` steps eq. (6) from the pose toward the goal ``steps`` times by ``delta``
(stopping at the goal or at a minimum), the force being eq. (2) and eq. (3) about each
centre (each felt ``margins[k]`` earlier where ``use_margins``; scaled by ρgⁿ, Ge & Cui,
where ``n``), and the walls' barrier where ``walls``.
"""

from __future__ import annotations

import math

import numba

from pfnav.planners.compiled.fields import barrier_slope


@numba.njit(cache=True, error_model="numpy")
def lookahead(x, y, gx, gy, centres, margins, use_margins, xi, eta, d0, n, walls, length,
              width, steps, delta, floor):
    """The point the descent reaches from (x, y): (px, py). ``centres`` (M, 2);
    ``floor`` the smallest distance (MIN_DISTANCE)."""
    inv_d0 = 1.0 / d0
    tol2 = delta * delta
    px = x
    py = y
    m = centres.shape[0]
    for _ in range(steps):
        ex = px - gx
        ey = py - gy
        if ex * ex + ey * ey <= tol2:
            break
        fx = -xi * (px - gx)
        fy = -xi * (py - gy)
        for k in range(m):
            vx = px - centres[k, 0]
            vy = py - centres[k, 1]
            r2 = vx * vx + vy * vy
            margin = margins[k] if use_margins else 0.0
            if r2 > (d0 + margin) * (d0 + margin) or r2 == 0.0:
                continue
            r = math.sqrt(r2)
            d = r - margin
            d = d if d > floor else floor
            slope = eta * (1.0 / d - inv_d0) / (d * d * r)
            if n:
                gex = gx - px
                gey = gy - py
                rho_g = math.sqrt(gex * gex + gey * gey)
                if rho_g > 0.0:
                    excess = 1.0 / d - inv_d0
                    f2 = 0.5 * n * eta * excess * excess * rho_g ** (n - 1) / rho_g
                    fx += slope * rho_g ** n * vx + f2 * gex
                    fy += slope * rho_g ** n * vy + f2 * gey
                continue
            fx += slope * vx
            fy += slope * vy
        if walls:
            for w in range(4):
                if w == 0:
                    d, nx, ny = px, 1.0, 0.0
                elif w == 1:
                    d, nx, ny = length - px, -1.0, 0.0
                elif w == 2:
                    d, nx, ny = py, 0.0, 1.0
                else:
                    d, nx, ny = width - py, 0.0, -1.0
                d = max(d, floor)
                if d <= d0:
                    slope = -barrier_slope(d, eta, d0)  # the push, η (1/d − 1/d0) / d²
                    fx += slope * nx
                    fy += slope * ny
        norm = math.sqrt(fx * fx + fy * fy)
        if not (norm > 0.0 and math.isfinite(norm)):
            break
        px = px + delta * fx / norm
        py = py + delta * fy / norm
    return px, py
