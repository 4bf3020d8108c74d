"""Drawing a simulated run: every trajectory coloured by time, and the run as a GIF.

``draw_run`` and ``plot_run`` draw what a ``pfnav.robot.Run`` recorded (the robot, the
other robots and the ball, tick by tick); ``animate_run`` writes it as a GIF that plays in
the run's own time (frames of whole hundredths of a second, as ``animate`` does).
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.patches import Circle, Polygon

from pfnav.errors import OutputError
from pfnav.files import atomic_path
from pfnav.geometry import square_corners
from pfnav.viz.animate import each_frame
from pfnav.viz.plots import BALL_RADIUS, COLORS, draw_field, new_axes

#: The GIF of a run is at most this many frames (a long run is sampled evenly).
MAX_RUN_FRAMES = 300


def _timed_line(ax, xy: np.ndarray, times: np.ndarray, cmap: str, lw: float, zorder: int):
    """A polyline whose segments take their colour from the time at their start."""
    if len(xy) < 2:
        return None
    segments = list(np.stack([xy[:-1], xy[1:]], axis=1))
    line = LineCollection(segments, cmap=cmap, lw=lw, zorder=zorder)
    line.set_array(times[:-1])
    line.set_clim(float(times[0]), float(max(times[-1], times[0] + 1e-9)))
    ax.add_collection(line)
    return line


def draw_run(scenario, run, ax=None) -> dict:
    """The field, then the robot's, the other robots' and the ball's tracks coloured by
    time (dark early, light late), and the robot's footprint at the end."""
    ax = ax if ax is not None else new_axes()
    drawn = draw_field(scenario, ax, influence=False)
    times = run.times
    drawn["robot_track"] = _timed_line(ax, run.poses[:, :2], times, "viridis", 2.0, 6)
    drawn["obstacle_tracks"] = [
        _timed_line(ax, run.obstacles[:, k, :], times, "magma", 1.2, 5)
        for k in range(run.obstacles.shape[1])]
    drawn["ball_track"] = _timed_line(ax, run.balls, times, "autumn", 1.2, 5)
    end = run.poses[-1]
    drawn["robot"] = ax.add_patch(Polygon(square_corners(end, 0.5 * scenario.robot_size),
                                          closed=True, facecolor="none",
                                          edgecolor=COLORS["robot"], lw=1.4, zorder=7))
    # The other robots and the ball where the run ended (draw_field drew them at the
    # start).
    drawn["obstacles_end"] = [ax.add_patch(Circle(c, 0.5 * scenario.robot_size, fill=False,
                                                  edgecolor=COLORS["obstacle"], lw=1.2,
                                                  zorder=6))
                              for c in run.obstacles[-1]]
    drawn["ball_end"] = ax.add_patch(Circle(run.balls[-1], BALL_RADIUS, fill=False,
                                            edgecolor=COLORS["ball"], lw=1.2, zorder=6))
    if drawn["robot_track"] is not None:
        bar = ax.figure.colorbar(drawn["robot_track"], ax=ax, shrink=0.8)
        bar.set_label("time (s)")
        drawn["colorbar"] = bar
    return drawn


def plot_run(scenario, run, ax=None, title: str | None = None):
    """A whole figure of a run (``draw_run``), titled with how it ended."""
    drawn = draw_run(scenario, run, ax)
    drawn["axes"].set_title(title or f"{run.scenario}: {run.outcome.value.replace('_', ' ')}"
                                     f" after {run.time:.2f} s")
    return drawn["axes"].figure


def run_frames(run) -> np.ndarray:
    """The ticks ``animate_run`` draws, a frame each: at most 50 a second (a GIF frame
    lasts 20 ms at least) and MAX_RUN_FRAMES."""
    n = len(run.times)
    count = min(n, MAX_RUN_FRAMES, int(run.time * 50) + 1)
    return np.unique(np.linspace(0, n - 1, max(2, count)).round().astype(int))


def animate_run(scenario, run, out, *, dpi: int = 80,
                progress: Callable[[int], None] | None = None):
    """Write the run as a GIF that plays in its own time; returns the path. ``progress(1)``
    after each frame drawn."""
    from matplotlib.animation import FuncAnimation, PillowWriter

    out = Path(out)
    if out.suffix.lower() != ".gif":
        raise OutputError(f"unknown file type '{out.suffix}'; allowed: .gif",
                          source=str(out), key="--gif")
    frames = run_frames(run)
    ax = new_axes(5.5, dpi=dpi)
    draw_field(scenario, ax, influence=False)
    robot = ax.add_patch(Polygon(square_corners(run.poses[0], 0.5 * scenario.robot_size),
                                 closed=True, facecolor=COLORS["robot"], alpha=0.8, zorder=6))
    others = [ax.add_patch(Circle(c, 0.5 * scenario.robot_size, facecolor=COLORS["obstacle"],
                                  zorder=5)) for c in run.obstacles[0]]
    ball = ax.add_patch(Circle(run.balls[0], BALL_RADIUS, facecolor=COLORS["ball"], zorder=7))
    (trail,) = ax.plot([], [], color=COLORS["path"], lw=1.2, zorder=4)
    ax.set_title(f"{run.scenario}: {run.outcome.value.replace('_', ' ')}")

    def update(k):
        i = frames[k]
        robot.set_xy(square_corners(run.poses[i], 0.5 * scenario.robot_size))
        for patch, c in zip(others, run.obstacles[i]):
            patch.set_center(c)
        ball.set_center(run.balls[i])
        trail.set_data(run.poses[: i + 1, 0], run.poses[: i + 1, 1])
        return [robot, ball, trail, *others]

    movie = FuncAnimation(ax.figure, update, frames=len(frames), blit=False)
    hundredths = max(2, round(100.0 * run.time / max(1, len(frames) - 1)))
    writer = PillowWriter(fps=100.0 / hundredths)  # type: ignore[arg-type]
    with atomic_path(out) as tmp:
        movie.save(tmp, writer=writer, dpi=dpi, progress_callback=each_frame(progress))
        if os.path.getsize(tmp) == 0:
            raise OutputError("the GIF came out empty", source=str(out))
    return out
