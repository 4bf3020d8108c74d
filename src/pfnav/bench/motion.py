"""The motion benchmark: the Navigator in closed loop among moving robots, to a rolling ball.

``pfnav bench motion``: N seeded scenes, each a random soccer scene whose five robots
move at up to 0.8 m/s (bouncing off the field's edges) and whose ball rolls at up to
1 m/s (slowing by 0.3 m/s²), and an approach direction drawn for it. Each scene is run
by these Navigators:

* ``paper``: the paper's field with the robots taken where they are now (no prediction),
  no approach direction: the paper as it stands;
* ``prediction``: the same with each robot taken at its closest approach (horizon 1 s);
* ``relative-velocity``: the robots where they are, each barrier felt earlier by the
  braking distance of the speed at which it comes closer (Ge & Cui 2002);
* ``dodge``: prediction, and out of the way, at full speed, of a robot that will come
  within contact in the next second;
* ``window``: the dodge, and every command checked over the next 0.6 s against the
  robots' and the walls' contact, a safe one of a grid of wheel speeds taken where it
  fails (a dynamic window, ``robot/safety.py``): the Navigator's default;
* ``univector``, ``ditch`` and ``stage``: the default, and the approach direction, by a
  univector field, by the paper's ditch and barrier, or staged behind the ball and
  along the line through it.

Per Navigator: the share of runs that reach the ball (Wilson 95 % interval), the scenes
with any collision, the time to the ball (median, p95, and its median ratio to the
straight distance over the top speed), the arrival heading error (median, p95; the
approach runs only), the same over the runs where the walls allow the asked approach (a
robot's square fits behind the ball where it ended, heading along it) and the µs a
``Navigator.step`` call. Scene i of seed S depends on (S, i) only; its ball starts
``START_GAP`` at least from the robot.
"""

from __future__ import annotations

import math
import statistics
import time
from collections import Counter

import numpy as np

from pfnav.bench.dispatch import run_chunks
from pfnav.bench.metrics import percentile, wilson
from pfnav.robot.navigator import BALL_RADIUS, Navigator
from pfnav.robot.settings import Escape, Prediction
from pfnav.robot.simulate import RunOutcome, simulate
from pfnav.robot.univector import feasible_approach
from pfnav.scenarios.random import random_soccer

#: The Navigators compared: name → (Navigator keywords, whether it is given the approach).
_FIELD_ALONE = {"escape": Escape(dodge=False), "safety": False}
NAVIGATORS: dict[str, tuple[dict, bool]] = {
    "paper": ({"prediction": Prediction(horizon=0.0), **_FIELD_ALONE}, False),
    "prediction": ({"prediction": Prediction(horizon=1.0), **_FIELD_ALONE}, False),
    "relative-velocity": ({"prediction": Prediction(horizon=0.0, relative_velocity=True),
                           **_FIELD_ALONE}, False),
    "dodge": ({"prediction": Prediction(horizon=1.0), "safety": False}, False),
    "window": ({"prediction": Prediction(horizon=1.0)}, False),
    "univector": ({"prediction": Prediction(horizon=1.0), "approach": "univector"}, True),
    "ditch": ({"prediction": Prediction(horizon=1.0), "approach": "ditch"}, True),
    "stage": ({"prediction": Prediction(horizon=1.0), "approach": "stage"}, True),
}
ROBOT_SPEED = 0.8  # m/s at most
BALL_SPEED = 1.0  # m/s at most
BALL_FRICTION = 0.3  # m/s²
SECONDS = 10.0
#: The ball starts at least this far from the robot's centre (m): a scene whose ball
#: touches the robot at once leaves nothing to drive (the scene is drawn again).
START_GAP = 0.15


def scene(i: int, seed: int):
    """Scene i of seed S: a random soccer scene, its robots' and ball's velocities and an
    approach direction, from ``SeedSequence([S, i])``; the ball ``START_GAP`` at least
    from the robot."""
    rng = np.random.default_rng(np.random.SeedSequence([seed, i]))
    s = random_soccer(rng, name=f"motion-{seed}-{i}")
    while math.dist(s.start[:2], s.goal) < START_GAP:
        s = random_soccer(rng, name=f"motion-{seed}-{i}")
    m = len(s.obstacles)
    speed = rng.uniform(0.0, ROBOT_SPEED, m)
    heading = rng.uniform(-math.pi, math.pi, m)
    velocities = tuple((float(v * math.cos(a)), float(v * math.sin(a)))
                       for v, a in zip(speed, heading))
    ball_speed, ball_heading = rng.uniform(0.0, BALL_SPEED), rng.uniform(-math.pi, math.pi)
    return s.replace(
        obstacle_velocities=velocities,
        goal_velocity=(float(ball_speed * math.cos(ball_heading)),
                       float(ball_speed * math.sin(ball_heading))),
        goal_deceleration=BALL_FRICTION,
        approach=float(rng.uniform(-math.pi, math.pi)))


class _Timed(Navigator):
    """A Navigator that adds up the time of its step calls."""

    calls = 0
    seconds = 0.0

    def step(self, *args, **kwargs):
        t = time.perf_counter()
        out = super().step(*args, **kwargs)
        self.seconds += time.perf_counter() - t
        self.calls += 1
        return out


