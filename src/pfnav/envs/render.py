"""Drawing an environment's field from above, as an RGB array."""

from __future__ import annotations

import numpy as np


def rgb_array(poses, ball, size: float = 0.075, colors=None, dpi: int = 60) -> np.ndarray:
    """The field with robots at ``poses`` and the ball, as an (H, W, 3) uint8 array."""
    from matplotlib.patches import Circle, Polygon

    from pfnav.geometry import square_corners
    from pfnav.soccer.field import BALL_RADIUS
    from pfnav.viz.match import TEAM_COLORS, draw_pitch
    from pfnav.viz.plots import COLORS, new_axes

    ax = new_axes(6.0, 5.4, dpi=dpi)
    draw_pitch(ax)
    for k, pose in enumerate(poses):
        color = (colors or [TEAM_COLORS[0]] * 3 + [TEAM_COLORS[1]] * 3)[k]
        corners = square_corners(pose, 0.5 * size)
        ax.add_patch(Polygon(corners, closed=True, facecolor=color, edgecolor="black",
                             zorder=5))
        ax.plot(corners[[0, 3], 0], corners[[0, 3], 1], color="black", lw=2, zorder=6)
    ax.add_patch(Circle(ball, BALL_RADIUS, facecolor=COLORS["ball"], zorder=7))
    canvas = ax.figure.canvas
    canvas.draw()
    return np.asarray(canvas.buffer_rgba())[..., :3].copy()
