"""The dynamic window's ``params``: the names of its 16 slots, said once.

A Navigator packs its window's settings into one tuple when it is built, by these names
(``robot/safety.py``); the rollout (``planners/window_core.py``, run as Python and
compiled by ``compiled/window.py``) reads it by these slot names, as module-level
integers that numba takes as constants. Here, below both, so that the robot layer and the
compiled package share it (the compiled package imports nothing from ``robot``).
"""

from __future__ import annotations

#: The slots of ``params``, in order.
PARAMS = ("horizon", "steps", "accel", "track", "top", "contact", "half", "walls",
          "x_lo", "x_hi", "y_lo", "y_hi", "length", "width", "reach", "room_cap")
#: Each slot's index in ``params``: ``params[REACH]`` is ``params[PARAMS.index("reach")]``.
(HORIZON, STEPS, ACCEL, TRACK, TOP, CONTACT, HALF, WALLS, X_LO, X_HI, Y_LO, Y_HI, LENGTH,
 WIDTH, REACH, ROOM_CAP) = range(len(PARAMS))
