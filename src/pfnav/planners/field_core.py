"""The Navigator's field's prediction (``robot/field.py``), written once, and CPython's
``math.hypot`` in the subset numba compiles.

* :func:`predict` places the other robots where the field takes them (each at its
  closest approach within the horizon, and its braking margin while it comes closer) and
  finds the nearest one's distance. ``robot/field.py`` runs it as Python (``Field.predicted``);
  ``compiled/lookahead.py`` compiles this very code (its ``__code__``) into the one call
  that also runs the look-ahead, with its global ``hypot`` bound to the compiled
  :func:`exact_hypot` instead of ``math.hypot``.
* :func:`exact_hypot` is CPython 3.11's two-argument ``math.hypot`` (``vector_norm`` in
  ``Modules/mathmodule.c``: the squares summed exactly in two parts, Dekker's split, the
  square root with one differential correction), step by step. numba's own ``math.hypot``
  is libm's, which differs from CPython's in the last bit for about 0.6 % of inputs: so a
  compiled prediction would not give the Python's bits. ``tests/robot/test_field_kernel.py``
  holds the two equal to the bit on millions of random pairs. It is never called from
  Python (``math.hypot`` is the same and faster there).

Nothing here imports numba; the compiled package imports nothing from ``robot``.
"""

from __future__ import annotations

import math

#: The name :func:`predict` calls: ``math.hypot`` as Python, :func:`exact_hypot` compiled.
hypot = math.hypot
#: Dekker's splitting constant, 2**27 + 1: a double split into two halves of 26 bits.
SPLIT = 134217729.0
#: The smallest normal double: a norm of subnormals is scaled up by it first.
TINY = 2.2250738585072014e-308


def exact_hypot(x: float, y: float) -> float:
    """√(x² + y²) as CPython 3.11's ``math.hypot(x, y)`` rounds it, in plain float
    operations (no fused multiply-add: numba does not contract)."""
    ax = abs(x)
    ay = abs(y)
    if math.isinf(ax) or math.isinf(ay):
        return math.inf
    if math.isnan(ax) or math.isnan(ay):
        return math.nan
    top = ax if ax > ay else ay
    if top == 0.0:
        return top
    _, e = math.frexp(top)
    factor = 1.0
    if e < -1023:  # subnormals: made normal first
        factor = TINY
        ax = ax / factor
        ay = ay / factor
        _, e = math.frexp(top / factor)
    scale = math.ldexp(1.0, -e)
    csum = 1.0
    frac1 = 0.0
    frac2 = 0.0
    for v in (ax, ay):
        v = v * scale  # lossless scaling
        p = v * v  # the square, and its rounding error exactly (Dekker)
        vv = v * SPLIT
        vh = vv - (vv - v)
        vl = v - vh
        lo = vl * vl - (((p - vh * vh) - vl * vh) - vh * vl)
        hi = csum + p  # lossless addition (|csum| ≥ |p|)
        frac2 += (csum - hi) + p
        csum = hi
        frac1 += lo
    h = math.sqrt(csum - 1.0 + (frac1 + frac2))
    m = -h
    p = m * h
    mm = m * SPLIT
    mh = mm - (mm - m)
    ml = m - mh
    hh = h * SPLIT
    hh2 = hh - (hh - h)
    hl = h - hh2
    lo = ml * hl - (((p - mh * hh2) - ml * hh2) - mh * hl)
    hi = csum + p
    frac2 += (csum - hi) + p
    csum = hi
    frac1 += lo
    h += (csum - 1.0 + (frac1 + frac2)) / (2.0 * h)  # the differential correction
    return factor * (h / scale) if factor != 1.0 else h / scale


def predict(x, y, theta, flat, speeds, moving, v, relative, brake, horizon, centres,
            margins):
    """The field's obstacles for a robot at (x, y), heading θ, driving at ``v``: each of
    ``flat`` ([x0, y0, ...]) at its closest approach within ``horizon`` (s), given
    ``speeds`` (flat, read where ``moving``), written into ``centres`` (a copy of
    ``flat``, changed in place); with ``relative`` (and ``moving``), each one's braking
    distance (``brake`` m/s²) while it comes closer into ``margins`` (one a robot).
    Returns the nearest predicted centre's distance (inf where there is none)."""
    if moving:
        vrx = v * math.cos(theta)
        vry = v * math.sin(theta)
        if relative:
            for k in range(0, len(flat), 2):
                ox = flat[k] - x
                oy = flat[k + 1] - y
                r = hypot(ox, oy)
                closing = ((vrx - speeds[k]) * ox + (vry - speeds[k + 1]) * oy) / r \
                    if r > 0.0 else 0.0
                margins[k // 2] = closing * closing / (2.0 * brake) if closing > 0.0 \
                    else 0.0
        for k in range(0, len(flat), 2):
            ovx = speeds[k]
            ovy = speeds[k + 1]
            dvx = ovx - vrx
            dvy = ovy - vry
            dv2 = dvx * dvx + dvy * dvy
            if dv2 > 0.0:
                t = -((flat[k] - x) * dvx + (flat[k + 1] - y) * dvy) / dv2
                # min(max(t, 0.0), horizon) written out (the same choices, NaN too).
                if 0.0 > t:
                    t = 0.0
                if horizon < t:
                    t = horizon
                centres[k] += ovx * t
                centres[k + 1] += ovy * t
    nearest = math.inf
    for k in range(0, len(centres), 2):
        d = hypot(x - centres[k], y - centres[k + 1])
        if d < nearest:  # min(nearest, d)
            nearest = d
    return nearest
