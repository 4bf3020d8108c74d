"""Telling a trapped robot from a slow one.

The normalised step of eq. (6) never lets the robot stop: in a local minimum it dithers
by ±δ around the trap. Step reversals are no signal (they also happen, hundreds of times,
on successful paths, from the chatter along a d0 boundary); net progress over a window is.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ProgressWindow:
    """Stuck when the last ``window`` steps moved the robot less than ``ratio·window·δ``."""

    window: int = 200
    ratio: float = 0.05

    def threshold(self, delta: float) -> float:
        return self.ratio * self.window * delta

    def trap_location(self, xy: np.ndarray) -> tuple[float, float]:
        """Where the robot dithers: the mean of the window's last quarter."""
        tail = xy[-max(1, self.window // 4):]
        x, y = tail.mean(axis=0)
        return float(x), float(y)


DEFAULT_DETECTOR = ProgressWindow()
