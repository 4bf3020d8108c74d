"""A match drawn from above: the field with its goals and goal areas, the six robots in
their teams' colours with a mark on the front face, the ball, the clock and the score."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

import numpy as np
from matplotlib.patches import Circle, Polygon

from pfnav.errors import OutputError
from pfnav.files import atomic_path
from pfnav.geometry import square_corners
from pfnav.soccer.field import (
    AREA_DEPTH,
    AREA_WIDTH,
    BALL_RADIUS,
    CENTRE,
    CENTRE_RADIUS,
    GOAL_DEPTH,
    LENGTH,
    WIDTH,
    outline,
)
from pfnav.viz.animate import each_frame, gif_writer
from pfnav.viz.plots import COLORS, new_axes

TEAM_COLORS = ("#1f5fd1", "#e8c21a")
#: Frames a second in a match GIF, and frames in one at most.
GIF_FPS = 10
MAX_MATCH_FRAMES = 1200


def draw_pitch(ax) -> None:
    """The walls, the centre line and circle, and the goal areas."""
    pts = np.array(outline() + [outline()[0]])
    ax.fill(pts[:, 0], pts[:, 1], color=COLORS["field"], zorder=0)
    ax.plot(pts[:, 0], pts[:, 1], color="black", lw=1.5, zorder=1)
    cx, cy = CENTRE
    ax.plot([cx, cx], [0.0, WIDTH], color=COLORS["line"], lw=0.8, zorder=1)
    ax.add_patch(Circle(CENTRE, CENTRE_RADIUS, fill=False, edgecolor=COLORS["line"], lw=0.8, zorder=1))
    for x0, x1 in ((0.0, AREA_DEPTH), (LENGTH, LENGTH - AREA_DEPTH)):
        lo, hi = cy - 0.5 * AREA_WIDTH, cy + 0.5 * AREA_WIDTH
        ax.plot([x0, x1, x1, x0], [lo, lo, hi, hi], color=COLORS["line"], lw=0.8, zorder=1)
    ax.set_xlim(-GOAL_DEPTH - 0.02, LENGTH + GOAL_DEPTH + 0.02)
    ax.set_ylim(-0.02, WIDTH + 0.02)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])


def match_frames(recording, *, fps: int = GIF_FPS) -> np.ndarray:
    """The ticks ``animate_match`` draws, a frame each."""
    n = len(recording.times)
    if n == 0:
        return np.zeros(0, dtype=int)
    count = int(min(n, MAX_MATCH_FRAMES, max(2, round(float(recording.times[-1]) * fps))))
    return np.unique(np.linspace(0, n - 1, count).round().astype(int))


def animate_match(recording, out, *, fps: int = GIF_FPS, size: float = 0.075,
                  dpi: int = 72, progress: Callable[[int], None] | None = None) -> Path:
    """Write a recorded match (``soccer.record.Recording``) as a GIF that plays in match
    time at ``fps`` frames a second (fewer for a long match: MAX_MATCH_FRAMES at most);
    ``progress(1)`` after each frame drawn."""
    from matplotlib.animation import FuncAnimation

    out = Path(out)
    if out.suffix.lower() != ".gif":
        raise OutputError(f"unknown file type '{out.suffix}'; allowed: .gif",
                          source=str(out), key="--gif")
    if len(recording.times) == 0:
        raise OutputError("the match has no ticks to draw", source=str(out))
    duration = float(recording.times[-1])
    frames = match_frames(recording, fps=fps)
    ax = new_axes(6.0, 5.6, dpi=dpi)
    draw_pitch(ax)
    half = 0.5 * size
    robots, faces = [], []
    for k in range(6):
        color = TEAM_COLORS[k // 3]
        robots.append(ax.add_patch(Polygon(square_corners(recording.poses[0, k], half),
                                           closed=True, facecolor=color, edgecolor="black",
                                           lw=0.8, zorder=5)))
        (face,) = ax.plot([], [], color="black", lw=2.0, zorder=6)
        faces.append(face)
    ball = ax.add_patch(Circle(recording.balls[0], BALL_RADIUS, facecolor=COLORS["ball"],
                               edgecolor="black", lw=0.5, zorder=7))
    text = ax.text(0.5, 1.01, "", transform=ax.transAxes, ha="center", va="bottom",
                   fontsize=10, family="monospace")
    blue, yellow = recording.teams

    def update(j):
        i = frames[j]
        for k in range(6):
            pose = recording.poses[i, k]
            corners = square_corners(pose, half)
            robots[k].set_xy(corners)
            faces[k].set_data(corners[[0, 3], 0], corners[[0, 3], 1])  # the front face
        ball.set_center(recording.balls[i])
        b, y = (int(v) for v in recording.scores[i])
        text.set_text(f"blue ({blue}) {b} : {y} ({yellow}) yellow   "
                      f"{recording.times[i]:5.1f} s")
        return [*robots, *faces, ball, text]

    movie = FuncAnimation(ax.figure, update, frames=len(frames), blit=False)
    hundredths = max(2, round(100.0 * duration / max(1, len(frames) - 1)))
    writer = gif_writer(100.0 / hundredths)
    with atomic_path(out) as tmp:
        movie.save(tmp, writer=writer, dpi=dpi, progress_callback=each_frame(progress))
        if os.path.getsize(tmp) == 0:
            raise OutputError("the GIF came out empty", source=str(out))
    return out
