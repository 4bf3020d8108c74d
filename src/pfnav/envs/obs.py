"""rSoccer's ``VSS-v0`` conventions (``docs/references.md#rsoccer``): positions from the
field's centre over 0.9 m, speeds over 1.198 m/s (440 rpm on a 0.026 m wheel), turn rates
over 1,716 °/s, each clipped to ±1.2; actions the two wheel speeds as a fraction of
1.198 m/s in [−1, 1], a wheel slower than 0.05 m/s stopped. Here in pfnav's frame (origin
at a corner) and back."""

from __future__ import annotations

import math

import numpy as np

from pfnav.soccer.field import CENTRE

POSITION = 0.9
SPEED = 1.198
TURN = math.radians(1716.0)
CLIP = 1.2
DEAD = 0.05
#: The action dtypes read without a conversion.
_FLOATS = (np.dtype(np.float32), np.dtype(np.float64))


def pos(x: float, y: float) -> tuple[float, float]:
    """A position, scaled."""
    return (x - CENTRE[0]) / POSITION, (y - CENTRE[1]) / POSITION


def unpos(u: float, v: float) -> tuple[float, float]:
    """A scaled position back in metres, in pfnav's frame."""
    return u * POSITION + CENTRE[0], v * POSITION + CENTRE[1]


def clipped(values: list[float]) -> np.ndarray:
    """The observation as float32, each value within ±CLIP: clipped as floats, then made
    float32, which gives ``np.clip``'s values on the float32 array (rounding keeps the
    order, and ±CLIP rounds to its bounds) in half its time."""
    return np.array([CLIP if v > CLIP else -CLIP if v < -CLIP else v for v in values],
                    dtype=np.float32)


def wheels(action) -> tuple[float, float]:
    """An action (two values in [−1, 1]) as wheel speeds (m/s), the dead band stopped.
    Beyond ±1 (inf too) is clipped; NaN is a ValueError, not driven (it would make every
    later observation and reward NaN). A float array of shape (2,), what a policy and the
    action space give, is read as it is; anything else through ``np.asarray`` (the same
    values: a float32 is exact as a float)."""
    if type(action) is np.ndarray and action.shape == (2,) and action.dtype in _FLOATS:
        a, b = action.tolist()
    else:
        a, b = np.asarray(action, dtype=float).reshape(2).tolist()
    if a != a or b != b:
        raise ValueError(f"action: expected 2 wheel speeds in [-1, 1], not NaN (got "
                         f"{[a, b]})")
    left = (-1.0 if a < -1.0 else 1.0 if a > 1.0 else a) * SPEED
    right = (-1.0 if b < -1.0 else 1.0 if b > 1.0 else b) * SPEED
    return (0.0 if abs(left) < DEAD else left), (0.0 if abs(right) < DEAD else right)


def action(left: float, right: float) -> np.ndarray:
    """Wheel speeds (m/s) as an action."""
    return np.clip(np.array([left / SPEED, right / SPEED], dtype=np.float32), -1.0, 1.0)
