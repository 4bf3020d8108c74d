"""Drawing a simulated run: every trajectory coloured by time, and the run as a GIF.

``draw_run`` and ``plot_run`` draw what a ``pfnav.robot.Run`` recorded (the robot, the
other robots and the ball, tick by tick); ``animate_run`` writes it as a GIF that plays in
the run's own time (frames of whole hundredths of a second, as ``animate`` does). Both
have a legend.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Polygon

from pfnav.errors import OutputError
from pfnav.files import atomic_path
from pfnav.geometry import square_corners
from pfnav.viz.animate import each_frame, gif_writer
from pfnav.viz.plots import BALL_RADIUS, COLORS, draw_field, new_axes

#: The GIF of a run is at most this many frames (a long run is sampled evenly).
MAX_RUN_FRAMES = 300


def _timed_line(ax, xy: np.ndarray, times: np.ndarray, cmap: str, lw: float, zorder: int,
                label: str | None = None):
    """A polyline whose segments take their colour from the time at their start."""
    if len(xy) < 2:
        return None
    segments = list(np.stack([xy[:-1], xy[1:]], axis=1))
    line = LineCollection(segments, cmap=cmap, lw=lw, zorder=zorder, label=label)
    line.set_array(times[:-1])
    line.set_clim(float(times[0]), float(max(times[-1], times[0] + 1e-9)))
    ax.add_collection(line)
    return line


def _moved(track: np.ndarray) -> bool:
    """Whether a (T, ..., 2) track goes anywhere (a still robot's or ball's does not)."""
    return len(track) > 1 and bool(np.any(track != track[:1]))


def _legend(ax) -> None:
    """The legend of a run's drawing, in the corner the house style uses; a track coloured
    by time is shown as a line of its colour map's middle."""
    handles, labels = ax.get_legend_handles_labels()
    shown = [Line2D([], [], color=h.get_cmap()(0.6), lw=float(np.ravel(h.get_linewidth())[0]))
             if isinstance(h, LineCollection) else h for h in handles]
    ax.legend(shown, labels, loc="upper right", fontsize=7, framealpha=0.8)


def _moved_patch(patch, shift, **style):
    """A copy of a field's obstacle patch (a polygon or a circle) moved by ``shift``."""
    if isinstance(patch, Polygon):
        return Polygon(patch.get_xy() + shift, closed=True, **style)
    return Circle(np.asarray(patch.get_center()) + shift, patch.get_radius(), **style)


def draw_run(scenario, run, ax=None) -> dict:
    """The field, then the robot's, the other robots' and the ball's tracks coloured by
    time (dark early, light late), the robot's footprint at the end, the other robots and
    the ball where the run ended (when they moved), and a legend."""
    ax = ax if ax is not None else new_axes()
    drawn = draw_field(scenario, ax, influence=False)
    times = run.times
    others_moved, ball_moved = _moved(run.obstacles), _moved(run.balls)
    when = " at the start" if others_moved else ""
    for k, patch in enumerate(drawn["obstacles"]):
        patch.set_label(f"other robots{when}" if k == 0 else None)
    drawn["ball"].set_label("ball at the start" if ball_moved else "ball")
    drawn["robot_track"] = _timed_line(ax, run.poses[:, :2], times, "viridis", 2.0, 6,
                                       label="robot's track")
    drawn["obstacle_tracks"] = [
        _timed_line(ax, run.obstacles[:, k, :], times, "magma", 1.2, 5,
                    label="other robots' tracks" if k == 0 and others_moved else None)
        for k in range(run.obstacles.shape[1])]
    drawn["ball_track"] = _timed_line(ax, run.balls, times, "autumn", 1.2, 5,
                                      label="ball's track" if ball_moved else None)
    end = run.poses[-1]
    drawn["robot"] = ax.add_patch(Polygon(square_corners(end, 0.5 * scenario.robot_size),
                                          closed=True, facecolor="none",
                                          edgecolor=COLORS["robot"], lw=1.4, zorder=7,
                                          label="robot at the end"))
    # The other robots and the ball where the run ended, where they moved (draw_field
    # drew them at the start).
    shifts = run.obstacles[-1] - run.obstacles[0]
    drawn["obstacles_end"] = [ax.add_patch(_moved_patch(
        patch, shift, fill=False, edgecolor=COLORS["obstacle"], lw=1.2, zorder=6,
        label=None if k else "other robots at the end"))
        for k, (patch, shift) in enumerate(zip(drawn["obstacles"], shifts))] \
        if others_moved else []
    drawn["ball_end"] = ax.add_patch(Circle(
        run.balls[-1], BALL_RADIUS, fill=False, edgecolor=COLORS["ball"], lw=1.2, zorder=6,
        label="ball at the end")) if ball_moved else None
    if drawn["robot_track"] is not None:
        bar = ax.figure.colorbar(drawn["robot_track"], ax=ax, shrink=0.8)
        bar.set_label("time (s)")
        drawn["colorbar"] = bar
    _legend(ax)
    return drawn


