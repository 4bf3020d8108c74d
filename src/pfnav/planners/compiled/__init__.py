"""The compiled twins (numba, ``cache=True``), each module beside the reference it equals.

* ``layout``: the flat arrays' codes, named slots and obstacle rows;
* ``problem``: a scenario or a field packed into those arrays;
* ``step``: the step API's twins (``planners/step.py``);
* ``fields``, ``geometry``: the terms' gradients and the footprint's geometry
  (``fields/``, ``geometry.py``);
* ``neighbours``, ``clearance``: the neighbour lists and the path's clearance;
* ``descent``: the descent (``planners/descent.py``); ``batch``: many at once;
* ``gridfield``: the grid-field descent (``planners/navfn.py``);
* ``visibility``: the visibility graph's segment tests (``planners/shortest.py``);
* ``window``: the Navigator's dynamic window, ``planners/window_core.py`` compiled (one
  source, no twin: the reference engine runs its ``py_func``);
* ``lookahead``: the Navigator's look-ahead along the field (``robot/navigator.py``), and
  the prediction (``planners/field_core.py``) and it in one call;
* ``scratch``: reusable tracks and headings, on the Python side.

Importing any of them imports numba; nothing outside this package does, and the rest of
pfnav reaches it only through ``planners/engine.py``, on first use.

numba compiles a function on its first call and keeps the machine code in its cache
(``__pycache__`` beside the module, or ``NUMBA_CACHE_DIR``), so only the first run after
an install compiles (about 10 s). When it does, the ``pfnav.kernel`` logger says so once,
at INFO level (:data:`NOTICE`): silent for a library's caller unless logging is set up,
and the ``pfnav`` command prints it on standard error. A function loaded from the cache
says nothing. numba keys a function's cache on its own file only, not on the files of
the functions it inlines: after editing a source that another module compiles into its
kernels (``planners/step.py``'s ``step``, ``navfn.grid_gradient``,
``fields.repulsive.barrier_slope``, ``planners/field_core.py``'s prediction and hypot
(in ``lookahead.direction``), one ``compiled/`` module used by another), delete the
``*.nbi`` index files (or set ``NUMBA_CACHE_DIR`` afresh) so that every kernel compiles
again; an install writes every file anew, which does the same.
"""

from __future__ import annotations

import logging

from numba.core import event

#: What the ``pfnav.kernel`` logger says before the first compilation in this process.
NOTICE = "compiling the kernel, once, about 10 s"
LOG = logging.getLogger("pfnav.kernel")


class CompileNotice(event.Listener):
    """numba's compile events: the first compilation of one of pfnav's functions (not a
    load from the cache, which sends no event) logs :data:`NOTICE`, once. ``package``:
    whose functions count (by their module's name)."""

    def __init__(self, package: str = "pfnav.") -> None:
        self.package = package
        self.said = False

    def on_start(self, ev) -> None:
        """A compilation starts: say so, the first time it is pfnav's."""
        if self.said:
            return
        dispatcher = (ev.data or {}).get("dispatcher")
        module = getattr(getattr(dispatcher, "py_func", None), "__module__", "") or ""
        if module.startswith(self.package):
            self.said = True
            LOG.info(NOTICE)

    def on_end(self, ev) -> None:
        """A compilation ends: nothing to do."""


#: The one listener, registered as this package is imported (before any compilation).
LISTENER = CompileNotice()
event.register("numba:compile", LISTENER)
