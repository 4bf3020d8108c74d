"""Local escapes from a local minimum of the paper's field.

Both methods run the paper's descent, eq. (6), and act only when it stops short of the
ball (a detected local minimum, a collision ahead, the step limit of a leg):

* ``random-walk`` (Barraquand & Latombe, IJRR 10(6), 1991): a random walk of random
  length from where the robot is stuck, then descent again. The walk is Brownian-like:
  straight pieces of ``WALK_PIECE`` metres in uniformly random directions, collision
  checked at every δ; its number of pieces is drawn uniformly up to a bound that doubles
  each time the descent falls back into a minimum it has already met. Seeded from the
  scenario's ``seed``; at most ``MAX_TRIES`` walks and ``TOTAL_STEPS_FACTOR·max_steps``
  poses.
* ``virtual-obstacle`` (Chengqing, Ang, Krishnan & Lim, ICRA 2000): a repulsive source,
  the paper's barrier eq. (3) about a point, is left at each trap, so the field there
  rises and the next descent rolls out of the basin. Deterministic; at most
  ``MAX_TRIES`` sources.

Neither is complete: a walk may not find the way out within its tries, and virtual
sources can pile up in a narrow passage and seal it. The benchmark measures how often.
"""

from __future__ import annotations

import math

import numpy as np

from pfnav.fields import Repulsive
from pfnav.geometry import Obstacle, ObstacleArrays
from pfnav.planners.chain import Chain, finish, first_collision
from pfnav.planners.engine import descend_scenario
from pfnav.planners.registry import method
from pfnav.planners.result import Outcome

MAX_TRIES = 100
TOTAL_STEPS_FACTOR = 10  # all legs and walks together: at most this many times max_steps
#: ... and never more poses than this in all (10⁷ poses: a 240 MB path), whatever
#: max_steps: past it the plan ends with the outcome ``step_limit``.
MAX_TOTAL_POSES = 10_000_000
WALK_PIECE = 0.05  # m: one straight piece of a random walk
WALK_PIECES = 4  # the first bound on the number of pieces; doubles on a repeated minimum
MAX_WALK_PIECES = 64
SAME_MINIMUM = 0.03  # m: two traps this close are the same minimum
VIRTUAL_ETA = 1.0  # the virtual sources' η, as a fraction of the scenario's
VIRTUAL_D0 = 0.20  # m: the influence distance of a virtual source (0.05–0.2 tried; 0.2 escapes most)


def _leg(scenario, field, chain: Chain, budget: int):
    """One descent from the chain's pose on ``field`` (None: the scenario's own); the
    colliding pose, if any, is left out. It goes through ``descend_scenario``, which
    uses the compiled kernel for the built-in terms (virtual sources are Repulsive)."""
    steps = max(1, min(scenario.max_steps, budget))
    d = descend_scenario(scenario.replace(max_steps=steps), start=chain.pose, field=field)
    path = d.path[:-1] if d.outcome is Outcome.COLLISION else d.path
    chain.add(path)
    return d


def random_walk(rng: np.random.Generator, pose, pieces: int, world, delta: float) -> np.ndarray:
    """A collision-free random walk of ``pieces`` straight pieces from ``pose``.

    A piece that would collide stops at its last free pose; the next piece turns anew.
    """
    poses = [np.asarray(pose, dtype=float).reshape(1, 3)]
    here = poses[0][0]
    n = max(1, int(round(WALK_PIECE / delta)))
    for _ in range(pieces):
        heading = rng.uniform(-math.pi, math.pi)
        step = delta * np.array([math.cos(heading), math.sin(heading)])
        xy = here[:2] + step * np.arange(1, n + 1)[:, None]
        piece = np.column_stack([xy, np.full(n, heading)])
        free = _free_prefix(world, piece)
        if free:
            poses.append(piece[:free])
            here = piece[free - 1]
    return np.concatenate(poses)


def _free_prefix(world, poses: np.ndarray) -> int:
    """How many leading poses of ``poses`` are collision-free."""
    hit = first_collision(world, poses)
    return len(poses) if hit is None else hit[0]


def _budget(scenario) -> int:
    return min(TOTAL_STEPS_FACTOR * scenario.max_steps, MAX_TOTAL_POSES)


@method("random-walk", "on a local minimum, a seeded random walk, then descent again "
        "(Barraquand & Latombe); bounded tries")
def plan_random_walk(scenario):
    """Descent, and a seeded random walk out of each local minimum it falls into."""
    rng = np.random.default_rng(scenario.seed)
    world = scenario.world()
    chain = Chain(scenario.start)
    minima: list[tuple[float, float]] = []
    bound = WALK_PIECES
    walks = 0
    d = None
    while True:
        d = _leg(scenario, None, chain, _budget(scenario) - chain.steps)
        if d.outcome is Outcome.REACHED or walks >= MAX_TRIES or chain.steps >= _budget(scenario):
            break
        trap = d.minimum if d.minimum is not None else tuple(chain.pose[:2])
        if any(math.dist(trap, m) < SAME_MINIMUM for m in minima):
            bound = min(2 * bound, MAX_WALK_PIECES)
        else:
            minima.append(trap)
        walk = random_walk(rng, chain.pose, int(rng.integers(1, bound + 1)), world,
                           scenario.params.delta)
        chain.add(walk[:_budget(scenario) - chain.steps + 1])  # a walk is in the budget too
        walks += 1
    unreached = d.outcome if d.outcome is not Outcome.COLLISION else Outcome.LOCAL_MINIMUM
    if chain.steps >= _budget(scenario) and d.outcome is not Outcome.REACHED:
        unreached = Outcome.STEP_LIMIT
    return finish(scenario, chain, "random-walk", unreached, minimum=d.minimum,
                  walks=walks, minima=len(minima))


@method("virtual-obstacle", "on a local minimum, a repulsive source left at the trap so "
        "the field there rises, then descent again (Chengqing et al.)")
def plan_virtual_obstacle(scenario):
    """Descent, and a virtual repulsive source at each trap it falls into."""
    base = scenario.potential()
    p = scenario.params
    chain = Chain(scenario.start)
    sources: list[tuple[float, float]] = []
    d = None
    while True:
        field = None  # the scenario's own field, until the first trap
        if sources:
            virtual = ObstacleArrays.from_obstacles(Obstacle(s) for s in sources)
            field = base + Repulsive(virtual, VIRTUAL_ETA * p.eta, VIRTUAL_D0, "center")
        d = _leg(scenario, field, chain, _budget(scenario) - chain.steps)
        if (d.outcome is Outcome.REACHED or len(sources) >= MAX_TRIES
                or chain.steps >= _budget(scenario)):
            break
        # A trap: the field must rise there. A collision (the field drove the robot into
        # something): the field must rise where it would have hit, a step ahead of the
        # robot; a source at the robot itself would exert no force there.
        if d.minimum is not None:
            sources.append(d.minimum)
        else:
            sources.append((float(d.path[-1, 0]), float(d.path[-1, 1])))
    unreached = d.outcome if d.outcome is not Outcome.COLLISION else Outcome.LOCAL_MINIMUM
    if chain.steps >= _budget(scenario) and d.outcome is not Outcome.REACHED:
        unreached = Outcome.STEP_LIMIT
    return finish(scenario, chain, "virtual-obstacle", unreached, minimum=d.minimum,
                  virtual_obstacles=len(sources))
