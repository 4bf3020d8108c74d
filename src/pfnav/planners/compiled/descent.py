"""The compiled descent: the reference loop of ``planners/descent.py`` in numba.

It does what :func:`pfnav.planners.descent.descend` does, step for step,

    q_{i+1} = q_i + δ · F(q_i) / ‖F(q_i)‖,   F = −∇U,   U = Σ_terms U_t     (eq. 1, 5, 6)

with the same goal test, the same chord heading (a chord of fixed length), the same
collision test and the same stuck window (the step API's twins, ``compiled/step.py``),
for fields that are sums of :class:`Attractive` (eq. 2), :class:`Repulsive` (eq. 3–4,
``center`` or ``body`` distance, point / disc / square bodies, the ``MIN_DISTANCE``
floor) and :class:`Walls` terms, in any order and number. It also measures the path's
length and its smallest footprint-to-obstacle gap, equal to
``World.clearance(path).min()``, after the loop (``compiled/clearance.py``).

Same path, not merely a close one: where the path chatters along a d0 boundary the descent
is chaotic, and a last-bit difference in the force grows to millimetres within a hundred
steps. So the force is computed with the reference's own operations in its order (the
same square roots and divisions, obstacles summed in index order); the geometry
of collisions and clearance, which does not feed back into the path, is free to be
cheaper (the separating-axis test from the centres, the heading's cos and sin from the
chord, θ itself by one vectorised atan2 after the loop).

Cost. A term only feels obstacles within its influence radius R (``center``: d0 about the
centre; ``body``: d0 + offset + the body's bounding radius), and a collision is only
possible within the broad-phase radius (the two bounding radii). Past a few dozen
obstacles both queries read neighbour lists (``compiled/neighbours.py``), so a step costs
what the obstacles near the robot cost. Wherever every body and wall is out of reach by a
slack s, the next s / δ poses skip the collision test.

Why two sources remain. The reference is the readable form of the paper: any Field's
vectorised ``force`` and any world's ``collision``, the step API's objects in order;
this loop runs only the three packed term types, keeps neighbour lists, skips collision
tests by a slack and measures the clearance after the loop, none of which the reference
should carry. Their shared parts are one source where the bits allow it: eq. (6)'s step
(``compiled/step.py``), eq. (3)'s slope (``fields.repulsive.barrier_slope``, for the
walls and both distances), the layout's codes and slots.
"""

from __future__ import annotations

import math
from typing import Any

import numba
import numpy as np

from pfnav.planners.compiled.clearance import CLEARANCE_MARGIN, clearance_all, path_clearance
from pfnav.planners.compiled.fields import (
    canonical_terms,
    centre_repulse,
    field_radius,
    repulse,
    term_settings,
    walls_gradient,
)
from pfnav.planners.compiled.geometry import footprint_gap, wall_gap
from pfnav.planners.compiled.layout import (
    ATTRACT_X,
    ATTRACT_Y,
    ATTRACTIVE,
    BODY,
    BOUND,
    COLLISION,
    COS,
    CX,
    CY,
    D0,
    DELTA,
    END,
    ETA,
    FIELD_LENGTH,
    FIELD_WIDTH,
    FIRST,
    GOAL_X,
    GOAL_Y,
    GRID_MIN_OBSTACLES,
    HALF,
    KIND,
    LOCAL_MINIMUM,
    MAX_STEPS,
    NO_HIT,
    OFFSET,
    OUTCOMES,
    OVERFLOW,
    RATIO,
    REACHED,
    REPULSIVE,
    ROBOT_HALF,
    SHARED,
    SIN,
    START_THETA,
    START_X,
    START_Y,
    STEP_LIMIT,
    TERM,
    TERM_COLUMNS,
    TOLERANCE,
    WALL_HIT,
    WALL_LENGTH,
    WALL_OFFSET,
    WALL_WIDTH,
    WINDOW,
    XI,
)
from pfnav.planners.compiled.neighbours import GEO_WIDEST, LIST_MARGIN, build_grid, gather
from pfnav.planners.compiled.problem import Problem
from pfnav.planners.compiled.scratch import scratch_track
from pfnav.planners.compiled.step import (
    FULL,
    NO_DIRECTION,
    advance,
    reached,
    stuck,
    trap,
    unit,
)
from pfnav.planners.result import Descent, make_descent
from pfnav.planners.step import HEADING_CHORD


