"""The paper's field as the Navigator evaluates it once a frame: the other robots where
they will be, and the point a few steps of eq. (6) ahead of the pose.

* **Where the robots will be** (:meth:`Field.predicted`). Given their velocities, each
  obstacle is taken at its closest approach within the horizon T
  (``docs/references.md#moving-obstacles``): t* = clamp(−Δp·Δv / ‖Δv‖², 0, T),
  Δp = p_obs − q, Δv = v_obs − v_robot, and repelled from p_obs + v_obs t*; with ``relative_velocity``,
  each one's barrier is felt its braking distance ρm = v_RO² / 2a earlier while it
  comes closer (Ge & Cui 2002).
* **The field's direction at the pose** (:meth:`Field.direction`), F = −∇U with the paper's
  U = U_at + U_rep (eq. 2–5, the centre distance; the walls too when asked): the vector
  to the point ``lookahead`` / δ steps of eq. (6) reach, δ = ``lookahead_step``.
  Following the descent a few centimetres ahead, rather than the force at the pose
  alone, is what lets a robot that moves a centimetre and more a frame ride a d0
  boundary: the force there flips from side to side at each step of δ, the point a few
  steps ahead does not. The paper's ditch (``robot/approach.py``) is a term of the same
  loop.

The prediction and the loop are one function each (``planners/field_core.predict``,
``planners/compiled/lookahead.lookahead``), run as their Python under
``engine="reference"`` (and by :meth:`Field.predicted` always); compiled, the Navigator's
direction is one call of both (``compiled/lookahead.direction``), the same bits. A
:class:`Field` is made once by the Navigator and handed to its approach method, so that
each reads the field through these public methods; with no approach asked, the field is
the method itself.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from pfnav.fields.repulsive import MIN_DISTANCE
from pfnav.planners.engine import compiled
from pfnav.planners.field_core import predict

#: No margins and no centres (the compiled look-ahead's stand-in for an empty list).
_NONE = np.zeros(0)
_F64 = np.float64


class Field:
    """The Navigator's field: its gains and reach (the paper's Table I, ``barrier_n`` the
    Ge & Cui exponent, 0 for the paper's barrier), the walls, the prediction's horizon
    (s) and braking (m/s²), and the look-ahead's steps; ``engine`` "kernel" or
    "reference". Its settings are the Navigator's, checked there."""

    def __init__(self, *, xi: float, eta: float, d0: float, barrier_n: int, walls: bool,
                 field_size: Sequence[float], horizon: float, relative_velocity: bool,
                 brake: float, steps: int, step: float, engine: str):
        self.xi, self.eta, self.d0, self.n = xi, eta, d0, barrier_n
        self.walls = walls
        self.length, self.width = field_size
        self.horizon = horizon
        self.relative_velocity = relative_velocity
        self.brake = brake
        self.steps, self.step = steps, step
        self.reference = engine == "reference"
        self._kernel = None
        #: The last compiled call's obstacles and velocities (the lists, then the float64
        #: arrays made of them), for the window to reuse in the same step; or None.
        self.arrays: tuple | None = None
        #: The settings the compiled call reads, packed once in its order
        #: (``compiled/lookahead.FIELD``).
        self.params = np.array([xi, eta, d0, barrier_n, 1.0 if walls else 0.0, self.length,
                                self.width, steps, step, MIN_DISTANCE,
                                1.0 if relative_velocity else 0.0, brake, horizon],
                               dtype=_F64)

    def predicted(self, x: float, y: float, theta: float, flat, speeds, v: float):
        """The obstacles' centres as the field takes them (flat [x0, y0, ...]): each at
        its closest approach to the robot (at (x, y), heading θ, driving at ``v``) within
        the horizon, given velocities (``speeds``, flat, or None); the nearest one's
        distance; and, with ``relative_velocity``, each one's braking distance while it
        comes closer, else None (``planners/field_core.predict``, as Python)."""
        centres = list(flat)
        moving = speeds is not None
        margins = [0.0] * (len(flat) // 2) if moving and self.relative_velocity else None
        nearest = predict(x, y, theta, flat, speeds, moving, v, margins is not None,
                          self.brake, self.horizon, centres, margins)
        return centres, nearest, margins

    #: The field alone keeps nothing: it is the "none" approach method too
    #: (``approach.ApproachMethod``), with no object in between on the common path.
    lined_up = False

    def watch(self, x, y, theta, gx, gy, approach) -> None:
        """Nothing to keep."""

    def reset(self) -> None:
        """Nothing to forget."""

    def direction(self, x: float, y: float, theta: float, gx: float, gy: float, approach,
                  flat, speeds, v: float, ditch: tuple | None = None):
        """The vector to the point the look-ahead reaches from the pose toward (gx, gy),
        the obstacles predicted (:meth:`predicted`, ``v`` the robot's speed), and the
        nearest one's distance: the direction the field gives (fx, fy, nearest).
        ``approach`` is unread (the field alone); ``ditch`` the paper's approach terms,
        (ux, uy, bx, by, d0b, k), or None."""
        if not self.reference:  # the prediction and the look-ahead in one compiled call
            kernel = self._kernel
            if kernel is None:
                kernel = self._kernel = compiled("lookahead").direction
            cs = np.array(flat, dtype=_F64) if flat else _NONE
            vs = _NONE if not speeds else np.array(speeds, dtype=_F64)
            self.arrays = flat, speeds, cs, vs
            return kernel(x, y, theta, gx, gy, v, cs, vs, speeds is not None, self.params,
                          _NONE if ditch is None else np.array(ditch, dtype=_F64))
        centres, nearest, margins = self.predicted(x, y, theta, flat, speeds, v)
        kernel = self._kernel
        if kernel is None:
            kernel = self._kernel = compiled("lookahead").lookahead.py_func
        ms = () if margins is None else margins
        if ditch is None:
            px, py = kernel(x, y, gx, gy, centres, ms, margins is not None, self.xi, self.eta,
                            self.d0, self.n, self.walls, self.length, self.width, self.steps,
                            self.step, MIN_DISTANCE, False, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0)
        else:
            px, py = kernel(x, y, gx, gy, centres, ms, margins is not None, self.xi, self.eta,
                            self.d0, self.n, self.walls, self.length, self.width, self.steps,
                            self.step, MIN_DISTANCE, True, *ditch)
        return px - x, py - y, nearest
