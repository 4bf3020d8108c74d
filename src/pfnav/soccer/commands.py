"""A team's wheel commands, checked once a tick before they reach the physics: three pairs
of finite wheel speeds (m/s), or an error that names the strategy and the first robot whose
pair is wrong; never a NaN into the physics.

What every strategy gives (a list or tuple of three tuples of two finite Python floats) is
checked without NumPy (``plain``), the match tick's common case; anything else (ints,
NumPy numbers or arrays, lists as pairs) through NumPy, as floats (``checked``).
"""

from __future__ import annotations

import math

import numpy as np

from pfnav import checks
from pfnav.errors import cut
from pfnav.soccer.result import TEAMS


def plain(wheels) -> list[tuple[float, float]] | None:
    """The three pairs where they are a list or tuple of three tuples of two finite Python
    floats, as they are; None for anything else."""
    if (type(wheels) is not list and type(wheels) is not tuple) or len(wheels) != 3:
        return None
    p, q, r = wheels
    if (type(p) is not tuple or type(q) is not tuple or type(r) is not tuple
            or len(p) != 2 or len(q) != 2 or len(r) != 2):
        return None
    (a, b), (c, d), (e, f) = p, q, r
    if (type(a) is not float or type(b) is not float or type(c) is not float
            or type(d) is not float or type(e) is not float or type(f) is not float):
        return None
    # Finite, all six: any NaN or infinity makes the sum one; a sum of finite numbers that
    # overflows is left to ``checked``'s NumPy check.
    return [p, q, r] if math.isfinite(a + b + c + d + e + f) else None


def checked(wheels, team: int, spec: str) -> list[tuple[float, float]]:
    """Team ``team``'s (0 blue, 1 yellow; its strategy ``spec``) three wheel pairs as
    tuples of floats; a ScenarioError (``bad``) where they are not three pairs of finite
    numbers."""
    pairs = plain(wheels)
    if pairs is not None:
        return pairs
    try:
        given = np.asarray(wheels, dtype=float)
        good = given.shape == (3, 2) and bool(np.isfinite(given).all())
    except (TypeError, ValueError):
        good = False
    if not good:
        raise bad(wheels, team, spec)
    return list(map(tuple, given.tolist()))


def bad(wheels, team: int, spec: str) -> checks.ScenarioError:
    """The error for a team's ``act()`` that did not give 3 pairs of finite wheel speeds:
    it names the strategy and the first robot whose pair is wrong."""
    what = f"the strategy '{cut(spec, 80)}'"
    try:
        count = len(wheels)
    except TypeError:
        count = -1
    if count != 3 or isinstance(wheels, (str, bytes)):
        got = f"{count} commands" if count >= 0 and not isinstance(wheels, (str, bytes)) \
            else checks.show(wheels)
        return checks.ScenarioError(f"{what}: act() returned {got} for 3 robots; expected "
                                    "3 pairs of wheel speeds (m/s)", key=TEAMS[team])
    for k, pair in enumerate(wheels):
        try:
            left, right = (float(v) for v in pair)
            if math.isfinite(left) and math.isfinite(right):
                continue
        except (TypeError, ValueError):
            pass
        return checks.ScenarioError(f"{what}: act() gave robot {TEAMS[team]}{k} the wheel "
                                    f"speeds {checks.show(pair)}; expected 2 finite "
                                    "numbers (m/s)", key=TEAMS[team])
    return checks.ScenarioError(f"{what}: act() returned {checks.show(wheels)}; "
                                "expected 3 pairs of finite wheel speeds (m/s)",
                                key=TEAMS[team])
