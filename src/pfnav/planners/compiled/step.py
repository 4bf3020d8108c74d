"""The step API compiled: ``planners/step.py`` for the compiled loops.

:func:`step`, eq. (6), is the step API's own function compiled (one source: its
``py_func`` is :func:`pfnav.planners.step.step`). The rest are twins, the same arithmetic
in the same order as :class:`~pfnav.planners.step.Goal`,
:class:`~pfnav.planners.step.ChordHeading` and :class:`~pfnav.planners.step.Progress`, so a
compiled path is the reference's to the bit. Two sources remain there because the two
keep their state apart: the reference's objects hold their own (a deque from the chord's
tail, a ring of the window's points: bounded memory for a robot driven tick by tick, with
no track), while these read and write the loop's track (``(4, capacity)``: x, y and the
heading's chord dx, dy of each pose). The constants are shared (``HEADING_CHORD``, the
ProgressWindow's settings packed in ``layout``). Helpers take scalars where they can: an
array passed into a helper costs an atomic reference count in the hot loop, unless it is
inlined (as all of these are)."""

from __future__ import annotations

import math

import numba

from pfnav.planners.step import step as reference_step


@numba.njit(cache=True, error_model="numpy", inline="always")
def reached(x, y, goal_x, goal_y, tol2):
    """``Goal.reached``: ‖q − q_goal‖² ≤ tol² (``tol2`` is tol²)."""
    ex = x - goal_x
    ey = y - goal_y
    return ex * ex + ey * ey <= tol2


@numba.njit(cache=True, error_model="numpy", inline="always")
def unit(dx, dy, rc, rs, done):
    """(dx, dy) normalised, unless ``done`` (then (rc, rs) as they are)."""
    if done:
        return rc, rs, True
    inv = 1.0 / math.sqrt(dx * dx + dy * dy)
    return dx * inv, dy * inv, True


#: Eq. (6), the one source (``planners.step.step``) compiled: q + δ F/‖F‖, or None where
#: ‖F‖ is zero or not finite.
step = numba.njit(cache=True, error_model="numpy", inline="always")(reference_step)


@numba.njit(cache=True, error_model="numpy", inline="always")
def chord(track, i, x, y, tail, cdx, cdy, first_chord, chord2, half_delta2):
    """``chord_heading`` for pose i = (x, y): the chord back to the latest point at least
    HEADING_CHORD·δ away, into ``track[2:4, i]``; θ_i = atan2 of it (or of the last one,
    where this one is too short to turn the heading), computed after the loop in one
    vectorised pass. Returns (tail, cdx, cdy, first chord).

    Where the tail moved on, the chord is the difference just tested (at least
    HEADING_CHORD·δ long, so longer than δ/2: no second test); where it did not, the
    chord to the tail as it was, tested against δ/2."""
    dx = 0.0
    dy = 0.0
    long = False
    while tail + 1 < i:
        ax = x - track[0, tail + 1]
        ay = y - track[1, tail + 1]
        if not ax ** 2 + ay ** 2 >= chord2:
            break
        tail += 1
        dx = ax
        dy = ay
        long = True
    if not long:
        dx = x - track[0, tail]
        dy = y - track[1, tail]
        long = dx * dx + dy * dy >= half_delta2
    if long:
        cdx = dx
        cdy = dy
        if first_chord < 0:
            first_chord = i
    track[2, i] = cdx
    track[3, i] = cdy
    return tail, cdx, cdy, first_chord


#: What :func:`advance` did: moved to the next pose, found no direction (a local
#: minimum: ‖F‖ zero or not finite), or found the track full.
MOVED, NO_DIRECTION, FULL = 0, 1, 2


@numba.njit(cache=True, error_model="numpy", inline="always")
def advance(track, i, x, y, fx, fy, delta, tail, cdx, cdy, first_chord, chord2, half_delta2):
    """One step of eq. (6) along (fx, fy) from pose i, written into the track as pose
    i + 1 with its chord: what both compiled loops do after computing the force.

    Returns (what happened, i, x, y, tail, cdx, cdy, first chord); on NO_DIRECTION and
    FULL, pose i and its (x, y) as they were.
    """
    moved = step(x, y, fx, fy, delta)
    if moved is None:
        return NO_DIRECTION, i, x, y, tail, cdx, cdy, first_chord
    nx, ny = moved
    if i + 1 == track.shape[1]:
        return FULL, i, x, y, tail, cdx, cdy, first_chord
    i += 1
    track[0, i] = nx
    track[1, i] = ny
    tail, cdx, cdy, first_chord = chord(track, i, nx, ny, tail, cdx, cdy, first_chord,
                                        chord2, half_delta2)
    return MOVED, i, nx, ny, tail, cdx, cdy, first_chord


@numba.njit(cache=True, error_model="numpy", inline="always")
def stuck(track, i, window, stuck2):
    """The ProgressWindow test at pose i: moved less than the threshold in a window."""
    if i < window:
        return False
    dx = track[0, i] - track[0, i - window]
    dy = track[1, i] - track[1, i - window]
    return dx * dx + dy * dy < stuck2


@numba.njit(cache=True, error_model="numpy", inline="always")
def trap(track, i, window):
    """``ProgressWindow.trap_location``: the mean of the window's last quarter."""
    tail_n = min(max(1, window // 4), i + 1)
    sx = 0.0
    sy = 0.0
    for k in range(i + 1 - tail_n, i + 1):
        sx += track[0, k]
        sy += track[1, k]
    return sx / tail_n, sy / tail_n
