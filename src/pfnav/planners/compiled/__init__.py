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
* ``scratch``: reusable tracks and headings, on the Python side.

Importing any of them imports numba; nothing outside this package does, and the rest of
pfnav reaches it only through ``planners/engine.py``, on first use.
"""
