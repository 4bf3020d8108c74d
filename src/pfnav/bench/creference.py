"""A plain C loop of the paper's descent, the speed benchmark's yardstick for the kernel.

The C text is a constant of this module (nothing in it comes from a request or a file);
:func:`build` compiles it at bench time with the system's compiler (``cc`` or ``gcc``,
``-O3``, no fast-math and no fused multiply-adds, so that the arithmetic is IEEE's, as
the kernel's is) into a temporary folder and loads it with ctypes. Where no compiler is
found, or it fails, :func:`build` says why and the benchmark skips the column.

What the loop does, step for step as the kernel does it (``planners/compiled/descent.py``,
the same operations in the same order, so the same bits): the stuck window, the goal
test, the step limit, F = −∇U of the attractive term (eq. 2) and the centre-distance
repulsive term (eq. 3–4, each obstacle within d0, its distance floored at MIN_DISTANCE,
summed in index order), q += δ F/‖F‖ (eq. 6; no direction is a local minimum), the poses
(x, y) into a track and the path's length. What it leaves out, which ``plan()`` does:
the collision test, the heading (the chord and θ = atan2 of it), the clearance, packing
the scenario and building the PlanResult. So it is a bound the kernel can near, not the
same work. It covers the scenarios of :func:`covers`: the paper's method and barrier at
the centre distance, without walls (the paper's three scenes).

Timing is in C (``clock_gettime``, the clock ``time.perf_counter`` reads), one sample
per run, so that ctypes' own cost of a call (about 7 µs here) is not counted.
"""

from __future__ import annotations

import ctypes
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pfnav.fields.repulsive import MIN_DISTANCE
from pfnav.planners.step import DEFAULT_DETECTOR, HEADING_CHORD

#: How long the compiler may take (seconds).
COMPILE_TIMEOUT_S = 60.0
#: The compiler's flags: optimised, IEEE arithmetic (no contraction into fused
#: multiply-adds, which would change the last bits), a shared object.
CFLAGS = ("-O3", "-ffp-contract=off", "-fno-fast-math", "-shared", "-fPIC")
#: Outcome codes the C loop returns, as the kernel's (``compiled/layout.py``).
C_OUTCOMES = {0: "reached", 1: "local_minimum", 3: "step_limit", 4: "overflow"}

C_SOURCE = r"""
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <time.h>

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The paper's descent, `repeats` times, each run's seconds into times[]. With
   `heading`, each pose's heading too, as the kernel's: the chord back to the latest pose
   at least `chord` (HEADING_CHORD·δ) away, kept while shorter than δ/2, θ = atan2 of it
   (the start's θ before the first chord), into ts[].
   Returns the outcome code; counts[0] = steps; out = final x, final y, length. */
long pf_descend(const double *cx, const double *cy, long n, double xi, double eta,
                double d0, double min_distance, double goal_x, double goal_y,
                double start_x, double start_y, double start_theta, double delta,
                double tol, long max_steps, long window, double ratio, long heading,
                double chord, double *xs, double *ys, double *ts, long capacity,
                long repeats, double *times, long *counts, double *out)
{
    long outcome = 3, i = 0;
    double x = start_x, y = start_y, length = 0.0;
    const double reach2 = d0 * d0 * (1.0 + 1e-12);
    const double tol2 = tol * tol;
    const double below = ratio * (double)window * delta;
    const double stuck2 = below * below;
    const double chord2 = chord * chord;
    const double half_delta2 = (0.5 * delta) * (0.5 * delta);
    for (long rep = 0; rep < repeats; rep++) {
        double t0 = now();
        outcome = 3; i = 0; x = start_x; y = start_y; length = 0.0;
        xs[0] = x; ys[0] = y;
        long tail = 0;
        double cdx = 0.0, cdy = 0.0;
        int chorded = 0;
        if (heading) ts[0] = start_theta;
        for (;;) {
            if (i >= window && i > 0) {
                double dx = xs[i] - xs[i - window], dy = ys[i] - ys[i - window];
                if (dx * dx + dy * dy < stuck2) { outcome = 1; break; }
            }
            double ex = x - goal_x, ey = y - goal_y;
            if (ex * ex + ey * ey <= tol2) { outcome = 0; break; }
            if (i == max_steps) break;
            double gx = -0.0, gy = -0.0;
            gx += xi * (x - goal_x);
            gy += xi * (y - goal_y);
            double sx = -0.0, sy = -0.0;
            int near = 0;
            for (long j = 0; j < n; j++) {
                double vx = x - cx[j], vy = y - cy[j];
                double r2 = vx * vx + vy * vy;
                if (r2 > reach2) continue;
                double r = sqrt(r2);
                double ux = 0.0, uy = 0.0;
                if (r > 0.0) { ux = vx / r; uy = vy / r; }
                double d = r < min_distance ? min_distance : r;
                double slope = d <= d0 ? -eta * (1.0 / d - 1.0 / d0) / (d * d) : 0.0;
                sx += slope * ux;
                sy += slope * uy;
                near = 1;
            }
            if (near) { gx += sx; gy += sy; }
            double fx = -gx, fy = -gy;
            double norm = sqrt(fx * fx + fy * fy);
            if (!(norm > 0.0 && isfinite(norm))) { outcome = 1; break; }
            double nx = x + delta * fx / norm, ny = y + delta * fy / norm;
            if (i + 1 == capacity) { outcome = 4; break; }
            i++;
            xs[i] = nx; ys[i] = ny;
            length += sqrt((nx - x) * (nx - x) + (ny - y) * (ny - y));
            x = nx; y = ny;
            if (heading) {
                while (tail + 1 < i && (x - xs[tail + 1]) * (x - xs[tail + 1])
                       + (y - ys[tail + 1]) * (y - ys[tail + 1]) >= chord2)
                    tail++;
                double dx = x - xs[tail], dy = y - ys[tail];
                if (dx * dx + dy * dy >= half_delta2) { cdx = dx; cdy = dy; chorded = 1; }
                ts[i] = chorded ? atan2(cdy, cdx) : start_theta;
            }
        }
        times[rep] = now() - t0;
    }
    counts[0] = i;
    out[0] = x; out[1] = y; out[2] = length;
    return outcome;
}
"""


