"""What each benchmark tunes and for what: its parameters' ranges, its objectives and
their directions.

- ``quality``: the paper's method on random soccer scenes: ξ, η, d0, δ (Table I: 1.00,
  2.82, 0.14 m, 0.0008 m); objectives ``success`` (the share of solvable scenes reached),
  ``length_ratio`` (mean path length over the shortest, reached scenes), ``clearance``
  (mean smallest clearance, m).
- ``motion``: the Navigator among moving robots (``bench motion``'s scenes, no approach):
  its prediction horizon, cruise, turn gain, lookahead, d0 and dodge; objectives
  ``success``, ``time`` (median time to the ball, s), ``collisions`` (share of scenes).
- ``match``: the ``pfnav`` strategy against ``chaser``: far, contest, strike, clear,
  switch_m, push, keeper_r, stuck_s, crowd_s, the attack's charge, shoot, support and
  ahead_s;
  objectives ``goal_difference`` (mean) and ``touches`` (pfnav's a minute).
"""

from __future__ import annotations

import dataclasses
import inspect
from typing import Any

from pfnav.errors import PfnavError, unknown
from pfnav.robot import settings
from pfnav.scenarios.model import Params
from pfnav.soccer.roles import Roles

#: name → (low, high, log scale): the ranges searched.
RANGES: dict[str, dict[str, tuple[float, float, bool]]] = {
    "quality": {"xi": (0.2, 5.0, True), "eta": (0.2, 20.0, True), "d0": (0.05, 0.35, False),
                "delta": (0.0002, 0.004, True)},
    "motion": {"horizon": (0.0, 2.0, False), "cruise": (0.4, 1.0, False),
               "turn_gain": (4.0, 30.0, True), "lookahead": (0.01, 0.15, False),
               "d0": (0.06, 0.3, False), "dodge_s": (0.2, 2.0, False),
               "dodge_margin": (0.0, 0.06, False)},
    "match": {"far": (0.1, 2.0, False), "contest": (0.0, 0.3, False),
              "strike": (0.05, 0.5, False), "clear": (0.0, 1.0, False),
              "switch_m": (0.0, 0.3, False), "push": (0.0, 0.5, False),
              "keeper_r": (0.0, 0.8, False),
              "stuck_s": (0.0, 5.0, False), "crowd_s": (0.0, 3.0, False),
              "charge": (0.0, 1.5, False), "shoot": (0.0, 0.15, False),
              "support": (0.0, 0.6, False), "ahead_s": (0.0, 0.5, False)},
}


def shipped(bench: str, name: str) -> float:
    """The default pfnav ships for one parameter, read where it is defined (said once):
    quality's from ``Params``, motion's from the Navigator's settings groups
    (``robot/settings.py``, by flat name), match's from ``Roles``'s keywords."""
    value: Any
    if bench == "quality":
        value = {f.name: f.default for f in dataclasses.fields(Params)}[name]
    elif bench == "motion":
        value = settings.default(name)
    else:
        value = inspect.signature(Roles).parameters[name].default
    return float(value)


#: name → (low, high, log scale, the default)
SPACES: dict[str, dict[str, tuple[float, float, bool, float]]] = {
    bench: {name: (*bounds, shipped(bench, name)) for name, bounds in space.items()}
    for bench, space in RANGES.items()
}
#: name → "maximize" or "minimize"
OBJECTIVES: dict[str, dict[str, str]] = {
    "quality": {"success": "maximize", "length_ratio": "minimize", "clearance": "maximize"},
    "motion": {"success": "maximize", "time": "minimize", "collisions": "minimize"},
    "match": {"goal_difference": "maximize", "touches": "minimize"},
}


def check(bench: str, objectives: list[str]) -> list[str]:
    """The bench and its objectives, checked: a one-line error naming the option."""
    if bench not in SPACES:
        raise unknown("benchmark", bench, SPACES, key="--bench")
    objectives = [o.strip() for o in objectives if o.strip()]
    if not objectives:
        raise PfnavError(f"--objectives: none given; allowed for {bench}: "
                         f"{', '.join(OBJECTIVES[bench])}")
    for o in objectives:
        if o not in OBJECTIVES[bench]:
            raise unknown(f"objective for {bench}", o, OBJECTIVES[bench], key="--objectives")
    if len(set(objectives)) != len(objectives):
        raise PfnavError(f"--objectives: '{','.join(objectives)}' names one twice")
    return objectives


def defaults(bench: str) -> dict[str, float]:
    """The parameters as pfnav ships them."""
    return {k: v[3] for k, v in SPACES[bench].items()}


def within(bench: str, params: dict) -> dict[str, float]:
    """Given parameters checked against the bench's space (an unknown name or a value
    outside its range is a one-line error), the rest at their defaults."""
    space = SPACES[bench]
    out = defaults(bench)
    for k, v in params.items():
        if k not in space:
            raise unknown(f"parameter for {bench}", k, space, key="--set")
        low, high = space[k][0], space[k][1]
        if not isinstance(v, (int, float)) or isinstance(v, bool) or not low <= v <= high:
            raise PfnavError(f"--set: {k}: expected a number in [{low:g}, {high:g}] "
                             f"(got {v!r})")
        out[k] = float(v)
    return out