@numba.njit(cache=True, error_model="numpy")
def _field_reach2(kinds, terms, fob, use_grid):
    """Once per plan (plain): each field obstacle's influence radius squared (no
    contribution beyond it)."""
    nterms = kinds.shape[0]
    freach2 = np.empty(0 if use_grid else fob.shape[0])
    for t in range(nterms):
        if kinds[t] == REPULSIVE and not use_grid:
            body = terms[t, BODY] > 0.5
            for j in range(int(terms[t, FIRST]), int(terms[t, END])):
                rr = terms[t, D0] + terms[t, OFFSET] + fob[j, BOUND] if body else terms[t, D0]
                freach2[j] = rr * rr * (1.0 + 1e-12)
    return freach2


@numba.njit(cache=True, error_model="numpy", inline="always")
def _plain_repulsion(x, y, eta, d0, body, offset, first, end, fob, freach2):
    """The gradient at (x, y) of one repulsive term (its settings: ``fields.term_settings``), its
    obstacles ``first`` … ``end`` − 1 in index order, summed from −0.0 (a term with no
    obstacle in reach adds nothing: ``near`` is False)."""
    sx = -0.0
    sy = -0.0
    near = False
    for j in range(first, end):
        vx = x - fob[j, CX]
        vy = y - fob[j, CY]
        r2 = vx * vx + vy * vy
        if r2 > freach2[j]:
            continue
        if not body:  # ``repulse``'s centre distance, without its rows' other columns
            ax, ay = centre_repulse(vx, vy, r2, eta, d0)
        else:
            ax, ay = repulse(x, y, fob[j, CX], fob[j, CY], fob[j, KIND], fob[j, HALF],
                             fob[j, COS], fob[j, SIN], fob[j, BOUND], eta, d0, body, offset)
        sx += ax
        sy += ay
        near = True
    return sx, sy, near


@numba.njit(cache=True, error_model="numpy", inline="always")
def _listed_repulsion(x, y, terms, fob, flist, nf, acc):
    """Grid mode: each repulsive term's gradient from the neighbour list (in index order:
    contributions add as the reference's), into ``acc`` (one row per term)."""
    for t in range(acc.shape[0]):
        acc[t, 0] = 0.0
        acc[t, 1] = 0.0
    for k in range(nf):
        j = flist[k]
        t = int(fob[j, TERM])
        ax, ay = repulse(x, y, fob[j, CX], fob[j, CY], fob[j, KIND], fob[j, HALF],
                         fob[j, COS], fob[j, SIN], fob[j, BOUND], terms[t, ETA],
                         terms[t, D0], terms[t, BODY] > 0.5, terms[t, OFFSET])
        acc[t, 0] += ax
        acc[t, 1] += ay


