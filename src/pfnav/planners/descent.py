"""The readable reference of the paper's planner: normalised steepest descent, eq. (6).

    q_{i+1} = q_i + δ · F(q_i) / ‖F(q_i)‖,    F = −∇U     (eq. 5, 6)

applied to the position only; the heading θ is tangent to the path (the paper's
differential-drive constraint), taken from the chord back to the latest earlier point at
least ``HEADING_CHORD``·δ away, so that the ±δ zig-zag along a d0 boundary (where the net
progress per step can drop to a tenth of δ) does not flip it. The chord is causal: θ_i
uses only q_0 … q_i, as a robot driving the path online would.

This loop is the oracle the compiled kernel is tested against: keep it plain.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pfnav.fields import Field
from pfnav.geometry import World
from pfnav.planners.minima import DEFAULT_DETECTOR, ProgressWindow
from pfnav.planners.result import Outcome

#: The heading's chord length in steps of δ: 10 · 0.8 mm is an 8 mm chord.
HEADING_CHORD = 10


@dataclass(frozen=True, eq=False)
class Descent:
    """The raw result of one descent: poses, how it ended, where.

    ``length`` and ``clearance`` (the smallest footprint-to-obstacle gap, inf without
    obstacles) are filled in by a planner that measured them on the way (the compiled
    kernel); None means "not measured", and ``result_from`` measures them from the path.
    """

    path: np.ndarray  # (N, 3)
    outcome: Outcome
    minimum: tuple[float, float] | None = None
    hit: int | None = None
    length: float | None = None
    clearance: float | None = None


def chord_heading(xy: np.ndarray, i: int, j: int, previous: float, delta: float):
    """θ_i from the chord q_i − q_j, and the new tail index j.

    j advances while q_{j+1} is still at least HEADING_CHORD·δ from q_i, so the chord is
    about that long once the path is; before that it reaches back to the start. A chord
    shorter than δ/2 (the robot dithering in place) keeps the previous heading.
    """
    reach = (HEADING_CHORD * delta) ** 2
    while j + 1 < i and (xy[i, 0] - xy[j + 1, 0]) ** 2 + (xy[i, 1] - xy[j + 1, 1]) ** 2 >= reach:
        j += 1
    dx = xy[i, 0] - xy[j, 0]
    dy = xy[i, 1] - xy[j, 1]
    if dx * dx + dy * dy < (0.5 * delta) ** 2:
        return previous, j
    return math.atan2(dy, dx), j


def descend(
    field: Field,
    start,
    goal,
    *,
    delta: float,
    tolerance: float,
    max_steps: int,
    world: World,
    detector: ProgressWindow = DEFAULT_DETECTOR,
) -> Descent:
    """Follow F/‖F‖ from ``start`` (x, y, θ) until the goal, a trap, a collision or the limit."""
    capacity = min(max_steps + 1, 4096)
    xy = np.empty((capacity, 2))
    theta = np.empty(capacity)
    xy[0] = start[:2]
    theta[0] = start[2]
    goal = np.asarray(goal, dtype=float)
    stuck_below = detector.threshold(delta)
    outcome, minimum, hit = Outcome.STEP_LIMIT, None, None
    i = j = 0
    while True:
        q = xy[i]
        ex, ey = q[0] - goal[0], q[1] - goal[1]
        if ex * ex + ey * ey <= tolerance * tolerance:
            outcome = Outcome.REACHED
            break
        if i == max_steps:
            break
        force = -field.gradient(q)
        # √(Fx² + Fy²), correctly rounded here and in the kernel alike (the schema's
        # bounds keep the squares finite); libm's hypot differs from it in rare ties.
        norm = math.sqrt(force[0] * force[0] + force[1] * force[1])
        if not (norm > 0.0 and math.isfinite(norm)):
            outcome, minimum = Outcome.LOCAL_MINIMUM, (float(q[0]), float(q[1]))
            break
        i += 1
        if i == len(xy):
            xy = np.concatenate([xy, np.empty_like(xy)])
            theta = np.concatenate([theta, np.empty_like(theta)])
        xy[i] = q + delta * force / norm
        theta[i], j = chord_heading(xy, i, j, theta[i - 1], delta)
        hit = world.collision((xy[i, 0], xy[i, 1], theta[i]))
        if hit is not None:
            outcome = Outcome.COLLISION
            break
        w = detector.window
        if i >= w and ((xy[i, 0] - xy[i - w, 0]) ** 2 + (xy[i, 1] - xy[i - w, 1]) ** 2
                       < stuck_below * stuck_below):
            outcome = Outcome.LOCAL_MINIMUM
            minimum = detector.trap_location(xy[: i + 1])
            break
    path = np.column_stack([xy[: i + 1], theta[: i + 1]])
    return Descent(path, outcome, minimum, hit)
