"""Benchmarks, one module per family. ``quality``: every planning method on the same
seeded scenes, scored against the exact shortest collision-free path."""
