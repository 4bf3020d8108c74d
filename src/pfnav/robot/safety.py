"""A safe command among robots that move blindly: a dynamic window over the wheel speeds.

The field steers toward the ball; it does not know that the robot beside ours, moving at
0.8 m/s, will be where ours is in a third of a second. Each frame where the robots'
velocities are known, the Navigator checks its own command: it rolls ours forward over
``horizon`` seconds (the wheels ramping from their present speeds at the robot's
acceleration) and every other robot at its velocity (bouncing off the field's edges, as
they do), and where they would come within ``contact`` of each other, or ours would leave
the field within ``walls`` seconds, it takes instead the best of a grid of wheel-speed
pairs (a dynamic window, Fox, Burgard & Thrun 1997): the safe pair that makes the most
progress the way the field leads, or, where none is safe, the one that puts the contact
off longest.

The ball ends a rollout where the robot may meet it (no approach asked, or lined up
behind it); else it is one more body to keep clear of (``ball`` = x, y, vx, vy, the
centre distance that counts as touching it, and whether that is a meeting).

The rollout and the choice are written once, in ``planners/window_core.py``: this
module runs them as Python under ``engine="reference"``, and
``planners/compiled/window.py`` compiles the same functions for the Navigator, so there
is no twin to keep equal by hand. A robot is taken as the disc that holds its body (the
camera gives no heading); the walls are kept by the robot's own square at each heading. A robot already
beyond a wall's line (in a goal's pocket, which the field's rectangle leaves out) is held
only from going further out: else every pair would touch the wall at once, and the window
would pin it there.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from pfnav import checks
from pfnav.errors import ScenarioError
from pfnav.planners import window_slots as slot
from pfnav.planners.engine import check_engine, compiled
from pfnav.planners.window_core import HARD, NONE, SOFT, rollout, safe_wheels
from pfnav.robot.settings import Safety

#: Wheel speeds tried, as fractions of the top speed (each wheel; 49 pairs).
LEVELS = (-1.0, -0.6, -0.25, 0.0, 0.25, 0.6, 1.0)
#: The room to the nearest robot (m) weighs in a choice up to this much.
ROOM_CAP = 0.5

__all__ = ["HARD", "LEVELS", "NONE", "ROOM_CAP", "SOFT", "Window", "rollout", "safe_wheels"]


class Window:
    """The dynamic window of one Navigator: its settings, checked and packed once, and
    the call a frame (compiled, or as Python with ``engine="reference"``).

    ``horizon`` (s) and ``steps`` the rollouts'; ``margin`` (m) added to the contact of
    two robots' discs; ``walls`` (s) how soon leaving the field is a contact.
    """

    def __init__(self, robot, field_size: Sequence[float], *,
                 horizon: float = Safety.rollout_s, steps: int = Safety.steps,
                 margin: float = Safety.margin, walls: float = Safety.walls_s,
                 engine: str = "auto"):
        self.horizon = checks.number(horizon, "safety_s", gt=0.0, le=10.0)
        count = checks.number(steps, "safety_steps", ge=1, le=1000)
        if count != int(count):
            raise ScenarioError(f"expected a whole number of steps (got {checks.show(steps)})",
                                key="safety_steps")
        self.steps = int(count)
        self.margin = checks.number(margin, "safety_margin", ge=0.0, le=1.0)
        self.walls = checks.number(walls, "safety_walls_s", ge=0.0, le=10.0)
        self.engine = "reference" if check_engine(engine) == "reference" else "kernel"
        contact = 2.0 * robot.reach + self.margin
        length, width = field_size
        settings = {
            "horizon": self.horizon, "steps": float(self.steps), "accel": robot.max_accel,
            "track": robot.track, "top": robot.max_speed, "contact": contact,
            "half": robot.half, "walls": self.walls,
            # The others' centres stay inside these bounds (they bounce off the walls).
            "x_lo": robot.half, "x_hi": length - robot.half, "y_lo": robot.half,
            "y_hi": width - robot.half, "length": length, "width": width,
            # An obstacle farther than this cannot come within contact inside the horizon.
            "reach": contact + 2.0 * robot.max_speed * self.horizon, "room_cap": ROOM_CAP}
        #: The settings in ``planners.window_slots``' order, the form the window reads.
        self.params = tuple(settings[name] for name in slot.PARAMS)
        self._params = np.array(self.params, dtype=np.float64)
        self._levels = np.array(LEVELS, dtype=np.float64)
        self._kernel: Callable | None = None  # the compiled safe_wheels, on first use

    def wheels(self, x: float, y: float, theta: float, left: float, right: float,
               want_left: float, want_right: float, dx: float, dy: float,
               centres, velocities, ball) -> tuple[float, float]:
        """The wanted wheels, or the window's safe pair where they would run into a robot
        or the walls (``safe_wheels``); (left, right) are the present ones; ``centres`` and
        ``velocities`` flat lists (or float64 arrays) of the other robots'."""
        kernel = self._kernel
        if kernel is None:
            if self.engine == "reference":  # the same function, as Python (plain floats)
                _, want_left, want_right = safe_wheels(
                    x, y, theta, left, right, want_left, want_right, dx, dy,
                    np.array(centres, dtype=np.float64).reshape(-1, 2),
                    np.array(velocities, dtype=np.float64).reshape(-1, 2), self.params,
                    ball, LEVELS)
                return want_left, want_right
            kernel = self._kernel = compiled("window").safe_wheels
        _, want_left, want_right = kernel(  # (float64 arrays are taken as they are)
            x, y, theta, left, right, want_left, want_right, dx, dy,
            np.asarray(centres, dtype=np.float64).reshape(-1, 2),
            np.asarray(velocities, dtype=np.float64).reshape(-1, 2), self._params,
            np.array(ball, dtype=np.float64), self._levels)
        return want_left, want_right
