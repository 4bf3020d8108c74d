"""Scoring a setting of the parameters on N seeded scenes, by chunks (``bench.dispatch``:
here, on local processes or on a Dask cluster); the same scenes, setting and seed give the
same score wherever they run."""

from __future__ import annotations

import math
import statistics

from pfnav.bench import match as match_bench
from pfnav.bench import motion as motion_bench
from pfnav.bench.dispatch import run_chunks
from pfnav.planners.api import plan, with_overrides
from pfnav.planners.result import Outcome
from pfnav.planners.shortest import scenario_reference
from pfnav.robot.settings import grouped
from pfnav.scenarios.random import random_soccer_scenes


def reference_chunk(scenes: list) -> list[tuple[bool, float]]:
    """Each scene's exact reference: (solvable, shortest length)."""
    out = []
    for s in scenes:
        ref = scenario_reference(s)
        out.append((bool(ref.solvable), float(ref.length) if ref.solvable else math.nan))
    return out


def quality_chunk(tasks: list) -> list[tuple[bool, bool, float, float]]:
    """(solvable, reached, length ratio, clearance) a scene; task = (scene, reference,
    params)."""
    out = []
    for scene, (solvable, shortest), params in tasks:
        r = plan(with_overrides(scene, params))
        reached = r.outcome is Outcome.REACHED
        ratio = r.length / shortest if reached and solvable and shortest > 0 else math.nan
        clearance = r.min_clearance if r.min_clearance is not None else math.nan
        out.append((solvable, reached, ratio, float(clearance)))
    return out


class QualityScorer:
    """The paper's method on ``n`` random soccer scenes of ``seed``; the references are
    computed once, on first use."""

    def __init__(self, n: int, seed: int, *, jobs: int = 1, scheduler=None):
        self.scenes = random_soccer_scenes(n, seed)
        self.jobs, self.scheduler = jobs, scheduler
        self._refs: list | None = None

    def refs(self) -> list:
        """The scenes' references."""
        if self._refs is None:
            self._refs = run_chunks(reference_chunk, self.scenes, chunk=50, jobs=self.jobs,
                                    scheduler=self.scheduler)
        return self._refs

    def __call__(self, params: dict) -> dict[str, float]:
        """The objectives for ``params``."""
        tasks = [(s, ref, params) for s, ref in zip(self.scenes, self.refs())]
        rows = run_chunks(quality_chunk, tasks, chunk=250, jobs=self.jobs,
                          scheduler=self.scheduler)
        solvable = [r for r in rows if r[0]]
        reached = [r for r in solvable if r[1]]
        ratios = [r[2] for r in reached if math.isfinite(r[2])]
        return {"success": len(reached) / len(solvable) if solvable else math.nan,
                "length_ratio": statistics.fmean(ratios) if ratios else math.nan,
                "clearance": statistics.fmean(r[3] for r in reached) if reached else math.nan,
                "scenes": len(rows), "solvable": len(solvable)}


class MotionScorer:
    """The Navigator with these settings on ``bench motion``'s scenes, no approach."""

    def __init__(self, n: int, seed: int, *, jobs: int = 1, scheduler=None):
        self.n, self.seed, self.jobs, self.scheduler = n, seed, jobs, scheduler

    def __call__(self, params: dict) -> dict[str, float]:
        """The objectives for ``params``."""
        rows = motion_bench.run_motion(self.n, self.seed, ["tuned"], jobs=self.jobs,
                                       scheduler=self.scheduler,
                                       navigators={"tuned": (grouped(params), False)})
        reached = [r["time_s"] for r in rows if r["reached"]]
        return {"success": len(reached) / len(rows),
                "time": statistics.median(reached) if reached else math.nan,
                "collisions": sum(r["collided"] for r in rows) / len(rows),
                "scenes": len(rows)}


class MatchScorer:
    """The ``pfnav`` strategy with these settings against ``chaser``, ``n`` matches of
    ``seconds``."""

    def __init__(self, n: int, seed: int, *, jobs: int = 1, scheduler=None,
                 seconds: float = 30.0):
        self.n, self.seed, self.jobs, self.scheduler = n, seed, jobs, scheduler
        self.seconds = seconds

    def __call__(self, params: dict) -> dict[str, float]:
        """The objectives for ``params``."""
        spec = "pfnav[" + ",".join(f"{k}={v!r}" for k, v in sorted(params.items())) + "]"
        rows = match_bench.run_matches(self.n, self.seed, self.seconds, spec, "chaser",
                                       jobs=self.jobs, scheduler=self.scheduler)
        return {"goal_difference": statistics.fmean(r["a_goals"] - r["b_goals"]
                                                    for r in rows),
                "touches": statistics.fmean(r["a_contacts_per_min"] for r in rows),
                "scenes": len(rows)}


SCORERS: dict[str, type] = {"quality": QualityScorer, "motion": MotionScorer,
                            "match": MatchScorer}
