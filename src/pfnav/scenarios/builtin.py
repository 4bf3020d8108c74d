"""The paper's Experiments I–III, with Table I (the schema's defaults).

The obstacles are the other five robots: 7.5 cm squares (the schema's default mapping
obstacle), with the paper's centre-to-centre distance.
"""

from __future__ import annotations

BUILTINS: dict[str, dict] = {
    "paper-1": {
        "name": "paper-1",
        "description": "Experiment I: a diagonal line of robots between robot and ball",
        "start": [1.1, 0.1, 100.0],
        "goal": [0.1, 1.2],
        "obstacles": [{"center": c} for c in
                      ([0.2, 0.2], [0.4, 0.4], [0.6, 0.6], [0.8, 0.8], [1.0, 1.0])],
    },
    "paper-2": {
        "name": "paper-2",
        "description": "Experiment II: several robots between, the ball hidden from the start",
        "start": [1.15, 0.25, 90.0],
        "goal": [0.15, 0.95],
        "obstacles": [{"center": c} for c in
                      ([0.95, 0.30], [1.00, 0.75], [0.75, 0.65], [0.40, 0.60], [0.40, 0.95])],
    },
    "paper-3": {
        "name": "paper-3",
        "description": "Experiment III: a barrier of robots before the ball (a local minimum)",
        "start": [0.85, 0.45, 90.0],
        "goal": [0.40, 0.80],
        "obstacles": [{"center": c} for c in
                      ([0.95, 0.75], [0.70, 0.70], [0.60, 0.60], [0.65, 0.50], [0.70, 0.35])],
    },
}
