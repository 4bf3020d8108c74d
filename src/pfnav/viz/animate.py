"""The robot moving along its path: a GIF (Pillow) or an MP4 (ffmpeg)."""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pfnav.errors import OutputError
from pfnav.files import atomic_path
from pfnav.geometry import square_corners
from pfnav.viz.plots import COLORS, draw_field, footprint_indices, new_axes

MAX_GIF_BYTES = 5 * 1024 * 1024


class _TooBig(Exception):
    """A GIF over MAX_GIF_BYTES: draw it again with fewer frames."""


@dataclass(frozen=True)
class Animation:
    """What was written: the file, how many frames, at what rate, how many bytes."""

    path: Path
    frames: int
    fps: float
    bytes: int

    @property
    def seconds(self) -> float:
        """How long it plays."""
        return self.frames / self.fps


def draw_robot_frames(scenario, result, ax, frames: np.ndarray):
    """The field, a trail and the robot; returns the artists and the per-frame update."""
    path = result.path
    drawn = draw_field(scenario, ax)
    (drawn["trail"],) = ax.plot([], [], color=COLORS["path"], lw=1.6, zorder=5)
    drawn["robot"] = ax.add_patch(_robot_polygon(path[0], scenario.robot_size))
    (drawn["heading"],) = ax.plot([], [], color="white", lw=1.5, zorder=7)
    drawn["clock"] = ax.text(0.02, 0.97, "", transform=ax.transAxes, va="top", fontsize=9,
                             family="monospace")
    arrow = 0.5 * scenario.robot_size
    last = len(frames) - 1

    def update(k: int):
        i = int(frames[k])
        x, y, th = path[i]
        drawn["trail"].set_data(path[: i + 1, 0], path[: i + 1, 1])
        drawn["robot"].set_xy(square_corners(path[i], 0.5 * scenario.robot_size))
        drawn["heading"].set_data([x, x + arrow * math.cos(th)], [y, y + arrow * math.sin(th)])
        status = result.outcome.value.replace("_", " ") if k == last else "planning"
        drawn["clock"].set_text(f"step {i:5d}/{result.steps}  {status}")
        return drawn["trail"], drawn["robot"], drawn["heading"], drawn["clock"]

    return drawn, update


def each_frame(progress: Callable[[int], None] | None):
    """A ``progress_callback(frame, frames)`` for matplotlib's save: ``progress(1)`` a
    frame."""
    if progress is None:
        return None
    return lambda frame, frames: progress(1)


def gif_writer(fps: float):
    """A GIF writer: matplotlib's Pillow writer, each frame kept as the 8-bit palette image
    the GIF holds (Pillow's own adaptive conversion, done as the frame is grabbed, not when
    the file is written): a quarter of the memory of the RGB frames matplotlib keeps, so a
    GIF of 1,200 frames holds about 200 MB, not 800. The file is the same."""
    from matplotlib.animation import PillowWriter
    from PIL import Image

    class PaletteWriter(PillowWriter):
        def grab_frame(self, **savefig_kwargs):
            super().grab_frame(**savefig_kwargs)
            frames = getattr(self, "_frames", None)
            if frames and frames[-1].mode == "RGB":
                frames[-1] = frames[-1].convert("P", palette=Image.Palette.ADAPTIVE)

    # (matplotlib's stubs say int; the writer takes any rate: 1000 / fps ms a frame)
    return PaletteWriter(fps=fps)  # type: ignore[arg-type]


def _robot_polygon(pose, size):
    from matplotlib.patches import Polygon

    return Polygon(square_corners(pose, 0.5 * size), closed=True, facecolor=COLORS["robot"],
                   edgecolor="black", lw=0.8, zorder=6)


def frame_count(result, out, *, seconds: float = 10.0, fps: int = 15) -> int:
    """The frames ``animate`` draws first (a GIF over 5 MB is drawn again with fewer)."""
    count = max(2, int(round(seconds * fps)))
    if Path(out).suffix.lower() == ".gif":  # whole hundredths, 2 at least: 50 a second at most
        count = max(2, int(round(100.0 * seconds / max(2, round(100.0 / fps)))))
    return len(footprint_indices(len(result.path), min(count, len(result.path))))


def animate(scenario, result, out, *, seconds: float = 10.0, fps: int = 15,
            dpi: int = 72, progress: Callable[[int], None] | None = None) -> Animation:
    """Write the robot's motion along ``result.path`` to ``out`` (.gif or .mp4).

    Frames are poses sampled evenly along the path, at most ``seconds × fps`` of them, so a
    long plan still lasts about ``seconds``; a GIF over 5 MB is drawn again with fewer
    frames. The file appears whole or not at all. ``progress(1)`` after each frame drawn
    (a GIF drawn again counts its frames again).
    """
    from matplotlib.animation import FFMpegWriter, FuncAnimation, writers

    out = Path(out)
    suffix = out.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise OutputError(f"unknown file type '{out.suffix}'; allowed: .gif, .mp4",
                          source=str(out), key="--out")
    if suffix == ".mp4" and not writers.is_available("ffmpeg"):
        raise OutputError("MP4 needs ffmpeg on the PATH, and none was found; install it "
                          "(e.g. apt-get install ffmpeg) or write a .gif", source=str(out))
    count = frame_count(result, out, seconds=seconds, fps=fps)
    while True:
        frames = footprint_indices(len(result.path), min(count, len(result.path)))
        ax = new_axes(5.5, dpi=dpi)
        fig = ax.figure
        _, update = draw_robot_frames(scenario, result, ax, frames)
        ax.set_title(f"{scenario.name} ({result.method})")
        movie = FuncAnimation(fig, update, frames=len(frames), blit=False)
        if suffix == ".gif":
            # A GIF holds each frame's time in hundredths of a second (and players slow
            # anything under 2 to 10): the rate is one those can hold exactly, so the
            # file plays for the seconds asked (15 fps would play at 16.7, in 60 ms frames).
            hundredths = max(2, round(100.0 * seconds / len(frames)))
            rate: float = 100.0 / hundredths
            writer: Any = gif_writer(rate)
        else:
            rate = max(1, int(round(len(frames) / seconds)))
            writer = FFMpegWriter(fps=rate)
        try:
            with atomic_path(out) as tmp:
                movie.save(tmp, writer=writer, dpi=dpi, progress_callback=each_frame(progress))
                size = os.path.getsize(tmp)
                if suffix == ".gif" and size > MAX_GIF_BYTES and len(frames) > 20:
                    raise _TooBig
        except _TooBig:
            count = len(frames) * 2 // 3
            continue
        return Animation(out, len(frames), rate, size)
