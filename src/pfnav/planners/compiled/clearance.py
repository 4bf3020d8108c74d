"""A path's clearance, measured after the loop: its smallest footprint-to-body gap.

Equal to ``World.clearance(path).min()``: the poses too far from each body to matter are
skipped, and the rest are measured exactly in vectorised runs.

Two sources: the reference is ``World.clearance`` (NumPy over every pose and body,
``pfnav/geometry.py``); this one skips by distance bounds along the track, a different
algorithm with the same minimum, which a test checks against every gap measured.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from pfnav.geometry import SQUARE
from pfnav.planners.compiled.geometry import (
    box_value,
    footprint_gap,
    square_apart,
    square_frames,
)
from pfnav.planners.compiled.layout import BOUND, COS, CX, CY, HALF, KIND, SIN

#: Extra radius, beyond the collision broad phase, the clearance query looks at; a
#: clearance found below it is exact, one above it is checked against every obstacle.
CLEARANCE_MARGIN = 0.15

@numba.njit(cache=True, error_model="numpy", inline="always")
def unit_at(track, i):
    """The heading's unit vector at pose i: its chord (``track[2:4, i]``) normalised."""
    dx = track[2, i]
    dy = track[3, i]
    inv = 1.0 / math.sqrt(dx * dx + dy * dy)
    return dx * inv, dy * inv


@numba.njit(cache=True, error_model="numpy")
def run_gaps(track, a, b, cx, cy, kind, h, oc, os_, rh, out, bar):
    """The smallest exact gap of poses a … b − 1 to one body, where it is below ``bar``
    (else a value of at least ``bar``: the caller keeps the smaller of the two).

    A square body: the separating-axis distance of each pose first (a lower bound of its
    gap), in a loop with no branch, so that it is vectorised; then the exact gap of the
    poses whose bound is below ``bar`` only (on paper-1, 15 of the 469 poses in reach of
    the nearest body). The others cannot be nearer than ``bar``. A point or a disc: the
    exact gap of every pose, vectorised."""
    if kind == SQUARE:
        for i in range(a, b):
            rc, rs = unit_at(track, i)
            out[i - a] = square_frames(cx - track[0, i], cy - track[1, i], rc, rs, rh, h, oc,
                                       os_)[0]
        best = math.inf
        for k in range(b - a):
            if out[k] < bar:
                i = a + k
                rc, rs = unit_at(track, i)
                sep, lx, ly, bx, by, cr, sr = square_frames(cx - track[0, i], cy - track[1, i],
                                                             rc, rs, rh, h, oc, os_)
                best = min(best, square_apart(sep, lx, ly, bx, by, cr, sr, rh, h))
        return best
    else:
        for i in range(a, b):
            rc, rs = unit_at(track, i)
            vx = cx - track[0, i]
            vy = cy - track[1, i]
            out[i - a] = box_value(rc * vx + rs * vy, -rs * vx + rc * vy, rh) - h
    best = math.inf
    for k in range(b - a):
        if out[k] < best:
            best = out[k]
    return best


#: Every how many poses the clearance pass looks for a first, rough minimum.
CLEARANCE_SAMPLE = 8


@numba.njit(cache=True, error_model="numpy")
def path_clearance(track, n, wob, rh, stride, bodies, count):
    """The smallest footprint-to-body gap over poses 0 … n − 1 (headings from their chords)
    and the bodies ``bodies[:count]`` (rows of ``wob``), exact; ``stride`` bounds the
    distance between successive poses.

    A first estimate (the gap at each body's nearest pose among every
    CLEARANCE_SAMPLE-th) sets the bar; then, body by body, the poses whose centre
    distance r exceeds (bound + reach + best) cannot beat the best (the bounding discs
    are apart by more) and are skipped, (r − that) / stride at a time, and the runs of
    poses left are measured exactly, in one vectorised pass each."""
    best = math.inf
    if count == 0:
        return best
    reach = rh * math.sqrt(2.0)
    for jj in range(count):
        j = bodies[jj]
        cx = wob[j, CX]
        cy = wob[j, CY]
        near = 0
        near2 = math.inf
        for i in range(0, n, CLEARANCE_SAMPLE):
            vx = cx - track[0, i]
            vy = cy - track[1, i]
            r2 = vx * vx + vy * vy
            if r2 < near2:
                near2 = r2
                near = i
        rc, rs = unit_at(track, near)
        best = min(best, footprint_gap(track[0, near], track[1, near], rc, rs, rh, cx, cy,
                                        wob[j, KIND], wob[j, HALF], wob[j, COS],
                                        wob[j, SIN], math.inf))
    out = np.empty(n)
    for jj in range(count):
        j = bodies[jj]
        cx = wob[j, CX]
        cy = wob[j, CY]
        bound = wob[j, BOUND]
        i = 0
        while i < n:
            limit = (bound + reach + max(best, 0.0)) * (1.0 + 1e-12)
            vx = cx - track[0, i]
            vy = cy - track[1, i]
            r2 = vx * vx + vy * vy
            if r2 > limit * limit:
                i += max(1, int((math.sqrt(r2) - limit) / stride))
                continue
            a = i
            i += 1
            while i < n:
                vx = cx - track[0, i]
                vy = cy - track[1, i]
                if vx * vx + vy * vy > limit * limit:
                    break
                i += 1
            best = min(best, run_gaps(track, a, i, cx, cy, wob[j, KIND],
                                       wob[j, HALF], wob[j, COS], wob[j, SIN], rh, out, best))
    return best


@numba.njit(cache=True, error_model="numpy")
def clearance_all(track, n, wob, rh, stride, best):
    """The path's smallest gap over every body, at most ``best`` (a check of a clearance
    the grid's neighbour lists could not vouch for): the bodies farther from the path's
    bounding box than best (less their bounds and the reach) are skipped, the others go
    to ``path_clearance``."""
    reach = rh * math.sqrt(2.0)
    x0 = track[0, 0]
    x1 = x0
    y0 = track[1, 0]
    y1 = y0
    for i in range(n):
        x0 = min(x0, track[0, i])
        x1 = max(x1, track[0, i])
        y0 = min(y0, track[1, i])
        y1 = max(y1, track[1, i])
    near = np.empty(wob.shape[0], dtype=np.int64)
    count = 0
    for j in range(wob.shape[0]):
        bx = max(x0 - wob[j, CX], 0.0, wob[j, CX] - x1)
        by = max(y0 - wob[j, CY], 0.0, wob[j, CY] - y1)
        if math.sqrt(bx * bx + by * by) - wob[j, BOUND] - reach < best:
            near[count] = j
            count += 1
    return min(best, path_clearance(track, n, wob, rh, stride, near, count))
