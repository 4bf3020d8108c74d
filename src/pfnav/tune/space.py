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
  switch_m, push, keeper_r; objectives ``goal_difference`` (mean) and ``touches``
  (pfnav's a minute).
"""

from __future__ import annotations

from pfnav.errors import PfnavError, unknown

#: name → (low, high, log scale, the default)
SPACES: dict[str, dict[str, tuple[float, float, bool, float]]] = {
    "quality": {"xi": (0.2, 5.0, True, 1.0), "eta": (0.2, 20.0, True, 2.82),
                "d0": (0.05, 0.35, False, 0.14), "delta": (0.0002, 0.004, True, 0.0008)},
    "motion": {"horizon": (0.0, 2.0, False, 1.0), "cruise": (0.4, 1.0, False, 0.8),
               "turn_gain": (4.0, 30.0, True, 15.0), "lookahead": (0.01, 0.15, False, 0.05),
               "d0": (0.06, 0.3, False, 0.14), "dodge_s": (0.2, 2.0, False, 1.0),
               "dodge_margin": (0.0, 0.06, False, 0.02)},
    "match": {"far": (0.1, 2.0, False, 1.0), "contest": (0.0, 0.3, False, 0.0),
              "strike": (0.05, 0.5, False, 0.25), "clear": (0.0, 1.0, False, 0.5),
              "switch_m": (0.0, 0.3, False, 0.1), "push": (0.0, 0.5, False, 0.3),
              "keeper_r": (0.0, 0.8, False, 0.4)},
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
