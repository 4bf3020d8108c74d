"""The speed benchmark: the pure-Python loop, the NumPy reference and the compiled kernel,
measured side by side in one process (``pfnav bench speed``).

Rows:

* paper-1, paper-2, paper-3 and N seeded random soccer scenes: median time per plan and
  steps per second for (a) the pure-Python scalar loop (``bench/baseline.py``), (b) the
  NumPy reference (``plan(engine="reference")``), (c) the kernel through the public API
  (``plan(engine="kernel")``: packing, the compiled loop, the PlanResult) and (c') the
  compiled loop alone on a packed problem; the speed-ups are (a)/(c) and (b)/(c).
* paper-1, paper-2, paper-3 against a plain C loop of the same descent
  (``bench/creference.py``, compiled here with the system's compiler; the column is
  skipped where there is none): ``plan(scenario)`` and the C loop timed in interleaved
  rounds (each round a median over calls; the table gives the median over rounds, and
  the ratio's median), their step counts and end points printed side by side; the C loop
  again with each pose's heading (the chord and libm's atan2, as a C programmer would
  write it), for scale; and
  ``plan(name)`` beside ``plan(scenario)`` (a built-in is validated once).
* ``plan_many`` over K random soccer scenes (default 10,000): the whole call.
* per step with 10 and with 10,000 obstacles (points and turned squares at the same
  density, 2.5 per m² as five robots on the FIRA field, a clear lane for a 2,000-step
  run): the compiled loop on a packed problem, its grid built inside the timed call, and
  the same with the grid turned off, for scale.

Everything is compiled (warmed up) before it is timed; times are ``time.perf_counter``
medians over repeats. Targets are the issue's, printed beside the measurements.
"""

from __future__ import annotations

import math
import os
import platform
import statistics
import time
from collections.abc import Callable

import numba
import numpy as np

from pfnav.bench import creference
from pfnav.bench.baseline import descend_python
from pfnav.geometry import Obstacle
from pfnav.planners.api import plan, plan_many
from pfnav.planners.compiled.descent import run_problem
from pfnav.planners.compiled.layout import GRID_MIN_OBSTACLES
from pfnav.planners.compiled.problem import pack_scenario
from pfnav.progress import progress
from pfnav.scenarios.io import load_scenario
from pfnav.scenarios.model import Params, Scenario
from pfnav.scenarios.random import random_soccer_scenes
from pfnav.version import __version__

TARGETS = {
    "paper1_kernel_us": 100.0,
    "paper1_vs_c": 1.25,
    "paper1_by_name_vs_scenario": 1.2,
    "paper1_speedup_vs_python": 20.0,
    "batch_10000_s": 1.5,
    "obstacles_10000_vs_10_per_step": 3.0,
}
DENSITY = 2.5  # obstacles per m², five robots on a 1.5 m × 1.3 m field
RUN_STEPS = 2000


