"""Small, checked statistics for the benchmarks."""

from __future__ import annotations

import math

import numpy as np

from pfnav.units import wrap_array


def wilson(successes: int, trials: int, z: float = 1.959963984540054) -> tuple[float, float]:
    """The Wilson score interval for a binomial proportion (95 % for the default z).

    p̂ = k/n; centre (p̂ + z²/2n) / (1 + z²/n); half width
    z·√(p̂(1 − p̂)/n + z²/4n²) / (1 + z²/n). (nan, nan) with no trials.
    """
    if trials <= 0:
        return math.nan, math.nan
    p = successes / trials
    z2 = z * z
    denom = 1.0 + z2 / trials
    centre = (p + z2 / (2 * trials)) / denom
    half = z * math.sqrt(p * (1 - p) / trials + z2 / (4 * trials * trials)) / denom
    # At 0 and at n successes the bound is exactly the rate (centre ∓ half rounds a hair
    # off it, which would draw a negative error bar).
    low = 0.0 if successes <= 0 else max(0.0, min(p, centre - half))
    high = 1.0 if successes >= trials else min(1.0, max(p, centre + half))
    return low, high


def heading_change(path: np.ndarray) -> float:
    """Σ |Δθ| along a path ``(N, 3)``, each turn wrapped to (−π, π]."""
    if len(path) < 2:
        return 0.0
    return float(np.abs(wrap_array(np.diff(path[:, 2]))).sum())


def smoothness(path: np.ndarray) -> float:
    """Total heading change per metre, rad/m (0 for a straight path; nan with no length).

    The turn from the start's given heading onto the path (pose 0 to pose 1) is not
    counted: it is a turn in place the scene imposes, not a bend of the planned path,
    and on a short path it would swamp everything else.
    """
    length = float(np.linalg.norm(np.diff(path[:, :2], axis=0), axis=1).sum()) if len(path) > 1 else 0.0
    return heading_change(path[1:]) / length if length > 0 else math.nan


def percentile(values, q: float) -> float:
    """The q-th percentile of the finite values (NaN when there are none)."""
    values = [v for v in values if v is not None and math.isfinite(v)]
    return float(np.percentile(values, q)) if values else math.nan


def mean(values) -> float:
    """The mean of the finite values (NaN when there are none)."""
    values = [v for v in values if v is not None and math.isfinite(v)]
    return float(np.mean(values)) if values else math.nan
