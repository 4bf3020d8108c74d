"""The step API: the paper's descent in pieces, one pose at a time.

    q_{i+1} = q_i + δ · F(q_i) / ‖F(q_i)‖,    F = −∇U     (eq. 5, 6)

Every descent loop is a loop over these four pieces, and so is anything that drives a
robot tick by tick:

* :func:`step`, one step of eq. (6) from a position along a force;
* :class:`Goal`, the goal test (the package's only one);
* :class:`ChordHeading`, the heading θ tangent to the path, fed one point at a time;
* :class:`Progress`, the stuck test of a :class:`ProgressWindow`, fed one point at a time.

They use plain floats and the ``math`` module (no NumPy in the loop), and each keeps only
what it needs. The compiled loops (``planners/compiled/step.py``) are their twins, the
same arithmetic in the same order, so a path is the same to the bit.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

#: The heading's chord length in steps of δ: 10 · 0.8 mm is an 8 mm chord.
HEADING_CHORD = 10


def step(x: float, y: float, fx: float, fy: float, delta: float) -> tuple[float, float] | None:
    """Eq. (6): the position δ along the force (fx, fy) from (x, y).

    ‖F‖ is √(Fx² + Fy²), correctly rounded (libm's hypot can differ from it in rare
    ties; the compiled twin computes the same). Returns None where ‖F‖ is zero or not
    finite: the force gives no direction, a local minimum of U.
    """
    norm = math.sqrt(fx * fx + fy * fy)
    if not (norm > 0.0 and math.isfinite(norm)):
        return None
    return x + delta * fx / norm, y + delta * fy / norm


class Goal(NamedTuple):
    """The ball at (x, y), reached when the robot's centre is within ``tolerance``.

    (A named tuple: immutable, and cheap enough to make once a frame.)
    """

    x: float
    y: float
    tolerance: float

    def reached(self, x: float, y: float) -> bool:
        """Whether the centre (x, y) is within the tolerance: ‖q − q_goal‖² ≤ tol²."""
        ex = x - self.x
        ey = y - self.y
        return ex * ex + ey * ey <= self.tolerance * self.tolerance


class ChordHeading:
    """θ tangent to the path, from the chord back to the latest earlier point at least
    ``HEADING_CHORD``·δ away.

    The ±δ zig-zag along a d0 boundary (where the net progress per step can drop to a
    tenth of δ) does not flip it, and it is causal: θ_i uses only q_0 … q_i, as a robot
    driving the path online would. A chord shorter than δ/2 (the robot dithering in
    place) keeps the previous heading.

    It keeps the points from the chord's tail on. ``capacity`` bounds them: past it the
    oldest is forgotten, so the chord is shorter than asked only after ``capacity``
    points in a row within one chord of each other (a robot held still that long).
    """

    __slots__ = ("_chord2", "_half2", "_points", "_capacity", "theta")

    def __init__(self, x: float, y: float, theta: float, delta: float,
                 capacity: int | None = 4096):
        self._chord2 = (HEADING_CHORD * delta) ** 2
        self._half2 = (0.5 * delta) ** 2
        self._points: deque[tuple[float, float]] = deque([(x, y)])
        self._capacity = capacity
        #: The heading at the latest point (radians).
        self.theta = theta

    def push(self, x: float, y: float) -> float:
        """Take the next point of the path; return the heading there."""
        points = self._points
        points.append((x, y))
        chord2 = self._chord2
        # The tail q_j moves on while q_{j+1} (not the new point) is still a chord away.
        while len(points) > 2:
            nx, ny = points[1]
            if (x - nx) ** 2 + (y - ny) ** 2 >= chord2:
                points.popleft()
            else:
                break
        if self._capacity is not None and len(points) > self._capacity:
            points.popleft()
        tx, ty = points[0]
        dx = x - tx
        dy = y - ty
        if dx * dx + dy * dy >= self._half2:
            self.theta = math.atan2(dy, dx)
        return self.theta


@dataclass(frozen=True)
class ProgressWindow:
    """Stuck when the last ``window`` steps moved the robot less than ``ratio·window·δ``.

    The normalised step of eq. (6) never lets the robot stop: in a local minimum it
    dithers by ±δ around the trap. Step reversals are no signal (they also happen,
    hundreds of times, on successful paths, from the chatter along a d0 boundary); net
    progress over a window is.
    """

    window: int = 200
    ratio: float = 0.05

    def threshold(self, delta: float) -> float:
        """The net progress below which the robot counts as stuck (metres)."""
        return self.ratio * self.window * delta

    def trap_location(self, xy: np.ndarray) -> tuple[float, float]:
        """Where the robot dithers: the mean of the window's last quarter of ``xy``."""
        tail = xy[-max(1, self.window // 4):]
        x, y = tail.mean(axis=0)
        return float(x), float(y)

    def tracker(self, x: float, y: float, delta: float) -> Progress:
        """A :class:`Progress` for this window from the point (x, y)."""
        return Progress(self, x, y, delta)


DEFAULT_DETECTOR = ProgressWindow()


class Progress:
    """The stuck test of a ProgressWindow, fed one point at a time.

    It keeps the last ``window + 1`` points in a ring, so its memory is fixed however
    long it runs.
    """

    __slots__ = ("_ring", "_size", "_count", "_below2", "_window", "_quarter")

    def __init__(self, detector: ProgressWindow, x: float, y: float, delta: float):
        self._window = detector.window
        self._size = detector.window + 1
        self._ring: list[tuple[float, float]] = [(x, y)] * self._size
        self._count = 1
        below = detector.threshold(delta)
        self._below2 = below * below
        self._quarter = max(1, detector.window // 4)

    def push(self, x: float, y: float) -> bool:
        """Take the next point; True when the last ``window`` steps made too little
        net progress: (x_i − x_{i−w})² + (y_i − y_{i−w})² < threshold²."""
        i = self._count
        self._ring[i % self._size] = (x, y)
        self._count = i + 1
        if i < self._window:
            return False
        ox, oy = self._ring[(i - self._window) % self._size]
        return (x - ox) ** 2 + (y - oy) ** 2 < self._below2

    def trap(self) -> tuple[float, float]:
        """Where the robot dithers: the mean of the window's last quarter of points
        (``ProgressWindow.trap_location``, the same operations)."""
        n = min(self._quarter, self._count)
        last = self._count - 1
        tail = np.array([self._ring[(last - k) % self._size] for k in range(n - 1, -1, -1)])
        x, y = tail.mean(axis=0)
        return float(x), float(y)
