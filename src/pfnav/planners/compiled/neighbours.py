"""Neighbour lists: obstacles bucketed in a uniform grid once per plan, then gathered.

Past a few dozen obstacles the compiled descent reads neighbour lists: the obstacles
within reach + a margin of where the list was gathered, gathered again once the robot
has moved the margin away (every few dozen steps), so that a step costs what the
obstacles near the robot cost.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from pfnav.planners.compiled.layout import (
    BODY,
    BOUND,
    CX,
    CY,
    D0,
    GRID_MIN_OBSTACLES,
    OFFSET,
    TERM,
)

#: Obstacles per grid cell, on average, at most (cells are queried only to gather the
#: neighbour lists, every few dozen steps).
GRID_LOAD = 4.0
# Entries of a grid's geometry (what ``build_grid`` returns first): the lower corner, one
# over the cell width, the cells along x and y, the largest bounding radius.
GEO_X0, GEO_Y0, GEO_INV, GEO_NX, GEO_NY, GEO_WIDEST = range(6)
@numba.njit(cache=True, error_model="numpy")
def build_grid(ob, radius, use_grid):
    """Cells at least ``radius`` wide (and no more of them than one per GRID_LOAD
    obstacles) over the obstacle centres. Returns (x0, y0, 1 / cell width, nx, ny, the
    largest bounding radius), cell starts, items (obstacle indices, cell by cell).
    Without ``use_grid``: one cell that holds every obstacle in order, which the queries
    always visit."""
    m = ob.shape[0]
    widest = 0.0
    for j in range(m if m <= GRID_MIN_OBSTACLES or not use_grid else 0):
        widest = max(widest, ob[j, BOUND])
    if m == 0 or not use_grid:
        starts = np.zeros(2, dtype=np.int64)
        starts[1] = m
        return np.array([0.0, 0.0, 1.0 / max(radius, 1e-9), 1.0, 1.0, widest]), starts, \
            np.arange(m).astype(np.int64)
    x0 = ob[0, CX]
    y0 = ob[0, CY]
    x1 = x0
    y1 = y0
    for j in range(m):  # one pass over the rows: they are many
        cx = ob[j, CX]
        cy = ob[j, CY]
        if cx < x0:
            x0 = cx
        if cx > x1:
            x1 = cx
        if cy < y0:
            y0 = cy
        if cy > y1:
            y1 = cy
        if ob[j, BOUND] > widest:
            widest = ob[j, BOUND]
    h = max(radius, 1e-9)
    area = max(x1 - x0, h) * max(y1 - y0, h)
    h = max(h, math.sqrt(area * GRID_LOAD / m))
    inv = 1.0 / h
    nx = int((x1 - x0) * inv) + 1
    ny = int((y1 - y0) * inv) + 1
    cell = np.empty(m, dtype=np.int64)
    starts = np.zeros(nx * ny + 1, dtype=np.int64)
    for j in range(m):
        # Offsets from the lower corner are ≥ 0: truncation is span's floor.
        ix = min(int((ob[j, CX] - x0) * inv), nx - 1)
        iy = min(int((ob[j, CY] - y0) * inv), ny - 1)
        cell[j] = iy * nx + ix
        starts[cell[j] + 1] += 1
    for c in range(nx * ny):
        starts[c + 1] += starts[c]
    fill = starts[:-1].copy()
    items = np.empty(m, dtype=np.int64)
    for j in range(m):
        items[fill[cell[j]]] = j
        fill[cell[j]] += 1
    return np.array([x0, y0, inv, nx, ny, widest]), starts, items


@numba.njit(cache=True, error_model="numpy", inline="always")
def span(v, v0, inv, n, radius, use_grid):
    """The cells [lo, hi] along one axis that meet [v − radius, v + radius] (``inv``: one
    over the cell width; the same rounding as the build, so no centre is missed)."""
    if not use_grid:
        return 0, 0
    lo = max(math.floor((v - radius - v0) * inv), 0.0)
    hi = min(math.floor((v + radius - v0) * inv), n - 1.0)
    return int(lo), int(hi)


#: How far the robot may move from where a neighbour list was gathered before it is
#: gathered again (at least 8 steps of δ).
LIST_MARGIN = 0.05


@numba.njit(cache=True, error_model="numpy")
def gather(ob, geo, starts, items, x, y, terms, world_base, widest, margin, out):
    """The neighbour list at (x, y), into ``out`` in index order: the rows j of ``ob``
    within margin + their radius: world_base + bound for the world's bodies (``terms``
    empty), the influence radius of their term for the field's obstacles. ``widest`` is
    at least every radius. Returns how many."""
    reach = widest + margin
    ix0, ix1 = span(x, geo[GEO_X0], geo[GEO_INV], geo[GEO_NX], reach, True)
    iy0, iy1 = span(y, geo[GEO_Y0], geo[GEO_INV], geo[GEO_NY], reach, True)
    count = 0
    for iy in range(iy0, iy1 + 1):
        for ix in range(ix0, ix1 + 1):
            c = iy * int(geo[GEO_NX]) + ix
            for kk in range(starts[c], starts[c + 1]):
                j = items[kk]
                vx = ob[j, CX] - x
                vy = ob[j, CY] - y
                if terms.shape[0] == 0:
                    r = world_base + ob[j, BOUND]
                else:
                    t = int(ob[j, TERM])
                    r = terms[t, D0] + (terms[t, OFFSET] + ob[j, BOUND] if terms[t, BODY] > 0.5
                                       else 0.0)
                r += margin
                if vx * vx + vy * vy <= r * r * (1.0 + 1e-12):
                    out[count] = j
                    count += 1
    out[:count].sort()
    return count
