"""The readable reference of the paper's planner: normalised steepest descent, eq. (6).

    q_{i+1} = q_i + δ · F(q_i) / ‖F(q_i)‖,    F = −∇U     (eq. 5, 6)

applied to the position only; the heading θ is tangent to the path (the paper's
differential-drive constraint, :class:`~pfnav.planners.step.ChordHeading`).

The loop is the step API's pieces in order (``planners/step.py``): the goal test, the
step, the heading, the collision test, the stuck window. It is the oracle the compiled
kernel is tested against: keep it plain.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from pfnav.fields import Field
from pfnav.planners.result import Descent, Outcome
from pfnav.planners.step import DEFAULT_DETECTOR, ChordHeading, Goal, ProgressWindow, step


class Collider(Protocol):
    """What the descent asks of a world: what the footprint at a pose hits, or None."""

    def collision(self, pose) -> int | None:
        """-1 for the field's boundary, an obstacle's index, or None."""


def descend(
    field: Field,
    start,
    goal,
    *,
    delta: float,
    tolerance: float,
    max_steps: int,
    world: Collider,
    detector: ProgressWindow = DEFAULT_DETECTOR,
) -> Descent:
    """Follow F/‖F‖ from ``start`` (x, y, θ) until the goal, a trap, a collision or the limit."""
    capacity = min(max_steps + 1, 4096)
    xy = np.empty((capacity, 2))
    theta = np.empty(capacity)
    x, y = float(start[0]), float(start[1])
    xy[0] = x, y
    theta[0] = start[2]
    target = Goal(float(goal[0]), float(goal[1]), tolerance)
    # Every point can stay the chord's tail: no capacity, as a path keeps them all anyway.
    heading = ChordHeading(x, y, float(start[2]), delta, capacity=None)
    progress = detector.tracker(x, y, delta)
    outcome, minimum, hit = Outcome.STEP_LIMIT, None, None
    i = 0
    while True:
        if target.reached(x, y):
            outcome = Outcome.REACHED
            break
        if i == max_steps:
            break
        fx, fy = field.force(xy[i])
        moved = step(x, y, float(fx), float(fy), delta)
        if moved is None:
            outcome, minimum = Outcome.LOCAL_MINIMUM, (x, y)
            break
        x, y = moved
        i += 1
        if i == len(xy):
            xy = np.concatenate([xy, np.empty_like(xy)])
            theta = np.concatenate([theta, np.empty_like(theta)])
        xy[i] = x, y
        theta[i] = heading.push(x, y)
        hit = world.collision((x, y, theta[i]))
        if hit is not None:
            outcome = Outcome.COLLISION
            break
        if progress.push(x, y):
            outcome = Outcome.LOCAL_MINIMUM
            minimum = progress.trap()
            break
    path = np.column_stack([xy[: i + 1], theta[: i + 1]])
    return Descent(path, outcome, minimum, hit)