def _median_time(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def _repeats(seconds_each: float, budget: float, low: int, high: int) -> int:
    return int(min(high, max(low, budget / max(seconds_each, 1e-9))))


def machine() -> dict:
    """What the numbers were measured on: the processor, cores, load, versions."""
    model = platform.processor() or ""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {
        "cpu": model, "cores": os.cpu_count(), "numba_threads": numba.get_num_threads(),
        "load_average": list(os.getloadavg()) if hasattr(os, "getloadavg") else None,
        "python": platform.python_version(), "numba": numba.__version__,
        "numpy": np.__version__, "pfnav": __version__, "system": platform.platform(),
    }


def time_scenario(scenario, *, reference_repeat: int = 3, budget: float = 0.5) -> dict:
    """One scenario through the four implementations; times in seconds per plan."""
    result = plan(scenario, engine="kernel")  # also compiles
    steps = result.steps
    python_path, python_outcome, _, _ = descend_python(scenario)
    t_python = _median_time(lambda: descend_python(scenario), 3)
    t_reference = _median_time(lambda: plan(scenario, engine="reference"), reference_repeat)
    one = _median_time(lambda: plan(scenario, engine="kernel"), 5)
    t_kernel = _median_time(lambda: plan(scenario, engine="kernel"),
                            _repeats(one, budget, 20, 2000))
    problem = pack_scenario(scenario)
    t_loop = _median_time(lambda: run_problem(problem), _repeats(one, budget, 20, 2000))
    return {
        "scenario": scenario.name, "outcome": result.outcome.value, "steps": steps,
        "python_s": t_python, "reference_s": t_reference, "kernel_s": t_kernel,
        "kernel_loop_s": t_loop,
        "python_steps": len(python_path) - 1, "python_outcome": python_outcome,
    }


def _summary(rows: list[dict]) -> dict:
    steps = sum(r["steps"] for r in rows)
    out = {"scenarios": len(rows), "steps": steps}
    for key in ("python_s", "reference_s", "kernel_s", "kernel_loop_s"):
        out[key] = statistics.median(r[key] for r in rows)
        out[key.replace("_s", "_steps_per_s")] = steps / sum(r[key] for r in rows)
    out["speedup_vs_python"] = sum(r["python_s"] for r in rows) / sum(r["kernel_s"] for r in rows)
    out["speedup_vs_reference"] = (sum(r["reference_s"] for r in rows)
                                   / sum(r["kernel_s"] for r in rows))
    return out


def lane_world(obstacles: int, seed: int = 0, steps: int = RUN_STEPS):
    """A square field holding ``obstacles`` random points and turned 7.5 cm squares at
    DENSITY per m², none within 0.10 m (centre) of the straight line the robot runs along
    the middle, and a goal beyond the run's reach: ``steps`` steps, ending at the limit."""
    rng = np.random.default_rng(seed)
    side = max(2.0, math.sqrt(obstacles / DENSITY))
    mid = 0.5 * side
    centres: list[tuple[float, float]] = []
    while len(centres) < obstacles:
        x, y = rng.uniform(0.0, side, size=2)
        if abs(y - mid) >= 0.10 or not (mid - 0.9 <= x <= mid + 1.0):
            centres.append((float(x), float(y)))
    kinds = rng.integers(0, 2, size=obstacles)
    angles = rng.uniform(-math.pi, math.pi, size=obstacles)
    bodies = tuple(Obstacle(c, "square", 0.075, float(a)) if k else Obstacle(c, "point")
                   for c, k, a in zip(centres, kinds, angles))
    return Scenario(start=(mid - 0.8, mid, 0.0), goal=(mid + 0.9, mid), obstacles=bodies,
                    params=Params(), field_size=(side, side), max_steps=steps,
                    name=f"lane-{obstacles}")


def time_lane(obstacles: int, budget: float = 0.5) -> dict:
    """The compiled loop's time per step on a lane world, with and without the grid."""
    scenario = lane_world(obstacles)
    problem = pack_scenario(scenario)
    result = run_problem(problem)
    steps = len(result[0]) - 1
    one = _median_time(lambda: run_problem(problem), 3)
    t_grid = _median_time(lambda: run_problem(problem), _repeats(one, budget, 10, 500))
    plain = lambda: run_problem(problem, grid=False)  # noqa: E731
    one = _median_time(plain, 1)
    t_plain = _median_time(plain, _repeats(one, budget, 3, 500))
    t_plan = _median_time(lambda: plan(scenario, engine="kernel"), 5)
    return {
        "obstacles": obstacles, "steps": steps,
        "outcome": ("reached", "local_minimum", "collision", "step_limit")[result[1]],
        "uses_grid": obstacles > GRID_MIN_OBSTACLES,
        "kernel_per_step_s": t_grid / steps, "no_grid_per_step_s": t_plain / steps,
        "plan_call_s": t_plan,
    }


#: Interleaved rounds of the C comparison, and the calls each round's median is over.
C_ROUNDS, C_CALLS = 9, 200
#: How far the C loop's end point may lie from the kernel's (m): the same arithmetic
#: gives the same bits, but a compiler may differ in the last one.
C_END_TOLERANCE = 1e-9
#: How far the C loop's headings may lie from the kernel's (radians): libm's atan2 and
#: NumPy's (SIMD where the processor has it) differ in the last bit or two.
C_THETA_TOLERANCE = 1e-12


def against_c(names=("paper-1", "paper-2", "paper-3"), rounds: int = C_ROUNDS,
              calls: int = C_CALLS) -> dict:
    """``plan(scenario)`` against the plain C loop, and ``plan(name)`` against
    ``plan(scenario)``, in interleaved rounds; the C column is None where it could not
    be built or does not cover the scenario (``note`` says why)."""
    reference, how = creference.build()
    rows = []
    for name in names:
        scenario = load_scenario(name)
        result = plan(scenario)
        c_run = reference.run(scenario) if reference and creference.covers(scenario) else None
        per: dict[str, list] = {"plan_s": [], "by_name_s": [], "c_s": [], "c_heading_s": []}
        for _ in range(rounds):
            per["plan_s"].append(_median_time(lambda: plan(scenario), calls))  # noqa: B023
            per["by_name_s"].append(_median_time(lambda: plan(name), calls))  # noqa: B023
            if c_run is not None and reference is not None:
                per["c_s"].append(float(np.median(reference.run(scenario, calls).times)))
                per["c_heading_s"].append(float(np.median(
                    reference.run(scenario, calls, heading=True).times)))
        row = {"scenario": name, "steps": result.steps, "outcome": result.outcome.value,
               "final": [float(v) for v in result.path[-1, :2]], "rounds": rounds,
               "calls": calls, "plan_s": statistics.median(per["plan_s"]),
               "by_name_s": statistics.median(per["by_name_s"]),
               "by_name_vs_scenario": statistics.median(
                   b / a for a, b in zip(per["plan_s"], per["by_name_s"]))}
        if c_run is not None:
            theta = reference.run(scenario, heading=True).theta  # type: ignore[union-attr]
            row.update(
                c_s=statistics.median(per["c_s"]), c_steps=c_run.steps,
                c_heading_s=statistics.median(per["c_heading_s"]),
                c_theta_gap_rad=float(np.abs(theta - result.path[:, 2]).max()),
                plan_vs_c_heading=statistics.median(
                    a / c for a, c in zip(per["plan_s"], per["c_heading_s"])),
                c_outcome=c_run.outcome, c_final=list(c_run.final),
                c_end_gap_m=math.hypot(c_run.final[0] - row["final"][0],
                                       c_run.final[1] - row["final"][1]),
                plan_vs_c=statistics.median(a / c for a, c in zip(per["plan_s"], per["c_s"])))
            row["c_agrees"] = (c_run.steps == result.steps and c_run.outcome == row["outcome"]
                               and row["c_end_gap_m"] <= C_END_TOLERANCE
                               and row["c_theta_gap_rad"] <= C_THETA_TOLERANCE)
        rows.append(row)
    note = how if reference is not None else f"C column skipped: {how}"
    return {"compiler": how if reference is not None else None, "note": note, "rows": rows}


def units(n: int) -> int:
    """The steps ``run`` counts for its ``progress``: compiling, the three paper
    scenarios, the ``n`` random scenes, ``plan_many``, the two obstacle counts and the
    C comparison."""
    return 1 + 3 + n + 1 + 2 + 1


def run(n: int = 200, seed: int = 0, batch: int = 10_000,
        progress: Callable[[int], None] | None = None, c_rounds: int = C_ROUNDS,
        c_calls: int = C_CALLS) -> dict:
    """Every measurement of the module's docstring, as one JSON-ready mapping;
    ``progress(1)`` after each of its ``units(n)`` steps (outside the timed calls)."""
    say = progress or (lambda k: None)
    before = machine()
    plan_many(random_soccer_scenes(4, seed=seed + 999))  # compiling, excluded from the times
    say(1)
    paper = []
    for name in ("paper-1", "paper-2", "paper-3"):
        paper.append(time_scenario(load_scenario(name)))
        say(1)
    rows = []
    for s in random_soccer_scenes(n, seed=seed):
        rows.append(time_scenario(s, reference_repeat=1, budget=0.02))
        say(1)
    many = random_soccer_scenes(batch, seed=seed + 1)
    plan_many(many[: min(64, batch)])
    t_batch = _median_time(lambda: plan_many(many), 3)
    steps = sum(r.steps for r in plan_many(many))
    say(1)
    lanes = []
    for obstacles in (10, 10_000):
        lanes.append(time_lane(obstacles))
        say(1)
    versus_c = against_c(rounds=c_rounds, calls=c_calls)
    say(1)
    p1 = paper[0]
    after = machine()
    after["load_average_before"] = before["load_average"]
    out = {
        "machine": after,
        "seed": seed,
        "paper": paper,
        "random": _summary(rows) if rows else None,
        "batch": {"scenarios": batch, "seconds": t_batch, "plans_per_s": batch / t_batch,
                  "steps": steps, "steps_per_s": steps / t_batch},
        "obstacles": lanes,
        "versus_c": versus_c,
        "ratios": {
            "paper1_speedup_vs_python": p1["python_s"] / p1["kernel_s"],
            "paper1_speedup_vs_reference": p1["reference_s"] / p1["kernel_s"],
            "obstacles_10000_vs_10_per_step":
                lanes[1]["kernel_per_step_s"] / lanes[0]["kernel_per_step_s"],
            "paper1_vs_c": versus_c["rows"][0].get("plan_vs_c"),
            "paper1_by_name_vs_scenario": versus_c["rows"][0]["by_name_vs_scenario"],
        },
        "targets": TARGETS,
    }
    return out


def _us(seconds: float) -> str:
    if seconds < 1e-3:
        return f"{seconds * 1e6:.0f} µs"
    return f"{seconds * 1e3:.3g} ms" if seconds < 1.0 else f"{seconds:.3g} s"


def _rate(steps_per_s: float) -> str:
    """Steps per second in one unit for every cell (million steps a second)."""
    return f"{steps_per_s / 1e6:.3g} M/s"


def render(data: dict, console=None) -> None:
    """The tables, for a person."""
    from rich.console import Console
    from rich.table import Table

    if console is None:
        console = Console()
        if not console.is_terminal:  # a pipe or a file gets whole tables
            console = Console(width=200)
    m = data["machine"]
    console.print(f"[bold]pfnav bench speed[/bold] — {m['cpu']}, {m['cores']} cores "
                  f"(numba {m['numba']}, {m['numba_threads']} threads), Python {m['python']}")
    if m.get("load_average"):
        console.print("load average (1, 5, 15 min) before: "
                      + ", ".join(f"{v:.2f}" for v in m["load_average_before"])
                      + "; after: " + ", ".join(f"{v:.2f}" for v in m["load_average"])
                      + " (other work on the machine slows every column)")
    table = Table(title="Time per plan (median over repeats; over scenes for the random row)")
    for col in ("scenario", "steps", "pure Python", "NumPy ref.", "kernel plan()",
                "kernel loop", "× Python", "× ref."):
        table.add_column(col, justify="left" if col == "scenario" else "right")
    rates = Table(title="Steps per second")
    for col in ("scenario", "pure Python", "NumPy ref.", "kernel plan()", "kernel loop"):
        rates.add_column(col, justify="left" if col == "scenario" else "right")
    for r in data["paper"]:
        table.add_row(r["scenario"], f"{r['steps']:,}", _us(r["python_s"]),
                      _us(r["reference_s"]), _us(r["kernel_s"]), _us(r["kernel_loop_s"]),
                      f"{r['python_s'] / r['kernel_s']:.0f}×",
                      f"{r['reference_s'] / r['kernel_s']:.0f}×")
        rates.add_row(r["scenario"], *(_rate(r["steps"] / r[k]) for k in
                                       ("python_s", "reference_s", "kernel_s", "kernel_loop_s")))
    s = data["random"]
    if s:
        label = f"{s['scenarios']} random"
        table.add_row(label, f"{s['steps']:,} all", _us(s["python_s"]), _us(s["reference_s"]),
                      _us(s["kernel_s"]), _us(s["kernel_loop_s"]),
                      f"{s['speedup_vs_python']:.0f}×", f"{s['speedup_vs_reference']:.0f}×")
        rates.add_row(label, *(_rate(s[k]) for k in (
            "python_steps_per_s", "reference_steps_per_s", "kernel_steps_per_s",
            "kernel_loop_steps_per_s")))
    console.print(table)
    console.print(rates)
    if s:
        console.print(f"(random: seed {data['seed']}; speed-ups from the summed times of the "
                      "same scenes)")
    b = data["batch"]
    console.print(f"plan_many: {b['scenarios']:,} random soccer scenes in {b['seconds']:.2f} s "
                  f"({b['plans_per_s']:,.0f} plans/s, {_rate(b['steps_per_s'])} steps)")
    lanes = Table(title=f"Per step, a {RUN_STEPS:,}-step run, {DENSITY} obstacles/m²")
    for col in ("obstacles", "steps", "outcome", "kernel/step", "no grid/step",
                "plan() call"):
        lanes.add_column(col, justify="right")
    for r in data["obstacles"]:
        lanes.add_row(f"{r['obstacles']:,}", str(r["steps"]), r["outcome"],
                      f"{r['kernel_per_step_s'] * 1e9:,.0f} ns",
                      f"{r['no_grid_per_step_s'] * 1e9:,.0f} ns", _us(r["plan_call_s"]))
    console.print(lanes)
    versus_c = data.get("versus_c")  # (a record from before issue 31 has none)
    if versus_c:
        _render_c(versus_c, console)
    t, q = data["targets"], data["ratios"]
    p1 = data["paper"][0]
    checks = Table(title="Targets")
    for col in ("measure", "measured", "target", "met"):
        checks.add_column(col)
    for label, value, target, fmt, ok in (
        ("paper-1, kernel plan()", p1["kernel_s"] * 1e6, t["paper1_kernel_us"], "{:.0f} µs",
         p1["kernel_s"] * 1e6 <= t["paper1_kernel_us"]),
        ("paper-1, × vs pure Python", q["paper1_speedup_vs_python"],
         t["paper1_speedup_vs_python"], "{:.0f}×",
         q["paper1_speedup_vs_python"] >= t["paper1_speedup_vs_python"]),
        (f"plan_many, {b['scenarios']:,} scenes", b["seconds"], t["batch_10000_s"], "{:.2f} s",
         b["seconds"] <= t["batch_10000_s"]),
        ("per step, 10,000 vs 10 obstacles", q["obstacles_10000_vs_10_per_step"],
         t["obstacles_10000_vs_10_per_step"], "{:.2f}×",
         q["obstacles_10000_vs_10_per_step"] <= t["obstacles_10000_vs_10_per_step"]),
    ) + _c_targets(t, q):
        bound = "≤" if "vs pure" not in label else "≥"
        checks.add_row(label, fmt.format(value), f"{bound} {fmt.format(target)}",
                       "yes" if ok else "[red]no[/red]")
    console.print(checks)
    if b["scenarios"] != 10_000:
        console.print(f"(the plan_many target is for 10,000 scenes; this run used "
                      f"{b['scenarios']:,})")


def _render_c(versus_c: dict, console) -> None:
    """The C comparison's table, and how the C loop was built (or why not)."""
    from rich.table import Table

    rows = versus_c["rows"]
    with_c = versus_c["compiler"] is not None
    r0 = rows[0]
    table = Table(title=f"Against a plain C loop of the same descent (median of {r0['rounds']} "
                  f"interleaved rounds, each a median of {r0['calls']} calls)")
    cols = ["scenario", "steps", "plan(scenario)", "plan(name)", "name ÷ scenario"]
    if with_c:
        cols += ["C steps", "C loop", "plan ÷ C", "C + heading", "plan ÷ C + heading",
                 "end points apart"]
    for col in cols:
        table.add_column(col, justify="left" if col == "scenario" else "right")
    for r in rows:
        cells = [r["scenario"], f"{r['steps']:,}", _us(r["plan_s"]), _us(r["by_name_s"]),
                 f"{r['by_name_vs_scenario']:.2f}×"]
        if with_c and "c_s" in r:
            agree = "" if r["c_agrees"] else " [red](differs)[/red]"
            cells += [f"{r['c_steps']:,}{agree}", _us(r["c_s"]), f"{r['plan_vs_c']:.2f}×",
                      _us(r["c_heading_s"]), f"{r['plan_vs_c_heading']:.2f}×",
                      f"{r['c_end_gap_m']:.1e} m"]
        elif with_c:
            cells += ["—", "not covered", "—", "—", "—", "—"]
        table.add_row(*cells)
    console.print(table)
    if with_c:
        console.print(f"(the C loop: {versus_c['note']}; it computes the poses' x, y, the "
                      "stopping rule and the length, not the heading, the collision test or "
                      "the clearance that plan() also gives; C + heading adds each pose's "
                      "heading, the kernel's chord and libm's atan2, within "
                      f"{C_THETA_TOLERANCE:g} rad of plan()'s; the target is against the "
                      "C loop)")
    else:
        console.print(f"({versus_c['note']})")


def _c_targets(t: dict, q: dict) -> tuple:
    """The issue-31 rows of the targets table, where the record has them."""
    out: tuple = ()
    if q.get("paper1_vs_c") is not None and "paper1_vs_c" in t:
        out += (("paper-1, plan() ÷ the C loop", q["paper1_vs_c"], t["paper1_vs_c"],
                 "{:.2f}×", q["paper1_vs_c"] <= t["paper1_vs_c"]),)
    if q.get("paper1_by_name_vs_scenario") is not None and "paper1_by_name_vs_scenario" in t:
        out += (("paper-1, plan(name) ÷ plan(scenario)", q["paper1_by_name_vs_scenario"],
                 t["paper1_by_name_vs_scenario"], "{:.2f}×",
                 q["paper1_by_name_vs_scenario"] <= t["paper1_by_name_vs_scenario"]),)
    return out


def main(n: int, seed: int, batch: int, as_json: bool) -> dict:
    """Run the benchmark, a progress bar on standard error where it is a terminal; the
    JSON-ready results."""
    with progress(units(n), "bench speed") as bar:
        return run(n=n, seed=seed, batch=batch, progress=bar.advance)