@numba.njit(cache=True, error_model="numpy")
def descend_core(kinds, terms, fob, wob, scalars, track, use_grid):
    """The descent into ``track`` (``(4, capacity)``: x, y and the heading's chord dx, dy
    of each pose; a full track ends the run with OVERFLOW).

    ``use_grid`` (a compile-time constant: each value is its own machine code) sends the
    obstacle queries through neighbour lists; else every obstacle is looked at.
    ``scalars`` is ``Problem.scalars``.

    Each step: the collision test of ``World.collision``, the stuck window, the goal
    test, F = −∇U (eq. 5, the terms summed in their order, as ``Sum.gradient`` does),
    q += δ F/‖F‖ (eq. 6) and the chord heading. Returns (steps, outcome, minimum x,
    minimum y, hit, clearance, length, first chord).

    Collisions: a body can only be hit within the broad-phase radius (bound + reach).
    Where every body and wall is beyond it by a slack s, the next s / δ poses cannot
    collide and skip the test altogether; the heading's unit vector is normalised only
    for a pose tested closely.

    Clearance: after the loop, by ``path_clearance``, over every body (plain) or over
    the bodies the world's neighbour lists ever held (grid: no other comes within
    CLEARANCE_MARGIN of the path; past that, ``clearance_all`` looks at them all).
    """
    numba.literally(use_grid)
    length_f = scalars[FIELD_LENGTH]
    width_f = scalars[FIELD_WIDTH]
    rh = scalars[ROBOT_HALF]
    shared = scalars[SHARED] > 0.5
    delta = scalars[DELTA]
    tolerance = scalars[TOLERANCE]
    max_steps = int(scalars[MAX_STEPS])
    window = int(scalars[WINDOW])
    stuck_below = scalars[RATIO] * window * delta
    stuck2 = stuck_below * stuck_below
    tol2 = tolerance * tolerance
    chord2 = (HEADING_CHORD * delta) ** 2
    half_delta2 = (0.5 * delta) ** 2
    # No pose is farther than this from the one before (‖Δq‖ = δ up to rounding).
    stride = delta * (1.0 + 1e-6)
    reach = rh * math.sqrt(2.0)
    wall_reach = reach * (1.0 + 1e-9)
    goal_x = scalars[GOAL_X]
    goal_y = scalars[GOAL_Y]
    nterms = kinds.shape[0]
    acc = np.zeros((nterms, 2))
    # The terms' settings, read once where the field is canonical (``fields.canonical_terms``): the
    # step then sums them in the same order without looking its terms up.
    canonical, ta, tr, tw = canonical_terms(kinds)
    a_xi = a_x = a_y = 0.0
    if ta >= 0:
        a_xi, a_x, a_y = terms[ta, XI], terms[ta, ATTRACT_X], terms[ta, ATTRACT_Y]
    r_eta, r_d0, r_body, r_offset, r_first, r_end = 0.0, 0.0, False, 0.0, 0, 0
    if tr >= 0:
        r_eta, r_d0, r_body, r_offset, r_first, r_end = term_settings(terms, tr)
    w_eta = w_d0 = w_off = w_length = w_width = 0.0
    if tw >= 0:
        w_eta, w_d0, w_off = terms[tw, ETA], terms[tw, D0], terms[tw, WALL_OFFSET]
        w_length, w_width = terms[tw, WALL_LENGTH], terms[tw, WALL_WIDTH]
    freach2 = _field_reach2(kinds, terms, fob, use_grid)
    fradius = field_radius(kinds, terms, fob)
    nw = wob.shape[0]
    # Grid: neighbour lists, gathered from the grids and again once the robot has moved
    # ``margin`` from where they were gathered. The field's holds the obstacles within
    # their influence radius + margin; the world's the bodies within bound + reach +
    # CLEARANCE_MARGIN + margin, and every body it ever holds is marked ``seen``: no
    # other can come within CLEARANCE_MARGIN of the path.
    margin = max(LIST_MARGIN, 8.0 * delta)
    margin2 = margin * margin
    # (Any cell width gives the same lists; about the radii asked makes a gather cheap.)
    wgeo, wstarts, witems = build_grid(wob, reach + max(CLEARANCE_MARGIN, fradius), use_grid)
    max_bound = wgeo[GEO_WIDEST]
    if shared:  # the same obstacles: the world's grid
        fgeo, fstarts, fitems = wgeo, wstarts, witems
    else:
        fgeo, fstarts, fitems = build_grid(fob, fradius, use_grid)
    flist = np.empty(fob.shape[0] if use_grid else 0, dtype=np.int64)
    nf = 0
    fpx = math.inf
    fpy = math.inf
    wlist = np.empty(nw if use_grid else 0, dtype=np.int64)
    nwl = 0
    no_terms = np.empty((0, TERM_COLUMNS))
    wpx = math.inf
    wpy = math.inf
    seen = np.zeros(nw if use_grid else 0, dtype=np.bool_)
    seen_list = np.empty(nw if use_grid else 0, dtype=np.int64)
    nseen = 0

    x = scalars[START_X]
    y = scalars[START_Y]
    track[0, 0] = x
    track[1, 0] = y
    # The heading: the chord (cdx, cdy) once there is one, else the start's θ.
    # Before the first chord, (cos θ0, sin θ0) stands in for it.
    rc = math.cos(scalars[START_THETA])
    rs = math.sin(scalars[START_THETA])
    cdx = rc
    cdy = rs
    track[2, 0] = cdx
    track[3, 0] = cdy
    first_chord = -1
    best = math.inf
    outcome = STEP_LIMIT
    mx = math.nan
    my = math.nan
    hit = NO_HIT
    length = 0.0
    i = 0
    tail = 0
    quiet = 0
    while True:
        # The pose i: its collision test (not at the start).
        if quiet > 0:
            quiet -= 1
        else:
            # (rc, rs), the heading's unit vector, is set on first use.
            normalised = first_chord < 0
            edge = min(x, length_f - x, y, width_f - y)
            slack = edge - wall_reach
            if not slack > 0.0:
                slack = 0.0
                rc, rs, normalised = unit(cdx, cdy, rc, rs, normalised)
                if wall_gap(x, y, rc, rs, rh, length_f, width_f) < 0.0:
                    hit = WALL_HIT
            first = nw
            if use_grid:
                d2 = (x - wpx) * (x - wpx) + (y - wpy) * (y - wpy)
                if d2 > margin2:
                    wpx = x
                    wpy = y
                    d2 = 0.0
                    nwl = gather(wob, wgeo, wstarts, witems, x, y, no_terms,
                                 reach + CLEARANCE_MARGIN,
                                 max_bound + reach + CLEARANCE_MARGIN, margin, wlist)
                    for kk in range(nwl):
                        if not seen[wlist[kk]]:
                            seen[wlist[kk]] = True
                            seen_list[nseen] = wlist[kk]
                            nseen += 1
                # A body off the list is farther than its limit by at least this.
                slack = min(slack, margin - math.sqrt(d2))
                count = nwl
            else:
                count = nw
            for kk in range(count):
                j = wlist[kk] if use_grid else kk
                vx = wob[j, CX] - x
                vy = wob[j, CY] - y
                bound = wob[j, BOUND]
                # The broad phase (the clearance is measured after the loop).
                limit = (bound + reach) * (1.0 + 1e-12)
                r2 = vx * vx + vy * vy
                if r2 > limit * limit:
                    if slack > 0.0:
                        slack = min(slack, math.sqrt(r2) - limit)
                    continue
                slack = 0.0
                rc, rs, normalised = unit(cdx, cdy, rc, rs, normalised)
                if j < first and r2 < (bound + reach) * (bound + reach) and footprint_gap(
                        x, y, rc, rs, rh, wob[j, CX], wob[j, CY], wob[j, KIND],
                        wob[j, HALF], wob[j, COS], wob[j, SIN], 0.0) < 0.0:
                    first = j
            if hit == NO_HIT and first < nw:
                hit = first
            if slack > 0.0:
                quiet = int(slack / stride)
        if i > 0:
            if hit != NO_HIT:
                outcome = COLLISION
                break
            if stuck(track, i, window, stuck2):
                outcome = LOCAL_MINIMUM
                mx, my = trap(track, i, window)
                break
        hit = NO_HIT

        # The goal test, then the step.
        if reached(x, y, goal_x, goal_y, tol2):
            outcome = REACHED
            break
        if i == max_steps:
            break
        # The sum starts at −0.0, which adds nothing (x + −0.0 is x, to the bit), so the
        # compiler drops that addition from the chain each step waits on; and a term
        # with no obstacle in reach adds nothing. Either way only the sign of a zero
        # force could differ from the reference's sum, and it cannot move the robot.
        gx = -0.0
        gy = -0.0
        if use_grid:
            if (x - fpx) * (x - fpx) + (y - fpy) * (y - fpy) > margin2:
                fpx = x
                fpy = y
                nf = gather(fob, fgeo, fstarts, fitems, x, y, terms, 0.0, fradius, margin,
                            flist)
            _listed_repulsion(x, y, terms, fob, flist, nf, acc)
        if canonical:
            if ta >= 0:
                gx += a_xi * (x - a_x)
                gy += a_xi * (y - a_y)
            if tr >= 0:
                if use_grid:
                    gx += acc[tr, 0]
                    gy += acc[tr, 1]
                else:
                    sx, sy, near = _plain_repulsion(x, y, r_eta, r_d0, r_body, r_offset,
                                                    r_first, r_end, fob, freach2)
                    if near:
                        gx += sx
                        gy += sy
            if tw >= 0:
                wx, wy = walls_gradient(x, y, w_eta, w_d0, w_off, w_length, w_width)
                gx += wx
                gy += wy
        for t in range(0 if canonical else nterms):
            kind = kinds[t]
            if kind == ATTRACTIVE:
                gx += terms[t, XI] * (x - terms[t, ATTRACT_X])
                gy += terms[t, XI] * (y - terms[t, ATTRACT_Y])
            elif kind == REPULSIVE:
                if use_grid:
                    gx += acc[t, 0]
                    gy += acc[t, 1]
                    continue
                eta, d0, body, offset, first, end = term_settings(terms, t)
                sx, sy, near = _plain_repulsion(x, y, eta, d0, body, offset, first, end, fob,
                                                freach2)
                if near:
                    gx += sx
                    gy += sy
            else:
                wx, wy = walls_gradient(x, y, terms[t, ETA], terms[t, D0],
                                         terms[t, WALL_OFFSET], terms[t, WALL_LENGTH],
                                         terms[t, WALL_WIDTH])
                gx += wx
                gy += wy
        px = x
        py = y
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
        length += math.sqrt((x - px) * (x - px) + (y - py) * (y - py))
    if not use_grid:
        best = path_clearance(track, i + 1, wob, rh, stride, np.arange(nw), nw)
    else:
        best = path_clearance(track, i + 1, wob, rh, stride, seen_list, nseen)
        if best > CLEARANCE_MARGIN:  # a body never seen may be nearer: look at all
            best = clearance_all(track, i + 1, wob, rh, stride, best)
    return i, outcome, mx, my, hit, best, length, first_chord


