"""Planning quality: every method on the same seeded random soccer scenes (or traps).

For each scene the exact reference is computed first (``planners.shortest``): whether a
collision-free path exists for the robot's enclosing disc, and the shortest one's length.
Scenes without one are counted apart, never as failures. Then each method plans the
scene and a row records its outcome, path length over the shortest, minimum clearance,
smoothness (total heading change per metre) and wall-clock time.

Scene ``i`` of seed ``S`` is ``random_soccer_scenes(n, S)[i]``, with its own ``seed`` key
(for the random methods) drawn from ``SeedSequence([S, i])``, so a row depends only on
(S, i, method): the same seed gives the same rows, in one process or several.
"""

from __future__ import annotations

import math
import time
from collections import Counter
from collections.abc import Callable, Sequence

import numpy as np

from pfnav.bench.dispatch import run_chunks
from pfnav.bench.metrics import mean, percentile, smoothness, wilson
from pfnav.errors import ScenarioError, suggest
from pfnav.planners.api import with_overrides
from pfnav.planners.registry import METHODS
from pfnav.planners.result import Outcome
from pfnav.planners.shortest import scenario_reference
from pfnav.scenarios.random import random_soccer_scenes
from pfnav.scenarios.traps import trap_scenes

#: The columns of a run, in the CSV's order.
COLUMNS = ("scene", "index", "method", "solvable", "outcome", "reached", "shortest_m",
           "length_m", "length_ratio", "min_clearance_m", "smoothness_rad_per_m",
           "steps", "time_s")


#: Scene families: the issue's random soccer scenes, and the structured traps.
FAMILIES = ("soccer", "barrier", "u", "gap-wall", "near-ball")


def scenes(n: int, seed: int, family: str = "soccer", overrides: dict | None = None):
    """The benchmark's scenes, each with its own seed for the random methods, and the
    keyword overrides (``barrier="goal-near-2"``, ``d0=0.2``) applied to each."""
    if family == "soccer":
        base = random_soccer_scenes(n, seed)
    elif family in FAMILIES:
        base = trap_scenes(family, n, seed)
    else:
        raise ScenarioError(f"unknown scene family '{family}'; {suggest(family, FAMILIES)}"
                            f"allowed: {', '.join(FAMILIES)}", key="--scenes")
    out = []
    for i, s in enumerate(base):
        if overrides:
            s = with_overrides(s, overrides)
        scene_seed = int(np.random.SeedSequence([seed, i]).generate_state(1)[0])
        out.append(s.replace(seed=scene_seed))
    return out


def run_scene(task) -> list[dict]:
    """Every method on one scene: ``task`` = (index, scenario, method names)."""
    index, scenario, methods = task
    ref = scenario_reference(scenario)
    rows = []
    for name in methods:
        t0 = time.perf_counter()
        result = METHODS[name].run(scenario.replace(method=name))
        elapsed = time.perf_counter() - t0
        reached = result.outcome is Outcome.REACHED
        ratio = result.length / ref.length if (reached and ref.solvable and ref.length > 0) else None
        rows.append({
            "scene": scenario.name,
            "index": index,
            "method": name,
            "solvable": ref.solvable,
            "outcome": result.outcome.value,
            "reached": reached,
            "shortest_m": ref.length if ref.solvable else None,
            "length_m": result.length,
            "length_ratio": ratio,
            "min_clearance_m": result.min_clearance,
            "smoothness_rad_per_m": smoothness(result.path),
            "steps": result.steps,
            "time_s": elapsed,
        })
    return rows


def check_methods(methods: Sequence[str]) -> list[str]:
    """The method names, checked; a ScenarioError names the unknown ones and the allowed."""
    methods = [m.strip() for m in methods if m.strip()]
    unknown = [m for m in methods if m not in METHODS]
    if unknown or not methods:
        what = f"unknown method(s) {', '.join(unknown)}" if unknown else "no method given"
        hint = suggest(unknown[0], METHODS) if unknown else ""
        raise ScenarioError(f"{what}; {hint}allowed: {', '.join(METHODS)}", key="--methods")
    return list(dict.fromkeys(methods))


def scene_chunk(tasks: list) -> list[dict]:
    """``run_scene`` over a chunk of scenes (what one worker does), rows in order."""
    return [row for task in tasks for row in run_scene(task)]


