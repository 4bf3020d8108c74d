"""Benchmarks, one module per family; each prints the table it measured."""
