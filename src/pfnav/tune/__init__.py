"""Tuning the fields automatically: Optuna studies over a benchmark's parameters, scored
on seeded scenes (``score.py``), their Pareto front checked on scenes held out
(``study.py``); the spaces and objectives in ``space.py``."""
