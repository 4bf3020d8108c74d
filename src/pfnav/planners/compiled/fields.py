"""The field's terms compiled: eq. (3)'s barrier and its gradient for one obstacle.

The scalar slope is one source (``fields.repulsive.barrier_slope`` compiled), for both
distances and the walls. Two sources remain for the gradient: the reference terms
(``fields/repulsive.py``) are vectorised over every obstacle at once (``barrier`` on
``(..., K)`` distances), the readable form of eq. (3)–(4), which a loop's ``py_func``
would not be.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from pfnav.fields import repulsive
from pfnav.geometry import SQUARE
from pfnav.planners.compiled.geometry import box_sdf
from pfnav.planners.compiled.layout import (
    ATTRACTIVE,
    BODY,
    BOUND,
    D0,
    END,
    ETA,
    FIRST,
    OFFSET,
    REPULSIVE,
    WALLS,
)

#: Eq. (3)'s derivative in d, the one scalar source (``fields.repulsive.barrier_slope``)
#: compiled: −η (1/d − 1/d0) / d² for d ≤ d0 (d floored), else 0.
barrier_slope = numba.njit(cache=True, error_model="numpy", inline="always")(
    repulsive.barrier_slope)


@numba.njit(cache=True, error_model="numpy", inline="always")
def _direction(vx, vy, r):
    """∇r = v / r for the distance r = ‖v‖ from a centre; (0, 0) at the centre itself."""
    if r > 0.0:
        return vx / r, vy / r
    return 0.0, 0.0


@numba.njit(cache=True, error_model="numpy", inline="always")
def centre_repulse(vx, vy, r2, eta, d0):
    """∇ of eq. (3) at the centre distance r = √r2 from an obstacle within d0, v = q − c.

    The reference's operations in its order: the path is chaotic where it chatters along
    a d0 boundary, so a last-bit difference here can grow to millimetres."""
    r = math.sqrt(r2)
    gx, gy = _direction(vx, vy, r)
    slope = barrier_slope(r, eta, d0)
    return slope * gx, slope * gy


@numba.njit(cache=True, error_model="numpy", inline="always")
def repulse(qx, qy, cx, cy, kind, half, oc, os_, bound, eta, d0, body, offset):
    """∇ of eq. (3) for one obstacle at q; (0, 0) beyond its influence radius.

    −η (1/d − 1/d0) (1/d²) ∇d, with ∇d = v/r for the centre distance (v = q − c).
    """
    vx = qx - cx
    vy = qy - cy
    r2 = vx * vx + vy * vy
    # d ≥ r − bound − offset (body) or d = r (centre): no contribution past this radius.
    reach = d0 + offset + bound if body else d0
    if r2 > reach * reach * (1.0 + 1e-12):
        return 0.0, 0.0
    if not body:
        return centre_repulse(vx, vy, r2, eta, d0)
    if kind == SQUARE:
        d, glx, gly = box_sdf(oc * vx + os_ * vy, -os_ * vx + oc * vy, half)
        gx = oc * glx - os_ * gly
        gy = os_ * glx + oc * gly
    else:
        r = math.sqrt(r2)
        gx, gy = _direction(vx, vy, r)
        d = r - half
    slope = barrier_slope(d - offset, eta, d0)
    return slope * gx, slope * gy


@numba.njit(cache=True, error_model="numpy")
def field_radius(kinds, terms, fob):
    """The largest influence radius of the repulsive terms (see the module's docstring)."""
    radius = 0.0
    for t in range(kinds.shape[0]):
        if kinds[t] != REPULSIVE:
            continue
        r = terms[t, D0]
        if terms[t, BODY] > 0.5:
            bound = 0.0
            for j in range(int(terms[t, FIRST]), int(terms[t, END])):
                bound = max(bound, fob[j, BOUND])
            r = terms[t, D0] + terms[t, OFFSET] + bound
        radius = max(radius, r)
    return radius


@numba.njit(cache=True, error_model="numpy", inline="always")
def term_settings(terms, t):
    """A repulsive term's settings as the compiled descent's repulsion takes them: η, d0,
    whether at the body distance, the offset, its first and end obstacle rows."""
    return (terms[t, ETA], terms[t, D0], terms[t, BODY] > 0.5, terms[t, OFFSET],
            int(terms[t, FIRST]), int(terms[t, END]))


@numba.njit(cache=True, error_model="numpy")
def canonical_terms(kinds):
    """Whether the field is at most one attractive, one repulsive and one walls term, in
    that order (every scenario's own field, ``pack_scenario``), and their indices (−1:
    none); where it is not, the loop goes over the terms as they come."""
    found = np.full(3, -1, dtype=np.int64)
    last = -1
    for t in range(kinds.shape[0]):
        kind = kinds[t]
        if kind <= last or kind > WALLS:
            return False, -1, -1, -1
        found[kind] = t
        last = kind
    return True, found[ATTRACTIVE], found[REPULSIVE], found[WALLS]


@numba.njit(cache=True, error_model="numpy", inline="always")
def walls_gradient(x, y, eta, d0, off, length, width):
    """The gradient of a Walls term (η, d0, offset, the field's length and width) at
    (x, y): eq. (3) about each of the four walls."""
    gx = barrier_slope(x - off, eta, d0) - barrier_slope(length - x - off, eta, d0)
    gy = barrier_slope(y - off, eta, d0) - barrier_slope(width - y - off, eta, d0)
    return gx, gy
