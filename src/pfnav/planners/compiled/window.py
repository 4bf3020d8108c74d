"""The dynamic window compiled: ``planners/window_core.py``'s functions through numba.

One source, no twin: ``rollout`` and ``safe_wheels`` here are those very functions
compiled (their ``py_func`` is the Python that ``robot/safety.py`` runs under
``engine="reference"``), so that a Navigator among moving robots stays cheap enough for a
team at 60 Hz and both engines give the same bits. Inside the compiled code the source's
calls to ``fold``, ``rollout`` and ``rank`` reach their compiled forms (registered here,
before anything is compiled); from Python they stay plain Python.
"""

from __future__ import annotations

import numba
from numba.extending import register_jitable

from pfnav.planners import window_core as source

# The helpers as the compiled code calls them (the Python functions are left as they are).
# LLVM inlines the small ones; numba's own inlining of an overload warns on ``fold``.
for helper in (source.fold, source.rank, source.rollout):
    register_jitable(error_model="numpy")(helper)

#: ``window_core.rollout`` compiled.
rollout = numba.njit(cache=True, error_model="numpy")(source.rollout)
#: ``window_core.safe_wheels`` compiled: (changed, left, right); changed 0 where the
#: wanted wheels are safe.
safe_wheels = numba.njit(cache=True, error_model="numpy")(source.safe_wheels)