def run_quality(n: int, seed: int, methods: Sequence[str] | None = None, *, jobs: int = 1,
                overrides: dict | None = None,
                progress: Callable[[int], None] | None = None,
                family: str = "soccer", scheduler=None, chunk: int = 1) -> list[dict]:
    """All rows, scene by scene in order: here, on a local pool of ``jobs`` processes, or
    on a Dask ``scheduler``, ``chunk`` scenes a task. ``progress(k)`` after each task."""
    methods = check_methods(methods or list(METHODS))
    tasks = [(i, s, methods) for i, s in enumerate(scenes(n, seed, family, overrides))]
    return run_chunks(scene_chunk, tasks, chunk=chunk, jobs=jobs, scheduler=scheduler,
                      progress=progress)


def summarise(rows: list[dict], methods: Sequence[str], *, n: int, seed: int,
              family: str = "soccer") -> dict:
    """Per method: success over the solvable scenes with its Wilson interval, and more."""
    solvable_scenes = {r["index"] for r in rows if r["solvable"]}
    scenes_total = len({r["index"] for r in rows})
    out = []
    for name in methods:
        mine = [r for r in rows if r["method"] == name]
        solv = [r for r in mine if r["solvable"]]
        reached = [r for r in solv if r["reached"]]
        k, m = len(reached), len(solv)
        low, high = wilson(k, m)
        outcomes = Counter(r["outcome"] for r in solv)
        out.append({
            "name": name,
            "description": METHODS[name].description,
            "scenes": m,
            "reached": k,
            "success_rate": k / m if m else math.nan,
            "wilson_low": low,
            "wilson_high": high,
            "outcomes": {o.value: outcomes.get(o.value, 0) for o in Outcome},
            "unsolvable_reached": sum(r["reached"] for r in mine if not r["solvable"]),
            "length_ratio_mean": mean(r["length_ratio"] for r in reached),
            "length_ratio_p95": percentile([r["length_ratio"] for r in reached], 95),
            "min_clearance_m": min((r["min_clearance_m"] for r in reached
                                    if r["min_clearance_m"] is not None), default=math.nan),
            "median_clearance_m": percentile([r["min_clearance_m"] for r in reached], 50),
            "smoothness_rad_per_m": mean(r["smoothness_rad_per_m"] for r in reached),
            "time_median_s": percentile([r["time_s"] for r in mine], 50),
            "time_p95_s": percentile([r["time_s"] for r in mine], 95),
        })
    return {
        "benchmark": "quality",
        "n": n,
        "seed": seed,
        "family": family,
        "scenes": scenes_total,
        "solvable": len(solvable_scenes),
        "unsolvable": scenes_total - len(solvable_scenes),
        "robot_model": "enclosing disc, radius robot_size*sqrt(2)/2",
        "methods": out,
    }


#: The terminal table's columns.
HEADER = ("method", "success [95% Wilson]", "reached/minimum/collision/limit/no path",
          "length ratio mean", "p95", "min clearance mm", "turn rad/m", "median ms")


def _fmt(x, spec: str) -> str:
    return "-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else format(x, spec)


def cells(summary: dict) -> list[list[str]]:
    """The summary as the terminal table's cells, a row per method."""
    out = []
    for m in summary["methods"]:
        o = m["outcomes"]
        out.append([
            m["name"],
            f"{_fmt(100 * m['success_rate'], '.1f')}% [{_fmt(100 * m['wilson_low'], '.1f')}, "
            f"{_fmt(100 * m['wilson_high'], '.1f')}]",
            f"{o['reached']}/{o['local_minimum']}/{o['collision']}/{o['step_limit']}/{o['no_path']}",
            _fmt(m["length_ratio_mean"], ".3f"),
            _fmt(m["length_ratio_p95"], ".3f"),
            _fmt(1000 * m["min_clearance_m"], ".1f"),
            _fmt(m["smoothness_rad_per_m"], ".2f"),
            _fmt(1000 * m["time_median_s"], ".3g"),
        ])
    return out


def render(summary: dict, console) -> None:
    """The summary's table, printed on ``console`` (a rich Console)."""
    from rich.table import Table

    family = summary["family"]
    what = "random soccer scenes" if family == "soccer" else f"'{family}' traps"
    table = Table(title=f"quality on {summary['scenes']} {what} (seed {summary['seed']}); "
                        f"{summary['solvable']} with a collision-free path, "
                        f"{summary['unsolvable']} without")
    for h in HEADER:
        table.add_column(h, justify="left" if h == "method" else "right")
    for row in cells(summary):
        table.add_row(*row)
    console.print(table)