@numba.njit(cache=True, error_model="numpy")
def core_plain(kinds, terms, fob, wob, scalars, track):
    """``descend_core`` looking at every obstacle."""
    return descend_core(kinds, terms, fob, wob, scalars, track, False)


@numba.njit(cache=True, error_model="numpy")
def core_grid(kinds, terms, fob, wob, scalars, track):
    """``descend_core`` through neighbour lists."""
    return descend_core(kinds, terms, fob, wob, scalars, track, True)


def run_problem(problem: Problem, grid: bool | None = None, capacity: int = 1 << 15):
    """Run one packed descent.

    ``grid``: use the neighbour lists (None: when either obstacle set has more than
    GRID_MIN_OBSTACLES). Returns (path (N, 3), outcome code, minimum or None, hit or
    None, clearance (inf without obstacles), length). The path is a new array,
    column-major (x, y and θ each contiguous).
    """
    if grid is None:
        grid = problem.obstacles > GRID_MIN_OBSTACLES
    core: Any = core_grid if grid else core_plain
    max_poses = problem.max_steps + 1
    track = scratch_track(min(max_poses, capacity))
    steps, outcome, mx, my, hit, clearance, length, first = core(*problem.arguments, track)
    if outcome == OVERFLOW:  # a path longer than the first track: once more, in full
        track = scratch_track(max_poses)
        steps, outcome, mx, my, hit, clearance, length, first = core(*problem.arguments,
                                                                     track)
    n = steps + 1
    # x and y copied out, θ computed straight into its row (one pass less than θ into
    # the track and the three rows copied).
    out = np.empty((3, n))
    out[:2] = track[:2, :n]
    theta = out[2]
    np.arctan2(track[3, :n], track[2, :n], out=theta)  # ``headings``, inline
    theta[: n if first < 0 else first] = problem.start_theta
    path = out.T
    minimum = None if math.isnan(mx) else (float(mx), float(my))
    return path, outcome, minimum, (None if hit == NO_HIT else int(hit)), clearance, length


def descend_problem(problem: Problem) -> Descent:
    """Run a packed problem, as a Descent."""
    path, code, minimum, hit, clearance, length = run_problem(problem)
    return make_descent(path, OUTCOMES[code], minimum, hit, length, clearance)
