"""Benchmarks, one module per family; each prints the table it measured.

``speed``: the pure-Python loop, the NumPy reference and the compiled kernel side by side.
``quality``: every planning method on the same seeded scenes, scored against the exact
shortest collision-free path.
"""
