"""The viewer's heavy work (a plan, a field, a closed-loop run) in worker processes, each
request within a time budget.

A plan's cost is not bounded by the scenario's keys alone (``subgoals`` with 50 robots on
a 1,000 m field took 15 s; a grid method on a large field, longer), and a thread cannot be
stopped. So the work runs in one of a few worker processes (``Pool``): past the budget the
worker is killed, replaced, and the request is a 422 saying so. A worker loads the
compiled kernels before it takes its first job, so that the budget counts only the work.
A request waits for a free worker at most ``wait_s``, then it is a 503.

The jobs (``plan_job``, ``field_job``, ``simulate_job``) take the request's mapping and
give the answer's; bad input raises ``BadInput`` (a 422 with its message).
"""

from __future__ import annotations

import math
import os
import queue
import signal
import socket
import subprocess
import sys
import threading
import time
from multiprocessing.connection import Connection
from typing import Any

import numpy as np

from pfnav.errors import PfnavError, cut
from pfnav.fields.grid import Grid
from pfnav.planners.api import plan
from pfnav.planners.registry import METHODS
from pfnav.report import finite
from pfnav.robot.simulate import simulate
from pfnav.scenarios.io import load_scenario

LIMITS: dict[str, Any] = {"obstacles": 50, "max_steps": 20_000, "grid_cells": 120 * 120,
                          "path_points": 2_000, "match_seconds": 600, "ticks_per_message": 240,
                          "yaml_bytes": 256 * 1024, "rate_hz": 240, "body_bytes": 1 << 20,
                          "record_bytes": 8 << 20,
                          "work_seconds": 5.0, "workers": 2, "matches": 4,
                          "idle_seconds": 300.0}


class BadInput(Exception):
    """A request the API refuses: a 422 with this message."""


class OverBudget(BadInput):
    """Work that ran past the time budget (its worker was stopped)."""


class Busy(Exception):
    """Every worker stayed busy for as long as a request waits: a 503."""


def check_counts(mapping: Any) -> None:
    """The counts checked on the raw mapping, before anything is built from it."""
    if isinstance(mapping, dict):
        obstacles = mapping.get("obstacles")
        if isinstance(obstacles, (list, tuple)) and len(obstacles) > LIMITS["obstacles"]:
            raise BadInput(f"obstacles: at most {LIMITS['obstacles']} here (got "
                           f"{len(obstacles)})")


def scenario_of(mapping: dict):
    """A checked scenario from a request's mapping, within the server's bounds."""
    check_counts(mapping)
    try:
        s = load_scenario(dict(mapping))
    except PfnavError as exc:
        raise BadInput(str(exc)) from None
    except (TypeError, ValueError, RecursionError) as exc:  # a mapping no file could hold
        raise BadInput(f"scenario: {type(exc).__name__}: {str(exc)[:200]}") from None
    if len(s.obstacles) > LIMITS["obstacles"]:
        raise BadInput(f"obstacles: at most {LIMITS['obstacles']} here (got "
                       f"{len(s.obstacles)})")
    if s.max_steps > LIMITS["max_steps"]:
        raise BadInput(f"max_steps: at most {LIMITS['max_steps']} here (got {s.max_steps})")
    return s


def plan_job(mapping: dict, method: str | None) -> dict:
    """``POST /api/plan``'s answer: the outcome, its numbers, the path (at most 2,000
    poses: every k-th, and the last)."""
    s = scenario_of(mapping)
    method = method or s.method
    if method not in METHODS:
        raise BadInput(f"method: unknown method '{cut(method)}'; allowed: "
                       f"{', '.join(METHODS)}")
    started = time.perf_counter()
    try:
        r = plan(s, method=method)
    except PfnavError as exc:
        raise BadInput(str(exc)) from None
    elapsed = time.perf_counter() - started
    path = r.path
    step = max(1, math.ceil(len(path) / LIMITS["path_points"]))
    keep = np.unique(np.r_[np.arange(0, len(path), step), len(path) - 1])
    return {"method": method, "outcome": r.outcome.value, "steps": r.steps,
            "length_m": r.length, "min_clearance_m": r.min_clearance,
            "minimum": None if r.minimum is None else [float(v) for v in r.minimum],
            "path": [finite([float(p[0]), float(p[1])]) for p in path[keep]],
            "elapsed_ms": 1e3 * elapsed}


def field_job(mapping: dict, nx: int, ny: int, forces: bool) -> dict:
    """``POST /api/field``'s answer: U on the grid, clipped, and the force directions if
    asked."""
    s = scenario_of(mapping)
    if nx * ny > LIMITS["grid_cells"]:
        raise BadInput(f"nx × ny: at most {LIMITS['grid_cells']} cells")
    length, width = s.field_size
    grid = Grid((np.arange(nx) + 0.5) * length / nx, (np.arange(ny) + 0.5) * width / ny)
    field = s.potential()
    corners = np.array([[0, 0], [length, 0], [0, width], [length, width]], dtype=float)
    ceiling = 1.25 * float(s.attraction().value(corners).max())
    with np.errstate(all="ignore"):
        u = np.minimum(np.nan_to_num(grid.values(field), nan=ceiling, posinf=ceiling),
                       ceiling)
        out: dict = {"x": grid.x.tolist(), "y": grid.y.tolist(), "ceiling": ceiling,
                     "u": [finite(row) for row in u.tolist()]}
        if forces:
            f = np.nan_to_num(grid.forces(field))
            norm = np.hypot(f[..., 0], f[..., 1])
            norm[norm == 0] = 1.0
            out["fx"] = (f[..., 0] / norm).round(4).tolist()
            out["fy"] = (f[..., 1] / norm).round(4).tolist()
    return out


