"""The flat layout the compiled code reads: codes, named slots and obstacle rows.

Every array the compiled loops take is described here, each column or entry by name, so
that no code reads a setting by its position. Numba reads module-level integers as
compile-time constants: ``scalars[DELTA]`` costs what ``scalars[9]`` does.
"""

from __future__ import annotations

import math

import numpy as np

from pfnav.geometry import POINT, SHAPES, SQUARE
from pfnav.planners.result import Outcome

#: Term codes in ``Problem.term_kind``.
ATTRACTIVE, REPULSIVE, WALLS = 0, 1, 2
#: Outcome codes the kernel returns; OVERFLOW only when a fixed buffer (batch) is full.
REACHED, LOCAL_MINIMUM, COLLISION, STEP_LIMIT, OVERFLOW = 0, 1, 2, 3, 4
#: The Outcome of each code but OVERFLOW.
OUTCOMES = (Outcome.REACHED, Outcome.LOCAL_MINIMUM, Outcome.COLLISION, Outcome.STEP_LIMIT)
#: No collision; the field's boundary (``World.collision``'s -1), a hit like an index.
NO_HIT, WALL_HIT = -2, -1
#: Up to this many obstacles a plain loop beats a grid.
GRID_MIN_OBSTACLES = 32

# Columns of a term row (``Problem.terms``, width TERM_COLUMNS). Attractive:
# [ξ, goal x, goal y]; repulsive: [η, d0, distance (0 centre, 1 body), offset, first row,
# end row] (a range of rows of the field's obstacles); walls: [η, d0, L, W, offset].
XI, ATTRACT_X, ATTRACT_Y = 0, 1, 2
ETA, D0, BODY, OFFSET, FIRST, END = 0, 1, 2, 3, 4, 5
WALL_LENGTH, WALL_WIDTH, WALL_OFFSET = 2, 3, 4
TERM_COLUMNS = 6

# Columns of an obstacle row (width ROW_COLUMNS): centre, shape code, half size (a disc's
# radius, a square's half side), cos and sin of its angle, bounding radius, and the index
# of the term it belongs to (-1 for the world's rows).
CX, CY, KIND, HALF, COS, SIN, BOUND, TERM = range(8)
ROW_COLUMNS = 8

# Entries of ``Problem.scalars`` (length SCALARS): the field's size, the robot's half
# side, 1 if the field's obstacles are the world's, the start pose, the goal, δ, the goal
# tolerance, max_steps, and the ProgressWindow's window and ratio.
(FIELD_LENGTH, FIELD_WIDTH, ROBOT_HALF, SHARED, START_X, START_Y, START_THETA, GOAL_X,
 GOAL_Y, DELTA, TOLERANCE, MAX_STEPS, WINDOW, RATIO) = range(14)
SCALARS = 14


def scalars(*, field_length: float, field_width: float, robot_half: float, shared: bool,
            start, goal, delta: float, tolerance: float, max_steps: int, window: int,
            ratio: float) -> tuple:
    """The entries of ``Problem.scalars``, by name, in their slots' order."""
    return (field_length, field_width, robot_half, 1.0 if shared else 0.0, start[0],
            start[1], start[2], goal[0], goal[1], delta, tolerance, max_steps, window, ratio)


def array_rows(arrays, term: int) -> np.ndarray:
    """Rows ``(M, ROW_COLUMNS)`` for ObstacleArrays, each of term ``term``."""
    m = len(arrays)
    out = np.empty((m, ROW_COLUMNS))
    out[:, CX] = arrays.centers[:, 0]
    out[:, CY] = arrays.centers[:, 1]
    out[:, KIND] = arrays.kinds
    out[:, HALF] = arrays.half
    out[:, COS] = arrays.cos
    out[:, SIN] = arrays.sin
    out[:, BOUND] = arrays.bounding_radius
    out[:, TERM] = term
    return out


_ROOT2 = math.sqrt(2.0)


def append_obstacle_rows(flat: list, obstacles, term: float) -> None:
    """The rows of a sequence of Obstacles appended to ``flat``, value after value.

    The same ``math`` calls for one scenario and for many (:func:`obstacle_rows`), so
    that plan and plan_many see the same bits.
    """
    extend = flat.extend
    cos, sin = math.cos, math.sin
    for o in obstacles:
        kind = SHAPES[o.shape]
        half = 0.0 if kind == POINT else 0.5 * o.size
        c = o.center
        extend((c[0], c[1], kind, half, cos(o.angle), sin(o.angle),
                half * _ROOT2 if kind == SQUARE else half, term))


def obstacle_rows(obstacles, term: float) -> np.ndarray:
    """Rows ``(M, ROW_COLUMNS)`` for a sequence of Obstacles."""
    flat: list = []
    append_obstacle_rows(flat, obstacles, term)
    return np.array(flat, dtype=float).reshape(-1, ROW_COLUMNS)
