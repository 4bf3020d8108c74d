"""The visibility graph's segment tests compiled (the twin of ``shortest.visible``).

Two sources: the reference tests all candidate segments against one polygon at once
(NumPy broadcasts, the readable separating-axis argument); this loop tests one segment
at a time and stops at the first polygon that blocks it. The arithmetic is the same, in
the same order, so the graph is the same (a test checks it).
"""

from __future__ import annotations

import math

import numba
import numpy as np


@numba.njit(cache=True, error_model="numpy")
def _visible(p, q, verts, starts, eps, ok):
    """``shortest.roadmap``'s visibility test compiled: segment k (p[k] → q[k]) stays
    visible (``ok[k]``) unless a polygon (``verts[starts[m]:starts[m + 1]]``, convex,
    CCW) blocks it, by the same separating-axis tests as ``shortest._segments_blocked``,
    the same arithmetic in the same order, after the same box test."""
    npoly = starts.shape[0] - 1
    box = np.empty((npoly, 4))
    for m in range(npoly):
        box[m, 0] = box[m, 2] = verts[starts[m], 0]
        box[m, 1] = box[m, 3] = verts[starts[m], 1]
        for e in range(starts[m], starts[m + 1]):
            box[m, 0] = min(box[m, 0], verts[e, 0])
            box[m, 1] = min(box[m, 1], verts[e, 1])
            box[m, 2] = max(box[m, 2], verts[e, 0])
            box[m, 3] = max(box[m, 3], verts[e, 1])
    for k in range(p.shape[0]):
        px = p[k, 0]
        py = p[k, 1]
        qx = q[k, 0]
        qy = q[k, 1]
        for m in range(npoly):
            if not ok[k]:
                break
            if (max(px, qx) < box[m, 0] or min(px, qx) > box[m, 2]
                    or max(py, qy) < box[m, 1] or min(py, qy) > box[m, 3]):
                continue
            a0 = starts[m]
            a1 = starts[m + 1]
            clear = False
            for e in range(a0, a1):  # the polygon's edges as axes
                ax = verts[e, 0]
                ay = verts[e, 1]
                nxt = e + 1 if e + 1 < a1 else a0
                ex = verts[nxt, 0] - ax
                ey = verts[nxt, 1] - ay
                if (ex * (py - ay) - ey * (px - ax) <= eps
                        and ex * (qy - ay) - ey * (qx - ax) <= eps):
                    clear = True
                    break
            if not clear:  # the segment's normal as axis
                dx = qx - px
                dy = qy - py
                scale = math.sqrt(dx * dx + dy * dy) + 1e-300
                above = True
                below = True
                for e in range(a0, a1):
                    cr = (dx * (verts[e, 1] - py) - dy * (verts[e, 0] - px)) / scale
                    above = above and cr >= -eps
                    below = below and cr <= eps
                clear = above or below
            if not clear:
                ok[k] = False


def visible(p: np.ndarray, q: np.ndarray, polygons: list, eps: float, ok: np.ndarray) -> None:
    """Clear ``ok[k]`` for each segment p[k] → q[k] that a polygon blocks (see
    ``_visible``)."""
    starts = np.zeros(len(polygons) + 1, dtype=np.int64)
    starts[1:] = np.cumsum([len(poly) for poly in polygons])
    verts = np.concatenate(polygons) if polygons else np.empty((0, 2))
    _visible(np.ascontiguousarray(p), np.ascontiguousarray(q),
             np.ascontiguousarray(verts, dtype=float), starts, eps, ok)
