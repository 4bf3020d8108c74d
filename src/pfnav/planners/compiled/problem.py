"""A descent packed as flat arrays, the compiled kernel's only input.

Anything the kernel cannot represent is refused by :func:`pack_field` (it returns None),
and the caller falls back to the reference. The arrays' columns and slots are named in
``layout.py``.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass
from functools import cached_property, partial

import numpy as np

from pfnav.fields import Attractive, Repulsive, Walls
from pfnav.planners.compiled.layout import (
    ATTRACTIVE,
    MAX_STEPS,
    REPULSIVE,
    ROW_COLUMNS,
    SCALARS,
    START_THETA,
    TERM,
    TERM_COLUMNS,
    WALLS,
    append_obstacle_rows,
    array_rows,
    obstacle_rows,
    scalars,
)
from pfnav.planners.step import DEFAULT_DETECTOR, ProgressWindow


@dataclass(frozen=True, eq=False)
class Problem:
    """A descent as flat arrays, the kernel's only input.

    ``term_kind`` holds each term's code and ``terms`` its row (``(T, TERM_COLUMNS)``);
    ``field_obstacles`` and ``world_obstacles`` are obstacle rows (``(M, ROW_COLUMNS)``;
    the kernel reads the term of the field's rows only; where the field's obstacles are
    the world's, one array is both); ``scalars`` holds the settings in their named
    slots. ``layout.py`` names every column and slot.
    """

    term_kind: np.ndarray  # (T,) int64
    terms: np.ndarray  # (T, TERM_COLUMNS)
    field_obstacles: np.ndarray  # (M, ROW_COLUMNS)
    world_obstacles: np.ndarray  # (K, ROW_COLUMNS)
    scalars: np.ndarray  # (SCALARS,)

    # Read once each (a Problem's arrays are never written: the kernel only reads them),
    # for a Scenario's packing that is reused plan after plan.
    @cached_property
    def arguments(self) -> tuple:
        """The arrays in the order the compiled descent takes them."""
        return (self.term_kind, self.terms, self.field_obstacles, self.world_obstacles,
                self.scalars)

    @cached_property
    def max_steps(self) -> int:
        """The step limit."""
        return int(self.scalars[MAX_STEPS])

    @cached_property
    def start_theta(self) -> float:
        """The start's heading (radians)."""
        return float(self.scalars[START_THETA])

    @cached_property
    def obstacles(self) -> int:
        """The larger of the two obstacle counts (the kernel's grid mode is chosen on it)."""
        return max(len(self.field_obstacles), len(self.world_obstacles))


def _terms(s, goal):
    """The scenario's terms in ``Scenario.potential``'s order: kinds and parameter rows."""
    p = s.params
    body = s.distance == "body"
    offset = s.robot_reach if body else 0.0
    kinds = [ATTRACTIVE]
    terms = [(p.xi, goal[0], goal[1], 0.0, 0.0, 0.0)]
    if s.obstacles:
        kinds.append(REPULSIVE)
        terms.append((p.eta, p.d0, 1.0 if body else 0.0, offset, 0.0, float(len(s.obstacles))))
    if s.walls is not None:
        kinds.append(WALLS)
        terms.append((s.walls.eta, s.walls.d0, s.field_size[0], s.field_size[1], offset, 0.0))
    return kinds, terms


def _scalars(s, start, goal, detector) -> tuple:
    """``layout.scalars`` for a scenario's own descent, written out in the slots' order
    (this runs once a plan, and a call with eleven keywords costs a microsecond; a test
    holds the two together). The field's obstacles are the world's: shared."""
    return (s.field_size[0], s.field_size[1], 0.5 * s.robot_size, 1.0, start[0], start[1],
            start[2], goal[0], goal[1], s.params.delta, s.tolerance, s.max_steps,
            detector.window, detector.ratio)


def pack_scenarios(scenarios, detector: ProgressWindow | None = None):
    """Every scenario's own descent (``scenario.potential()`` in ``scenario.world()``),
    packed straight from its obstacles, without building the NumPy field objects, and
    concatenated. Returns ``(offsets, arrays)``: scenario k owns rows
    ``offsets[k, 0]:offsets[k, 1]`` of the term arrays, ``offsets[k, 2]:offsets[k, 3]`` of
    the field obstacles, ``offsets[k, 4]:offsets[k, 5]`` of the world's, and row k of the
    others; term ranges and term indices count from its own first row.

    It must stay what :func:`pack_field` gives for ``scenario.potential()`` and
    ``scenario.world()``; a test holds the two together.
    """
    detector = detector or DEFAULT_DETECTOR
    n = len(scenarios)
    counts = np.array([len(s.obstacles) for s in scenarios], dtype=np.int64)
    # The repulsive term follows the attractive one (term 1), and the field's obstacles
    # are the world's: one array serves both.
    flat: list = []
    for s in scenarios:
        append_obstacle_rows(flat, s.obstacles, 1.0)
    rows = np.array(flat, dtype=float).reshape(-1, ROW_COLUMNS)
    kinds, terms, per = [], [], np.zeros(n, dtype=np.int64)
    settings = []
    for k, s in enumerate(scenarios):
        kk, tt = _terms(s, s.goal)
        kinds += kk
        terms += tt
        per[k] = len(kk)
        settings.append(_scalars(s, s.start, s.goal, detector))
    scal = np.array(settings, dtype=float).reshape(-1, SCALARS)
    offsets = np.empty((n, 6), dtype=np.int64)
    t_end = np.cumsum(per)
    o_end = np.cumsum(counts)
    offsets[:, 1] = t_end
    offsets[:, 0] = t_end - per
    offsets[:, 3] = offsets[:, 5] = o_end
    offsets[:, 2] = offsets[:, 4] = o_end - counts
    arrays = (np.array(kinds, dtype=np.int64), np.array(terms, dtype=float).reshape(-1, TERM_COLUMNS),
              rows, rows, scal)
    return offsets, arrays


def pack_scenario(scenario, goal=None, start=None, detector: ProgressWindow | None = None
                  ) -> Problem:
    """One scenario's descent (to ``goal`` from ``start``, its own by default), packed as
    :func:`pack_scenarios` packs many (a test holds the two together), with fewer NumPy
    calls: this is most of ``plan``'s own overhead."""
    goal = scenario.goal if goal is None else goal
    start = scenario.start if start is None else start
    kinds, terms = _terms(scenario, goal)
    rows = obstacle_rows(scenario.obstacles, 1.0)  # the field's are the world's
    return Problem(np.array(kinds, dtype=np.int64), np.array(terms, dtype=float), rows, rows,
                   np.array(_scalars(scenario, start, goal, detector or DEFAULT_DETECTOR)))


#: Each Scenario's own descent, packed once: id -> (a weak reference to it, its Problem).
#: A Scenario is frozen, so its packing cannot change; the entry goes with the scenario.
#: (The kernel only reads a Problem's arrays.)
_PACKED: dict[int, tuple[weakref.ref, Problem]] = {}


def _forget(key: int, ref: weakref.ref) -> None:
    """Drop a dead scenario's entry (unless the slot already holds another's)."""
    if _PACKED.get(key, (None,))[0] is ref:
        del _PACKED[key]


def scenario_problem(scenario) -> Problem:
    """``pack_scenario(scenario)``, its own descent, packed on the first plan of this
    Scenario object and then reused: a plan from the same Scenario (or a built-in, which
    is one shared Scenario) skips the packing (about 6 µs of paper-1's 90)."""
    key = id(scenario)
    hit = _PACKED.get(key)
    if hit is not None and hit[0]() is scenario:
        return hit[1]
    problem = pack_scenario(scenario)
    ref = weakref.ref(scenario, partial(_forget, key))
    _PACKED[key] = (ref, problem)
    return problem


def pack_field(field, start, goal, *, delta, tolerance, max_steps, world,
               detector: ProgressWindow) -> Problem | None:
    """The arguments of ``descend()`` packed for the kernel, or None where it cannot run
    them: a term of another type (a subclass counts as another type: it may change the
    gradient), an unknown distance mode, or a detector that is not a ProgressWindow."""
    if type(detector) is not ProgressWindow:
        return None
    kinds, terms, blocks = [], [], []
    first = 0
    for t, term in enumerate(field.terms()):
        kind = type(term)
        if kind is Attractive:
            kinds.append(ATTRACTIVE)
            terms.append((term.xi, term.goal[0], term.goal[1], 0.0, 0.0, 0.0))
        elif kind is Repulsive:
            if term.distance not in ("center", "body"):
                return None
            rows = array_rows(term.obstacles, t)
            kinds.append(REPULSIVE)
            terms.append((term.eta, term.d0, 1.0 if term.distance == "body" else 0.0,
                          term.offset, float(first), float(first + len(rows))))
            blocks.append(rows)
            first += len(rows)
        elif kind is Walls:
            kinds.append(WALLS)
            terms.append((term.eta, term.d0, term.size[0], term.size[1], term.offset, 0.0))
        else:
            return None
    field_rows = np.concatenate(blocks) if blocks else np.empty((0, ROW_COLUMNS))
    world_rows = array_rows(world.obstacles, -1)
    shared = (len(field_rows) == len(world_rows)
              and np.array_equal(field_rows[:, :TERM], world_rows[:, :TERM]))
    if shared:  # one array for both, as pack_scenario gives
        world_rows = field_rows
    return Problem(
        np.array(kinds, dtype=np.int64), np.array(terms, dtype=float).reshape(-1, TERM_COLUMNS),
        field_rows, world_rows,
        np.array(scalars(field_length=world.size[0], field_width=world.size[1],
                         robot_half=world.robot_half, shared=shared, start=start, goal=goal,
                         delta=delta, tolerance=tolerance, max_steps=max_steps,
                         window=detector.window, ratio=detector.ratio), dtype=float))

