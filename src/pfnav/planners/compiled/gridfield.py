"""The grid-field descent compiled: ``descend`` on a ``navfn.GridField`` with no world.

The twin of ``navfn.descend_grid`` (the reference loop over the step API), the same
operations in the same order. The field's gradient at a point is one source,
``navfn.grid_gradient`` compiled (``GridField`` calls it as it is), and so is the step
(``compiled/step.py``); the loop itself stays two, because the reference is the generic
descent (``planners/descent.py``, any Field, any world), which this one specialises to a
grid with no world and writes into a track.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from pfnav.planners.compiled.layout import (
    DELTA,
    LOCAL_MINIMUM,
    MAX_STEPS,
    OUTCOMES,
    OVERFLOW,
    RATIO,
    REACHED,
    START_THETA,
    START_X,
    START_Y,
    STEP_LIMIT,
    TOLERANCE,
    WINDOW,
)
from pfnav.planners.compiled.layout import scalars as pack_scalars
from pfnav.planners.compiled.scratch import headings, scratch_track
from pfnav.planners.compiled.step import FULL, NO_DIRECTION, advance, reached, stuck, trap
from pfnav.planners.navfn import grid_gradient
from pfnav.planners.result import Descent
from pfnav.planners.step import DEFAULT_DETECTOR, HEADING_CHORD, ProgressWindow

#: ``navfn.grid_gradient``, the one source, compiled.
gradient = numba.njit(cache=True, error_model="numpy", inline="always")(grid_gradient)


@numba.njit(cache=True, error_model="numpy")
def descend_grid_field(values, h, goal_x, goal_y, cone, slope, scalars, track):
    """``descend`` on a ``navfn.GridField`` alone, with no world to collide with.

    The grid methods judge the whole path afterwards. The goal test, F = −∇U from
    ``GridField._gradient_point``'s operations, q += δ F/‖F‖, the chord heading and the
    stuck window, as the reference loop does them. ``scalars`` is ``Problem.scalars``
    (the world's entries unused). Returns (steps, outcome, minimum x, minimum y, first
    chord).
    """
    delta = scalars[DELTA]
    tolerance = scalars[TOLERANCE]
    max_steps = int(scalars[MAX_STEPS])
    window = int(scalars[WINDOW])
    stuck_below = scalars[RATIO] * window * delta
    stuck2 = stuck_below * stuck_below
    tol2 = tolerance * tolerance
    chord2 = (HEADING_CHORD * delta) ** 2
    half_delta2 = (0.5 * delta) ** 2
    x = scalars[START_X]
    y = scalars[START_Y]
    track[0, 0] = x
    track[1, 0] = y
    cdx = math.cos(scalars[START_THETA])
    cdy = math.sin(scalars[START_THETA])
    track[2, 0] = cdx
    track[3, 0] = cdy
    first_chord = -1
    tail = 0
    i = 0
    outcome = STEP_LIMIT
    mx = math.nan
    my = math.nan
    while True:
        if i > 0 and stuck(track, i, window, stuck2):
            outcome = LOCAL_MINIMUM
            mx, my = trap(track, i, window)
            break
        if reached(x, y, goal_x, goal_y, tol2):
            outcome = REACHED
            break
        if i == max_steps:
            break
        gx, gy = gradient(values, h, goal_x, goal_y, cone, slope, x, y)
        what, i, x, y, tail, cdx, cdy, first_chord = advance(
            track, i, x, y, -gx, -gy, delta, tail, cdx, cdy, first_chord, chord2, half_delta2)
        if what == NO_DIRECTION:
            outcome = LOCAL_MINIMUM
            mx = x
            my = y
            break
        if what == FULL:
            outcome = OVERFLOW
            break
    return i, outcome, mx, my, first_chord


def descend_grid(field, start, goal, *, delta: float, tolerance: float, max_steps: int,
                 detector: ProgressWindow = DEFAULT_DETECTOR,
                 capacity: int = 1 << 15) -> Descent:
    """``navfn.descend_grid`` compiled: the descent of a ``GridField`` with no world."""
    values = np.ascontiguousarray(field.values, dtype=float)
    packed = np.array(pack_scalars(
        field_length=0.0, field_width=0.0, robot_half=0.0, shared=False, start=start,
        goal=goal, delta=delta, tolerance=tolerance, max_steps=max_steps,
        window=detector.window, ratio=detector.ratio), dtype=float)
    args = (values, float(field.h), float(field.goal[0]), float(field.goal[1]),
            float(field.cone), float(field.slope), packed)
    track = scratch_track(min(max_steps + 1, capacity))
    steps, outcome, mx, my, first = descend_grid_field(*args, track)
    if outcome == OVERFLOW:
        track = scratch_track(max_steps + 1)
        steps, outcome, mx, my, first = descend_grid_field(*args, track)
    n = steps + 1
    headings(float(start[2]), first, track[2:4, :n], out=track[2, :n])
    path = track[:3, :n].copy().T
    return Descent(path, OUTCOMES[outcome], None if math.isnan(mx) else (float(mx), float(my)))