def simulate_job(mapping: dict, seconds: float | None) -> dict:
    """``POST /api/simulate``'s answer: the closed loop, every tick (no wheels)."""
    s = scenario_of(mapping)
    if s.sim.rate_hz > LIMITS["rate_hz"]:
        raise BadInput(f"sim.rate_hz: at most {LIMITS['rate_hz']} here (got "
                       f"{s.sim.rate_hz:g})")
    try:
        run = simulate(s, seconds=min(seconds or s.sim.time_limit_s, 30.0))
    except PfnavError as exc:
        raise BadInput(str(exc)) from None
    out = run.to_dict()
    out["per_tick"] = [{k: v for k, v in tick.items() if k != "wheels"}
                       for tick in out["per_tick"]]
    return finite(out)


def _warm() -> None:
    """Each job once on a small scene: the compiled kernels loaded (or compiled, on a
    fresh install) before the first timed job."""
    scene = {"start": [0.2, 0.2, 0], "goal": [1.2, 1.0], "obstacles": [[0.7, 0.5]]}
    plan_job(scene, "paper")
    field_job(scene, 4, 4, True)
    simulate_job(scene, 0.1)


def _serve(conn) -> None:
    """A worker's loop: ``(job, args)`` in, ``("ok", answer)`` / ``("bad", message)`` /
    ``("error", what)`` out, until the pipe closes."""
    try:
        _warm()
    except Exception as exc:  # a broken install: said once, to the first request
        conn.send(("error", f"the worker could not start: {type(exc).__name__}: {exc}"))
        return
    conn.send(("ready", None))
    while True:
        try:
            job, args = conn.recv()
        except (EOFError, OSError):
            return
        try:
            out: tuple[str, Any] = ("ok", job(*args))
        except BadInput as exc:
            out = ("bad", str(exc))
        except Exception as exc:
            out = ("error", f"{type(exc).__name__}: {cut(str(exc), 200)}")
        conn.send(out)


def _child(fd: int) -> None:
    """A worker process's entry: serve the jobs on the socket ``fd``. Ctrl-C (sent to the
    terminal's whole process group) is the server's to act on: it stops the workers."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _serve(Connection(fd))


class _Worker:
    """One worker process (a fresh interpreter: ``python -c``, so that no main module of
    the server's is run again) and its end of a socket pair."""

    def __init__(self, start_s: float):
        ours, theirs = socket.socketpair()
        env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
        self.process = subprocess.Popen(
            [sys.executable, "-c", f"from pfnav.server.work import _child; "
             f"_child({theirs.fileno()})"], pass_fds=(theirs.fileno(),), env=env,
            stdin=subprocess.DEVNULL)
        theirs.close()
        self.conn = Connection(ours.detach())
        if not self.conn.poll(start_s):
            self.stop()
            raise RuntimeError(f"a worker did not start within {start_s:g} s")
        try:
            kind, what = self.conn.recv()
        except (EOFError, OSError):
            kind, what = "error", "a worker stopped as it started"
        if kind != "ready":
            self.stop()
            raise RuntimeError(what)

    def stop(self) -> None:
        """Kill the process (it may be mid-job) and wait for it."""
        self.process.kill()
        self.process.wait(timeout=10.0)
        self.conn.close()


class Pool:
    """At most ``size`` workers, started as needed; ``run`` gives a job's answer, or
    raises BadInput (its own, or OverBudget past ``budget_s``) or Busy."""

    def __init__(self, size: int = 2, budget_s: float = 5.0, wait_s: float = 30.0,
                 start_s: float = 300.0):
        self.size, self.budget_s, self.wait_s, self.start_s = size, budget_s, wait_s, start_s
        self._free: queue.Queue[_Worker] = queue.Queue()
        self._made = 0
        self._lock = threading.Lock()

    def _take(self) -> _Worker:
        try:
            return self._free.get_nowait()
        except queue.Empty:
            pass
        with self._lock:
            grow = self._made < self.size
            self._made += grow
        if grow:
            try:
                return _Worker(self.start_s)
            except BaseException:
                with self._lock:
                    self._made -= 1
                raise
        try:
            return self._free.get(timeout=self.wait_s)
        except queue.Empty:
            raise Busy(f"every worker stayed busy for {self.wait_s:g} s; try again") \
                from None

    def run(self, job, *args) -> Any:
        """``job(*args)`` in a worker, within the budget."""
        worker = self._take()
        healthy = False
        try:
            worker.conn.send((job, args))
            if not worker.conn.poll(self.budget_s):
                raise OverBudget(f"the work ran past this server's budget of "
                                 f"{self.budget_s:g} s a request and was stopped; fewer "
                                 "robots, a smaller field, a larger δ or fewer steps")
            kind, value = worker.conn.recv()
            healthy = True
        except (EOFError, OSError):  # the worker died (killed for memory, say)
            raise RuntimeError("a worker stopped mid-job") from None
        finally:
            if healthy:
                self._free.put(worker)
            else:
                worker.stop()
                with self._lock:
                    self._made -= 1
        if kind == "bad":
            raise BadInput(value)
        if kind != "ok":
            raise RuntimeError(value)
        return value

    def close(self) -> None:
        """Stop the idle workers."""
        while True:
            try:
                worker = self._free.get_nowait()
            except queue.Empty:
                return
            worker.stop()
            with self._lock:
                self._made -= 1