def _outcome(run) -> str:
    """How the run ended, as its titles say it."""
    return f"{run.outcome.value.replace('_', ' ')} after {run.time:.2f} s"


def plot_run(scenario, run, ax=None, title: str | None = None):
    """A whole figure of a run (``draw_run``), titled with how it ended."""
    drawn = draw_run(scenario, run, ax)
    drawn["axes"].set_title(title or f"{run.scenario}: {_outcome(run)}")
    return drawn["axes"].figure


def run_frames(run) -> np.ndarray:
    """The ticks ``animate_run`` draws, a frame each: at most 50 a second (a GIF frame
    lasts 20 ms at least) and MAX_RUN_FRAMES, both ends included."""
    n = len(run.times)
    count = min(n, MAX_RUN_FRAMES, int(run.time * 50) + 1)
    return np.unique(np.linspace(0, n - 1, max(2, count)).round().astype(int))


def run_movie(scenario, run, ax) -> tuple[np.ndarray, Callable[[int], list]]:
    """The GIF's drawing on ``ax``: the ticks its frames show (at most 50 a second and
    MAX_RUN_FRAMES, both ends included) and the function that draws frame k.

    Each robot and the ball are drawn once, where they are at that frame (the field's own
    patches moved, not copies over the start); a trail follows the robot; the title gives
    the time, and how the run ended only on the last frame.
    """
    frames = run_frames(run)
    drawn = draw_field(scenario, ax, influence=False)
    half = 0.5 * scenario.robot_size
    robot = ax.add_patch(Polygon(square_corners(run.poses[0], half), closed=True,
                                 facecolor=COLORS["robot"], alpha=0.8, zorder=6,
                                 label="robot"))
    others = drawn["obstacles"]
    ball = drawn["ball"]
    ball.set_label("ball")
    for k, patch in enumerate(others):
        patch.set_label("other robots" if k == 0 else None)
    # Each body's outline where it started, moved by its centre's displacement.
    outlines = [patch.get_xy().copy() if isinstance(patch, Polygon) else None
                for patch in others]
    start = run.obstacles[0]
    (trail,) = ax.plot([], [], color=COLORS["path"], lw=1.2, zorder=4, label="robot's track")
    title = ax.set_title("")
    _legend(ax)
    last = len(frames) - 1

    def update(k: int) -> list:
        i = frames[k]
        robot.set_xy(square_corners(run.poses[i], half))
        for patch, outline, c, c0 in zip(others, outlines, run.obstacles[i], start):
            if outline is None:
                patch.set_center(c)
            else:
                patch.set_xy(outline + (c - c0))
        ball.set_center(run.balls[i])
        trail.set_data(run.poses[: i + 1, 0], run.poses[: i + 1, 1])
        title.set_text(f"{run.scenario}: {_outcome(run)}" if k == last
                       else f"{run.scenario}: t = {run.times[i]:.2f} s")
        return [robot, ball, trail, title, *others]

    return frames, update


def animate_run(scenario, run, out, *, dpi: int = 80,
                progress: Callable[[int], None] | None = None):
    """Write the run as a GIF that plays in its own time (``run_movie``); returns the
    path; ``progress(1)`` after each frame drawn. A file that cannot be written is an
    OSError naming ``out``."""
    from matplotlib.animation import FuncAnimation

    out = Path(out)
    if out.suffix.lower() != ".gif":
        raise OutputError(f"unknown file type '{out.suffix}'; allowed: .gif",
                          source=str(out), key="--gif")
    try:
        # The animation is made once its file is: one made and never saved warns.
        with atomic_path(out) as tmp:
            ax = new_axes(5.5, dpi=dpi)
            frames, update = run_movie(scenario, run, ax)
            movie = FuncAnimation(ax.figure, update, frames=len(frames), blit=False)
            hundredths = max(2, round(100.0 * run.time / max(1, len(frames) - 1)))
            writer = gif_writer(100.0 / hundredths)
            movie.save(tmp, writer=writer, dpi=dpi, progress_callback=each_frame(progress))
            if os.path.getsize(tmp) == 0:
                raise OutputError("the GIF came out empty", source=str(out))
    except OSError as exc:  # the temporary file's name is no use to the reader
        raise OSError(exc.errno, exc.strerror, str(out)) from None
    return out
