"""Seeded random scenarios: soccer scenes on the FIRA / IEEE VSSS field.

Every generator takes a seed or a ``numpy.random.Generator``; there is no global state.
"""

from __future__ import annotations

import math

import numpy as np

from pfnav.errors import ScenarioError
from pfnav.geometry import Obstacle
from pfnav.scenarios.model import FIELD_SIZE, ROBOT_SIZE, Params, Scenario


def as_generator(seed) -> np.random.Generator:
    """``seed`` as a Generator (a Generator is used as it is)."""
    return seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)


def random_soccer(
    seed=0,
    *,
    robots: int = 5,
    params: Params | None = None,
    field_size: tuple[float, float] = FIELD_SIZE,
    robot_size: float = ROBOT_SIZE,
    clearance: float | None = None,
    name: str | None = None,
    max_tries: int = 10_000,
) -> Scenario:
    """A random soccer scene: ``robots`` other robots (squares, random headings) placed
    apart from each other, and a start and a ball at least ``clearance`` (default d0)
    from every robot's centre, all footprints inside the field.
    """
    rng = as_generator(seed)
    params = params or Params()
    clearance = params.d0 if clearance is None else clearance
    length, width = field_size
    reach = 0.5 * robot_size * math.sqrt(2.0)  # a footprint inside the field at any heading

    def draw() -> np.ndarray:
        return np.array([rng.uniform(reach, length - reach), rng.uniform(reach, width - reach)])

    centers: list[np.ndarray] = []
    for _ in range(max_tries):
        if len(centers) == robots:
            break
        c = draw()
        if all(np.linalg.norm(c - o) > 2.0 * reach for o in centers):
            centers.append(c)
    else:
        raise ScenarioError(f"could not place {robots} robots apart in {max_tries} tries; "
                            "the field is too crowded for them", key="robots")

    def free_point() -> np.ndarray:
        for _ in range(max_tries):
            p = draw()
            if all(np.linalg.norm(p - o) >= max(clearance, 2.0 * reach) for o in centers):
                return p
        raise ScenarioError(f"could not place a start or a ball {clearance:g} m clear of "
                            f"the robots in {max_tries} tries", key="clearance")

    start, goal = free_point(), free_point()
    angles = rng.uniform(-math.pi, math.pi, size=robots)
    heading = float(rng.uniform(-math.pi, math.pi))
    obstacles = tuple(Obstacle((float(c[0]), float(c[1])), "square", robot_size, float(a))
                      for c, a in zip(centers, angles))
    return Scenario(
        start=(float(start[0]), float(start[1]), heading),
        goal=(float(goal[0]), float(goal[1])),
        obstacles=obstacles,
        params=params,
        field_size=field_size,
        robot_size=robot_size,
        name=name or "random-soccer",
        description="random soccer scene",
    )


def random_soccer_scenes(n: int, seed=0, **kwargs) -> list[Scenario]:
    """``n`` scenes from one seed; scene ``i`` is named ``soccer-{seed}-{i}``."""
    rng = as_generator(seed)
    label = seed if isinstance(seed, int) else "rng"
    return [random_soccer(rng, name=f"soccer-{label}-{i}", **kwargs) for i in range(n)]
