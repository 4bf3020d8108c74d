"""Many compiled descents at once, one per ``prange`` iteration (``planners/batch.py``).

No twin: its reference is ``plan`` one scene at a time, which a test holds it equal to.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from pfnav.planners.compiled.descent import core_grid, core_plain


@numba.njit(cache=True, error_model="numpy", parallel=True)
def descend_batch(kinds, terms, fob, wob, scalars, offsets, tracks, grid_min):
    """Many descents at once, one per prange iteration. Scenario s owns rows
    ``offsets[s, 0]:offsets[s, 1]`` of ``kinds`` and ``terms``, ``offsets[s, 2]:offsets[s, 3]``
    of ``fob``, ``offsets[s, 4]:offsets[s, 5]`` of ``wob`` (its term ranges and term
    indices are its own, as ``pack_scenario`` makes them), and row s of ``scalars``; its
    path goes into ``tracks[s]``. Returns (steps, outcome, minimum, hit, clearance, length,
    first chord)."""
    n = offsets.shape[0]
    steps = np.empty(n, dtype=np.int64)
    outcome = np.empty(n, dtype=np.int64)
    minimum = np.empty((n, 2))
    hit = np.empty(n, dtype=np.int64)
    clearance = np.empty(n)
    length = np.empty(n)
    first_chord = np.empty(n, dtype=np.int64)
    for s in numba.prange(n):
        t0, t1, f0, f1, w0, w1 = offsets[s, 0], offsets[s, 1], offsets[s, 2], \
            offsets[s, 3], offsets[s, 4], offsets[s, 5]
        if max(f1 - f0, w1 - w0) > grid_min:
            k, oc, mx, my, h, c, ln, fc = core_grid(
                kinds[t0:t1], terms[t0:t1], fob[f0:f1], wob[w0:w1], scalars[s], tracks[s])
        else:
            k, oc, mx, my, h, c, ln, fc = core_plain(
                kinds[t0:t1], terms[t0:t1], fob[f0:f1], wob[w0:w1], scalars[s], tracks[s])
        steps[s] = k
        outcome[s] = oc
        minimum[s, 0] = mx
        minimum[s, 1] = my
        hit[s] = h
        clearance[s] = c
        length[s] = ln
        first_chord[s] = fc
    return steps, outcome, minimum, hit, clearance, length, first_chord


@numba.njit(cache=True, error_model="numpy", parallel=True)
def gather_paths(tracks, steps, first_chord):
    """Every path of a batch, back to back in one new array (rows copied in parallel: the
    new memory's page faults are much of the cost), each row's chord (dx, dy) for the θ
    pass (NaN before a path's first chord: θ_0 there), and each path's end. Returns
    (paths, chords (2, rows), ends)."""
    n = steps.shape[0]
    ends = np.cumsum(steps + 1)
    out = np.empty((ends[-1], 3))
    dxy = np.empty((2, ends[-1]))
    for k in numba.prange(n):
        first = ends[k] - steps[k] - 1
        fc = first_chord[k] if first_chord[k] > 0 else steps[k] + 1
        for i in range(steps[k] + 1):
            out[first + i, 0] = tracks[k, 0, i]
            out[first + i, 1] = tracks[k, 1, i]
            if i < fc:
                dxy[0, first + i] = math.nan
                dxy[1, first + i] = math.nan
            else:
                dxy[0, first + i] = tracks[k, 2, i]
                dxy[1, first + i] = tracks[k, 3, i]
    return out, dxy, ends
