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


def pos(x: float, y: float) -> tuple[float, float]:
    """A position, scaled."""
    return (x - CENTRE[0]) / POSITION, (y - CENTRE[1]) / POSITION


def unpos(u: float, v: float) -> tuple[float, float]:
    """A scaled position back in metres, in pfnav's frame."""
    return u * POSITION + CENTRE[0], v * POSITION + CENTRE[1]


def clipped(values: list[float]) -> np.ndarray:
    """The observation as float32, each value within ±CLIP."""
    return np.clip(np.asarray(values, dtype=np.float32), -CLIP, CLIP)


def wheels(action) -> tuple[float, float]:
    """An action (two values in [−1, 1]) as wheel speeds (m/s), the dead band stopped.
    Beyond ±1 (inf too) is clipped; NaN is a ValueError, not driven (it would make every
    later observation and reward NaN)."""
    given = np.asarray(action, dtype=float).reshape(2)
    if np.isnan(given).any():
        raise ValueError(f"action: expected 2 wheel speeds in [-1, 1], not NaN (got "
                         f"{given.tolist()})")
    out = []
    for a in np.clip(given, -1.0, 1.0):
        v = float(a) * SPEED
        out.append(0.0 if abs(v) < DEAD else v)
    return out[0], out[1]


def action(left: float, right: float) -> np.ndarray:
    """Wheel speeds (m/s) as an action."""
    return np.clip(np.array([left / SPEED, right / SPEED], dtype=np.float32), -1.0, 1.0)
