"""The Navigator's look-ahead along the field (``robot/field.py``), from one source.

``lookahead`` steps eq. (6) from the pose toward the goal ``steps`` times by ``delta``
(stopping at the goal or at a minimum), the force being eq. (2) and eq. (3) about each
centre (each felt ``margins[k]`` earlier where ``use_margins``; scaled by ρgⁿ, Ge & Cui,
where ``n``), the walls' barrier where ``walls``, and with ``ditch`` the paper's
approach (section 4): a ditch ½ k (distance from the approach line u)² on the approach
side of the goal, and a barrier, eq. (3) of reach ``d0b``, about the point (bx, by)
beyond the ball.

This one function is both engines: numba compiles it for ``engine="kernel"``, and
``engine="reference"`` runs its own Python, ``lookahead.py_func``, on plain floats and
lists (``centres`` flat [x0, y0, ...] either way; an array of float64 for the kernel).
The one callee, eq. (3)'s ``barrier_slope`` for the walls, is the compiled scalar source
under both (``fields.repulsive.barrier_slope``). The bit-exact twin tests
(``tests/robot/test_safety.py``) keep the compiled loop and its Python equal.

Before it, the obstacles' predicted places (``planners/field_core.predict``, which
``Field.predicted`` runs as Python): :func:`direction` is the Navigator's one call a
frame for the field, the prediction and the look-ahead together, the prediction being
``predict``'s own code compiled with CPython's ``hypot`` (``field_core.exact_hypot``:
numba's is libm's, which rounds differently). One call, not two, because a call costs
more than the prediction's arithmetic: about 1.3 µs to pass the look-ahead's 24
arguments, against 11 here with the field's settings packed once (:data:`FIELD`).
"""

from __future__ import annotations

import math
import types

import numba
import numpy as np

from pfnav.planners import field_core
from pfnav.planners.compiled.fields import barrier_slope

#: The slots of a Field's packed settings (``robot/field.py``'s ``Field.params``), in order:
#: the gains, the reach, Ge & Cui's exponent (0: the paper's barrier), the walls (1.0 or
#: 0.0), the field's size, the look-ahead's steps and step, the smallest distance, the
#: braking margins (1.0 or 0.0), the braking deceleration and the horizon.
FIELD = ("xi", "eta", "d0", "n", "walls", "length", "width", "steps", "delta", "floor",
         "relative", "brake", "horizon")
XI, ETA, D0, N, WALLS, LENGTH, WIDTH, STEPS, DELTA, FLOOR, RELATIVE, BRAKE, HORIZON = range(13)

#: ``field_core.exact_hypot`` compiled: ``math.hypot``'s bits under numba.
exact_hypot = numba.njit(cache=True, error_model="numpy")(field_core.exact_hypot)


def _bound(function, **names):
    """``function``'s own code (the same code object) with the globals ``names`` bound
    to others: how the compiled prediction reaches :data:`exact_hypot` where the Python
    calls ``math.hypot``."""
    return types.FunctionType(function.__code__, {**function.__globals__, **names},
                              function.__name__, function.__defaults__, function.__closure__)


#: ``field_core.predict`` compiled (its code, with ``hypot`` the exact one).
predict = numba.njit(cache=True, error_model="numpy")(
    _bound(field_core.predict, hypot=exact_hypot))


@numba.njit(cache=True, error_model="numpy")
def lookahead(x, y, gx, gy, centres, margins, use_margins, xi, eta, d0, n, walls, length,
              width, steps, delta, floor, ditch, ux, uy, bx, by, d0b, gain):
    """The point the descent reaches from (x, y): (px, py). ``centres`` flat;
    ``floor`` the smallest distance (MIN_DISTANCE); (ux, uy), (bx, by), ``d0b`` and
    ``gain`` (k) the ditch's where ``ditch``, else unread."""
    inv_d0 = 1.0 / d0
    tol2 = delta * delta
    px = x
    py = y
    m = len(centres) // 2
    for _ in range(steps):
        ex = px - gx
        ey = py - gy
        if ex * ex + ey * ey <= tol2:  # the goal reached (``planners.step.Goal``)
            break
        fx = -xi * (px - gx)
        fy = -xi * (py - gy)
        for k in range(m):
            vx = px - centres[2 * k]
            vy = py - centres[2 * k + 1]
            r2 = vx * vx + vy * vy
            margin = margins[k] if use_margins else 0.0
            if r2 > (d0 + margin) * (d0 + margin) or r2 == 0.0:
                continue
            r = math.sqrt(r2)
            d = r - margin
            d = d if d > floor else floor
            slope = eta * (1.0 / d - inv_d0) / (d * d * r)  # −∂U/∂d / r, eq. (3)
            if n:  # Ge & Cui: F1 n_OR + F2 n_RG, the barrier scaled by ρgⁿ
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
        if ditch:
            ax = px - gx
            ay = py - gy
            along = ax * ux + ay * uy
            if along < 0.0:  # behind the goal, on the approach side: the ditch
                fx -= gain * (ax - along * ux)
                fy -= gain * (ay - along * uy)
            vx = px - bx
            vy = py - by
            r = math.sqrt(vx * vx + vy * vy)
            if 0.0 < r <= d0b:
                d = max(r, floor)
                slope = eta * (1.0 / d - 1.0 / d0b) / (d * d * r)
                fx += slope * vx
                fy += slope * vy
        norm = math.sqrt(fx * fx + fy * fy)  # eq. (6)'s step (``planners.step.step``)
        if not (norm > 0.0 and math.isfinite(norm)):
            break
        px = px + delta * fx / norm
        py = py + delta * fy / norm
    return px, py


@numba.njit(cache=True, error_model="numpy")
def direction(x, y, theta, gx, gy, v, flat, speeds, moving, params, ditch):
    """``Field.direction`` in one call: the obstacles ``flat`` predicted (:data:`predict`,
    given ``speeds`` where ``moving``, the robot driving at ``v``), then the look-ahead
    toward (gx, gy) among them, with the paper's ditch where ``ditch`` holds its six
    terms (ux, uy, bx, by, d0b, k; empty: none). ``params`` a Field's (:data:`FIELD`).
    Returns (fx, fy, nearest): the vector to the point reached, the nearest one's
    distance."""
    relative = moving and params[RELATIVE] != 0.0
    centres = flat.copy()
    margins = np.empty(flat.size // 2 if relative else 0)
    nearest = predict(x, y, theta, flat, speeds, moving, v, relative, params[BRAKE],
                      params[HORIZON], centres, margins)
    n, steps, walls = int(params[N]), int(params[STEPS]), params[WALLS] != 0.0
    if ditch.size == 0:
        px, py = lookahead(x, y, gx, gy, centres, margins, relative, params[XI], params[ETA],
                           params[D0], n, walls, params[LENGTH], params[WIDTH], steps,
                           params[DELTA], params[FLOOR], False, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0)
    else:
        px, py = lookahead(x, y, gx, gy, centres, margins, relative, params[XI], params[ETA],
                           params[D0], n, walls, params[LENGTH], params[WIDTH], steps,
                           params[DELTA], params[FLOOR], True, ditch[0], ditch[1], ditch[2],
                           ditch[3], ditch[4], ditch[5])
    return px - x, py - y, nearest
