"""The Navigator's benchmark: its cost a call, and the closed loop on random scenes.

``pfnav bench navigator``: ``Navigator.step`` timed call by call with five robots (given
as a list of pairs, as an (N, 2) array, and with their velocities), median and 95th
percentile; then ``simulate`` on N seeded random soccer scenes (static robots): how the
runs end and how long they take.
"""

from __future__ import annotations

import statistics
import time
from collections import Counter

import numpy as np

from pfnav.robot.navigator import Navigator
from pfnav.robot.simulate import RunOutcome, simulate
from pfnav.scenarios.random import random_soccer_scenes

#: The issue's target for a call with five robots (median).
TARGET_STEP_US = 20.0


def time_steps(calls: int = 5000, seed: int = 0) -> list[dict]:
    """``Navigator.step`` timed call by call, with five robots, three ways."""
    rng = np.random.default_rng(seed)
    robots = rng.uniform(0.1, 1.2, (5, 2))
    as_list = [(float(x), float(y)) for x, y in robots]
    poses = [(float(x), float(y), float(t)) for x, y, t in
             zip(rng.uniform(0.1, 1.4, calls), rng.uniform(0.1, 1.2, calls),
                 rng.uniform(-3.1, 3.1, calls))]
    velocities = [(0.3, -0.2)] * 5
    out = []
    for label, obstacles, speeds in (("5 robots, a list", as_list, None),
                                     ("5 robots, an (N, 2) array", robots, None),
                                     ("5 moving robots (prediction)", as_list, velocities)):
        nav = Navigator()
        times = []
        for pose in poses:
            t = time.perf_counter()
            nav.step(pose, (0.75, 0.65), obstacles, obstacle_velocities=speeds)
            times.append(time.perf_counter() - t)
        out.append({"case": label, "calls": calls,
                    "median_us": 1e6 * statistics.median(times),
                    "p95_us": 1e6 * float(np.percentile(times, 95))})
    return out


def run_scenes(n: int, seed: int) -> dict:
    """``simulate`` on ``n`` random soccer scenes: outcomes and times."""
    runs = [simulate(s) for s in random_soccer_scenes(n, seed=seed)]
    counts = Counter(r.outcome.value for r in runs)
    reached = [r.time for r in runs if r.outcome is RunOutcome.REACHED]
    return {
        "scenes": n, "seed": seed,
        "outcomes": {o.value: counts.get(o.value, 0) for o in RunOutcome},
        "time_to_ball_median_s": statistics.median(reached) if reached else None,
        "time_to_ball_p95_s": float(np.percentile(reached, 95)) if reached else None,
        "min_clearance_m": min((r.min_clearance for r in runs
                                if r.min_clearance is not None), default=None),
    }


def run(n: int = 200, seed: int = 3, calls: int = 5000) -> dict:
    """Every measurement, as one JSON-ready mapping."""
    return {"steps": time_steps(calls), "scenes": run_scenes(n, seed),
            "target_step_us": TARGET_STEP_US}


def render(data: dict, console) -> None:
    """The tables, for a person."""
    from rich.table import Table

    steps = Table(title="Navigator.step, a call at a time")
    for col in ("case", "calls", "median", "p95"):
        steps.add_column(col, justify="left" if col == "case" else "right")
    for row in data["steps"]:
        steps.add_row(row["case"], f"{row['calls']:,}", f"{row['median_us']:.1f} µs",
                      f"{row['p95_us']:.1f} µs")
    console.print(steps)
    s = data["scenes"]
    o = s["outcomes"]
    scenes = Table(title=f"simulate on {s['scenes']} random soccer scenes (seed {s['seed']}, "
                         "static robots, 60 Hz)")
    for col in ("reached", "collision", "local minimum", "timeout", "time to ball, median",
                "p95", "min clearance"):
        scenes.add_column(col, justify="right")

    def fmt(v, spec):
        return "-" if v is None else format(v, spec)

    scenes.add_row(str(o["reached"]), str(o["collision"]), str(o["local_minimum"]),
                   str(o["timeout"]), fmt(s["time_to_ball_median_s"], ".2f") + " s",
                   fmt(s["time_to_ball_p95_s"], ".2f") + " s",
                   fmt(s["min_clearance_m"] and 1000 * s["min_clearance_m"], ".1f") + " mm")
    console.print(scenes)
    best = min(r["median_us"] for r in data["steps"][:2])
    met = "met" if best <= data["target_step_us"] else "not met"
    console.print(f"target: median ≤ {data['target_step_us']:.0f} µs a call with 5 robots: "
                  f"{met} ({best:.1f} µs)")