def compiler() -> str | None:
    """The system's C compiler (``cc``, else ``gcc``), or None."""
    return shutil.which("cc") or shutil.which("gcc")


def covers(scenario) -> bool:
    """Whether the C loop runs this scenario's descent: the paper's method and barrier,
    the centre distance, no walls."""
    return (scenario.method == "paper" and scenario.barrier == "paper"
            and scenario.distance == "center" and scenario.walls is None)


@dataclass(frozen=True)
class CRun:
    """One scenario's C descent: its outcome, steps, end point, length, the seconds of
    each timed run, and the headings (radians, each pose's; None unless asked)."""

    outcome: str
    steps: int
    final: tuple[float, float]
    length: float
    times: np.ndarray
    theta: np.ndarray | None = None


_D, _L, _P = ctypes.c_double, ctypes.c_long, ctypes.c_void_p


class CReference:
    """The compiled C loop, loaded; :meth:`run` runs a scenario's descent."""

    def __init__(self, library: ctypes.CDLL, compiler_path: str):
        self.compiler = compiler_path
        self._fn = library.pf_descend
        self._fn.argtypes = [_P, _P, _L, _D, _D, _D, _D, _D, _D, _D, _D, _D, _D, _D, _L, _L,
                             _D, _L, _D, _P, _P, _P, _L, _L, _P, _P, _P]
        self._fn.restype = _L

    def run(self, scenario, repeats: int = 1, heading: bool = False) -> CRun:
        """The scenario's descent ``repeats`` times (``covers(scenario)`` must hold); with
        ``heading``, each pose's θ too (libm's atan2: within an ulp of NumPy's)."""
        if not covers(scenario):
            raise ValueError(f"the C loop does not cover {scenario.name}")
        cx = np.array([o.center[0] for o in scenario.obstacles], dtype=float)
        cy = np.array([o.center[1] for o in scenario.obstacles], dtype=float)
        capacity = scenario.max_steps + 1
        xs, ys, ts = np.empty(capacity), np.empty(capacity), np.empty(capacity)
        times = np.empty(max(1, repeats))
        counts = np.zeros(1, dtype=np.int64)
        out = np.empty(3)
        p, d = scenario.params, DEFAULT_DETECTOR
        code = self._fn(cx.ctypes.data, cy.ctypes.data, len(cx), p.xi, p.eta, p.d0,
                        MIN_DISTANCE, scenario.goal[0], scenario.goal[1], scenario.start[0],
                        scenario.start[1], scenario.start[2], p.delta, scenario.tolerance,
                        scenario.max_steps, d.window, d.ratio, int(heading),
                        HEADING_CHORD * p.delta, xs.ctypes.data, ys.ctypes.data,
                        ts.ctypes.data, capacity, len(times), times.ctypes.data,
                        counts.ctypes.data, out.ctypes.data)
        steps = int(counts[0])
        return CRun(C_OUTCOMES.get(int(code), str(code)), steps,
                    (float(out[0]), float(out[1])), float(out[2]), times,
                    ts[: steps + 1].copy() if heading else None)


def build() -> tuple[CReference | None, str]:
    """The C loop compiled and loaded, and the command that built it; or None and why
    not (no compiler, or it failed)."""
    cc = compiler()
    if cc is None:
        return None, "no C compiler (cc or gcc) on the PATH"
    folder = Path(tempfile.mkdtemp(prefix="pfnav-cref-"))
    source, library = folder / "descent.c", folder / "descent.so"
    source.write_text(C_SOURCE, encoding="utf-8")
    command = [cc, *CFLAGS, "-o", str(library), str(source), "-lm"]
    try:
        done = subprocess.run(command, capture_output=True, text=True,  # noqa: S603
                              timeout=COMPILE_TIMEOUT_S, check=False)
        if done.returncode != 0:
            lines = (done.stderr or done.stdout).strip().splitlines()
            return None, f"{Path(cc).name} failed: {lines[0] if lines else done.returncode}"
        return CReference(ctypes.CDLL(str(library)), cc), \
            " ".join([Path(cc).name, *CFLAGS])
    except (OSError, subprocess.TimeoutExpired) as exc:
        return None, f"{Path(cc).name} could not build it: {exc}"
    finally:
        shutil.rmtree(folder, ignore_errors=True)  # the loaded library stays mapped