def motion_row(task) -> dict:
    """One run: ``task`` = (scene index, seed, Navigator name, its settings, whether it is
    given the approach direction)."""
    i, seed, name, settings, with_approach = task
    base = scene(i, seed)
    straight = math.dist(base.start[:2], base.goal)
    s = base if with_approach else base.replace(approach=None)
    nav = _Timed(**settings)
    run = simulate(s, nav, seconds=SECONDS)
    allowed = None
    if s.approach is not None:  # could the walls let any robot meet the ball so?
        bx, by = run.balls[-1]
        robot = nav.robot
        allowed = feasible_approach(float(bx), float(by), s.approach,
                                    robot.half + BALL_RADIUS, 0.0, robot.half,
                                    *s.field_size) == s.approach
    return {
        "scene": s.name, "index": i, "navigator": name, "outcome": run.outcome.value,
        "reached": run.outcome is RunOutcome.REACHED,
        "collided": run.outcome is RunOutcome.COLLISION,
        "time_s": run.time, "straight_m": straight,
        "time_ratio": run.time / (straight / nav.robot.max_speed) if straight else None,
        "heading_error_deg": run.arrival_heading_error,
        "approach_allowed": allowed,
        "step_us": 1e6 * nav.seconds / max(1, nav.calls),
    }


def motion_chunk(tasks: list) -> list[dict]:
    """``motion_row`` over a chunk of tasks (what one worker does)."""
    return [motion_row(t) for t in tasks]


def run_motion(n: int, seed: int, names=None, progress=None, *, jobs: int = 1,
               scheduler=None, navigators: dict | None = None) -> list[dict]:
    """A row per (scene, Navigator), in that order; on a local pool of ``jobs`` processes
    or a Dask ``scheduler`` by chunks of 10 scenes. ``navigators`` replaces NAVIGATORS
    (name → (settings, with approach))."""
    table = NAVIGATORS if navigators is None else navigators
    names = list(names or table)
    tasks = [(i, seed, name, *table[name]) for i in range(n) for name in names]
    step = len(names) * 10
    return run_chunks(motion_chunk, tasks, chunk=step, jobs=jobs, scheduler=scheduler,
                      progress=(lambda k: progress(k // len(names))) if progress else None)


def summarise(rows: list[dict], names, *, n: int, seed: int) -> dict:
    """Per Navigator: success, collisions, times, heading errors, µs a call."""
    out = []
    for name in names:
        mine = [r for r in rows if r["navigator"] == name]
        reached = [r for r in mine if r["reached"]]
        k, m = len(reached), len(mine)
        low, high = wilson(k, m)
        errors = [r["heading_error_deg"] for r in reached if r["heading_error_deg"] is not None]
        allowed = [r["heading_error_deg"] for r in reached
                   if r["heading_error_deg"] is not None and r.get("approach_allowed")]
        out.append({
            "name": name, "runs": m, "reached": k,
            "success_rate": k / m if m else math.nan, "wilson_low": low, "wilson_high": high,
            "outcomes": dict(Counter(r["outcome"] for r in mine)),
            "collision_scenes": sum(r["collided"] for r in mine),
            "time_median_s": percentile([r["time_s"] for r in reached], 50),
            "time_p95_s": percentile([r["time_s"] for r in reached], 95),
            "time_ratio_median": percentile([r["time_ratio"] for r in reached], 50),
            "heading_error_median_deg": percentile(errors, 50),
            "heading_error_p95_deg": percentile(errors, 95),
            "approach_allowed_runs": len(allowed),
            "heading_error_allowed_median_deg": percentile(allowed, 50),
            "heading_error_allowed_p95_deg": percentile(allowed, 95),
            "step_us_median": (statistics.median(r["step_us"] for r in mine) if mine
                               else math.nan),
        })
    return {"benchmark": "motion", "n": n, "seed": seed, "navigators": out}


def render(summary: dict, console) -> None:
    """The summary's table, printed on ``console`` (a rich Console)."""
    from rich.table import Table

    def fmt(v, spec):
        return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) \
            else format(v, spec)

    t = Table(title=f"motion on {summary['n']} scenes (seed {summary['seed']}): five robots "
                    f"at up to {ROBOT_SPEED} m/s, a ball at up to {BALL_SPEED} m/s")
    for col in ("navigator", "reached [95% Wilson]", "collision scenes", "time median",
                "p95", "time / (distance / top speed)", "heading error median", "p95",
                "walls allow: runs", "median", "p95", "µs a step"):
        t.add_column(col, justify="left" if col == "navigator" else "right")
    for s in summary["navigators"]:
        t.add_row(s["name"],
                  f"{fmt(100 * s['success_rate'], '.1f')}% [{fmt(100 * s['wilson_low'], '.1f')}"
                  f", {fmt(100 * s['wilson_high'], '.1f')}]",
                  f"{s['collision_scenes']}/{s['runs']}", fmt(s["time_median_s"], ".2f") + " s",
                  fmt(s["time_p95_s"], ".2f") + " s", fmt(s["time_ratio_median"], ".2f"),
                  fmt(s["heading_error_median_deg"], ".1f") + "°",
                  fmt(s["heading_error_p95_deg"], ".1f") + "°", str(s["approach_allowed_runs"]),
                  fmt(s["heading_error_allowed_median_deg"], ".1f") + "°",
                  fmt(s["heading_error_allowed_p95_deg"], ".1f") + "°",
                  fmt(s["step_us_median"], ".1f"))
    console.print(t)
