"""Many plans at once: the paper's method on the compiled kernel, across every core.

The scenarios are packed into one set of flat arrays and run by
``compiled.batch.descend_batch`` (a numba ``prange`` loop: one scenario per iteration,
the iterations shared among the threads), a chunk at a time so that the path buffers
stay small; each chunk's paths are then gathered into one array (the descents' paths are
views of it) and their headings computed in one vectorised pass. A path longer than the
chunk's buffer runs again on its own. ``api.plan_many`` plans every other scenario
(another method, or ``engine="reference"``) one by one with ``plan``.
"""

from __future__ import annotations

import math
import os
import threading

import numpy as np

from pfnav.planners.engine import compiled
from pfnav.planners.result import Descent

#: Scenarios per call of the parallel kernel, and poses per scenario in its buffer (the
#: buffer is reused, and only the rows' used parts are ever touched).
CHUNK = 2048
CHUNK_POSES = 4096
#: Fewer scenarios than this run one after another: waking the worker threads costs
#: milliseconds on a busy machine, more than a few plans do.
PARALLEL_FROM = 32
#: numba's fallback threading layer (workqueue) aborts the process if two threads launch
#: parallel work at once; batches from several threads take turns.
_LAUNCH = threading.Lock()
#: Whether this process has run the parallel kernel, and whether it is a child forked
#: after its parent had: GNU OpenMP (numba's usual threading layer on Linux) ends a
#: forked child that enters a parallel region, and a multiprocessing Pool would wait for
#: it forever. Such a child plans one scenario after another instead, on the same
#: compiled descent (the same results).
_PARALLEL = {"launched": False, "forked_after_launch": False}


def _after_fork_in_child() -> None:
    if _PARALLEL["launched"]:
        _PARALLEL["forked_after_launch"] = True


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_after_fork_in_child)


def parallel_allowed() -> bool:
    """False in a child forked after its parent ran the parallel kernel."""
    return not _PARALLEL["forked_after_launch"]


def paper_descents(scenarios) -> list[Descent]:
    """The compiled descents of the scenarios' own fields, in parallel."""
    problem = compiled("problem")
    descent = compiled("descent")
    if len(scenarios) < PARALLEL_FROM or not parallel_allowed():
        return [descent.descend_problem(problem.pack_scenario(s)) for s in scenarios]
    layout = compiled("layout")
    batch = compiled("batch")
    scratch = compiled("scratch")
    offsets, arrays = problem.pack_scenarios(scenarios)
    kinds, terms, fob, wob, scalars = arrays
    poses = min(CHUNK_POSES, int(scalars[:, layout.MAX_STEPS].max()) + 1)
    tracks = np.empty((min(CHUNK, len(scenarios)), 4, poses))
    out: list[Descent] = []
    for lo in range(0, len(scenarios), CHUNK):
        hi = min(lo + CHUNK, len(scenarios))
        # The chunk's rows of the concatenated arrays, its offsets made relative to them.
        o = offsets[lo:hi]
        t0, f0, w0 = o[0, 0], o[0, 2], o[0, 4]
        t1, f1, w1 = o[-1, 1], o[-1, 3], o[-1, 5]
        o = o - np.array([t0, t0, f0, f0, w0, w0])
        with _LAUNCH:
            _PARALLEL["launched"] = True
            steps, codes, minimum, hit, clearance, length, first = batch.descend_batch(
                kinds[t0:t1], terms[t0:t1], fob[f0:f1], wob[w0:w1], scalars[lo:hi], o,
                tracks, layout.GRID_MIN_OBSTACLES)
            # One allocation for the chunk's paths; each result is a view of it.
            flat, dxy, ends = batch.gather_paths(tracks, steps, first)
        scratch.headings_many(flat, dxy, ends - steps - 1, scalars[lo:hi, layout.START_THETA])
        for k in range(hi - lo):
            code = int(codes[k])
            if code == layout.OVERFLOW:  # longer than the buffer: once more, on its own
                out.append(descent.descend_problem(problem.pack_scenario(scenarios[lo + k])))
                continue
            mx, my = float(minimum[k, 0]), float(minimum[k, 1])
            out.append(Descent(
                flat[ends[k] - steps[k] - 1: ends[k]], layout.OUTCOMES[code],
                None if math.isnan(mx) else (mx, my),
                None if hit[k] == layout.NO_HIT else int(hit[k]),
                float(length[k]), float(clearance[k])))
    return out
