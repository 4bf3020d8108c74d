"""Drawing scenarios and plans, in the manner of the paper's Figures 5–7.

Every function takes an optional matplotlib ``Axes`` and returns what it drew, as a dict of
artists, so callers (and tests) can look at what is on the page. Figures are made with
``matplotlib.figure.Figure`` and the Agg canvas: no pyplot, no global state, no screen.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Polygon, Rectangle

from pfnav.files import atomic_path
from pfnav.geometry import square_corners

BALL_RADIUS = 0.0215  # IEEE VSSS: a golf ball
COLORS = {
    "field": "#e9f2e4",
    "line": "#5b7b52",
    "obstacle": "#3b4a6b",
    "influence": "#8c9bbd",
    "ball": "#f08a24",
    "path": "#c0392b",
    "robot": "#1f6fb2",
    "trap": "#8e0000",
}


def new_axes(width: float = 7.0, height: float | None = None, dpi: int = 120):
    """A fresh Axes on its own Agg figure."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig = Figure(figsize=(width, height or width * 0.92), dpi=dpi, layout="constrained")
    FigureCanvasAgg(fig)
    return fig.add_subplot()


def save_figure(fig, path) -> Path:
    """Write a figure (PNG or SVG by the extension), whole or not at all."""
    path = Path(path)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format=path.suffix.lstrip(".").lower())
    return path


def influence_outline(obstacle, reach: float, samples: int = 64) -> np.ndarray:
    """Points (K, 2) on the boundary where an obstacle's influence begins.

    For a disc or a point that is a circle; for a square, the square grown by ``reach``
    with rounded corners (all points at distance ``reach`` from the body).
    """
    cx, cy = obstacle.center
    if obstacle.shape != "square":
        t = np.linspace(0.0, 2.0 * math.pi, samples, endpoint=False)
        r = obstacle.half + reach
        return np.column_stack([cx + r * np.cos(t), cy + r * np.sin(t)])
    h = obstacle.half
    pts = []
    per = max(2, samples // 4)
    for k, (sx, sy) in enumerate(((1, 1), (-1, 1), (-1, -1), (1, -1))):
        t = np.linspace(k * math.pi / 2, (k + 1) * math.pi / 2, per)
        pts.append(np.column_stack([sx * h + reach * np.cos(t), sy * h + reach * np.sin(t)]))
    local = np.concatenate(pts)
    c, s = math.cos(obstacle.angle), math.sin(obstacle.angle)
    return np.column_stack([cx + c * local[:, 0] - s * local[:, 1],
                            cy + s * local[:, 0] + c * local[:, 1]])


def obstacle_patch(obstacle, **style):
    """The body of one obstacle as a patch (a point gets a small dot)."""
    if obstacle.shape == "square":
        corners = square_corners((*obstacle.center, obstacle.angle), obstacle.half)
        return Polygon(corners, closed=True, **style)
    radius = obstacle.half if obstacle.shape == "disc" else 0.006
    return Circle(obstacle.center, radius, **style)


def robot_patch(pose, size: float, **style):
    """The robot's square footprint at a pose."""
    return Polygon(square_corners(pose, 0.5 * size), closed=True, **style)


def draw_field(scenario, ax=None, influence: bool = True) -> dict:
    """The field to scale, its obstacles, their d0 boundaries and the ball."""
    ax = ax if ax is not None else new_axes()
    length, width = scenario.field_size
    drawn: dict = {"axes": ax}
    drawn["field"] = ax.add_patch(Rectangle((0, 0), length, width, facecolor=COLORS["field"],
                                            edgecolor=COLORS["line"], lw=2, zorder=0))
    reach = scenario.params.d0 + (scenario.robot_reach if scenario.distance == "body" else 0)
    drawn["obstacles"], drawn["influence"] = [], []
    for ob in scenario.obstacles:
        if influence:
            outline = influence_outline(ob, reach) if scenario.distance == "body" else \
                influence_outline(type(ob)(ob.center, "point"), scenario.params.d0)
            drawn["influence"].append(ax.add_patch(Polygon(
                outline, closed=True, fill=False, ls="--", lw=0.9,
                edgecolor=COLORS["influence"], zorder=1)))
        drawn["obstacles"].append(ax.add_patch(obstacle_patch(
            ob, facecolor=COLORS["obstacle"], edgecolor="black", lw=0.6, zorder=3)))
    drawn["ball"] = ax.add_patch(Circle(scenario.goal, BALL_RADIUS, facecolor=COLORS["ball"],
                                        edgecolor="#8a4a00", lw=0.8, zorder=4))
    margin = 0.03
    ax.set_xlim(-margin, length + margin)
    ax.set_ylim(-margin, width + margin)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    return drawn


def footprint_indices(n: int, count: int) -> np.ndarray:
    """``count`` indices spread evenly over a path of ``n`` poses, both ends included."""
    return np.unique(np.linspace(0, n - 1, max(2, count)).round().astype(int))


def draw_path(scenario, result, ax=None, footprints: int | None = None) -> dict:
    """The planned path, the robot's footprint and heading at a few poses, and the trap.

    ``footprints`` poses are drawn, both ends included; by default up to 6, spaced at
    least two robot sizes apart along the path.
    """
    ax = ax if ax is not None else new_axes()
    path = result.path
    if footprints is None:
        footprints = int(min(6, 1 + result.length // (2 * scenario.robot_size)))
    drawn: dict = {"axes": ax}
    (drawn["path"],) = ax.plot(path[:, 0], path[:, 1], color=COLORS["path"], lw=1.6,
                               zorder=5, label=f"path ({result.steps} steps)")
    drawn["start"] = ax.plot(*path[0, :2], marker="o", ms=4, color=COLORS["robot"], zorder=7,
                             ls="none", label="start")[0]
    drawn["footprints"], drawn["headings"] = [], []
    arrow = 0.6 * scenario.robot_size
    for i in footprint_indices(len(path), footprints) if footprints else []:
        pose = path[i]
        drawn["footprints"].append(ax.add_patch(robot_patch(
            pose, scenario.robot_size, facecolor="none", edgecolor=COLORS["robot"],
            lw=1.1, zorder=6)))
        drawn["headings"].append(ax.add_line(Line2D(
            [pose[0], pose[0] + arrow * math.cos(pose[2])],
            [pose[1], pose[1] + arrow * math.sin(pose[2])],
            color=COLORS["robot"], lw=1.1, zorder=6)))
    if result.minimum is not None:
        drawn["minimum"] = ax.plot(*result.minimum, marker="x", ms=11, mew=2.5,
                                   color=COLORS["trap"], zorder=7, ls="none",
                                   label="local minimum")[0]
    if result.hit is not None:
        drawn["collision"] = ax.plot(path[-1, 0], path[-1, 1], marker="*", ms=13,
                                     color=COLORS["trap"], zorder=7, ls="none",
                                     label="collision")[0]
    return drawn


def plot_plan(scenario, result, ax=None, title: str | None = None,
              footprints: int | None = None):
    """Field, obstacles, d0 circles, ball, and the plan over them (Figures 5–7).

    Returns the Figure; ``draw_field`` and ``draw_path`` return the artists themselves.
    """
    ax = ax if ax is not None else new_axes()
    draw_field(scenario, ax)
    draw_path(scenario, result, ax, footprints=footprints)
    if title is None:
        title = (f"{scenario.name}: {result.outcome.value.replace('_', ' ')}, "
                 f"{result.steps} steps, {result.length:.3f} m")
    ax.set_title(title)
    ax.legend(loc="upper right", fontsize=8, framealpha=0.9)
    return ax.figure
