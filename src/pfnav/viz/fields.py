"""The potential itself: heat maps with contours, force arrows, 3-D surfaces.

Repulsive barriers tend to infinity at the obstacles, so every drawing clips U at a
ceiling (by default a little above the attractive valley's highest point) to keep the
valley visible, as the paper's Figures 2–4 do.
"""

from __future__ import annotations

import numpy as np

from pfnav.fields.grid import Grid
from pfnav.viz.plots import COLORS, draw_field, draw_path, new_axes, plot_plan


def default_ceiling(scenario) -> float:
    """Clip U here: 1.25 × the attractive potential's largest value over the field."""
    length, width = scenario.field_size
    corners = np.array([[0, 0], [length, 0], [0, width], [length, width]], dtype=float)
    return 1.25 * float(scenario.attraction().value(corners).max())


def sample(field, scenario, resolution: float, ceiling: float | None):
    """The grid and U on it, clipped at ``ceiling`` (None: not clipped)."""
    grid = Grid.over(scenario.field_size, resolution)
    values = grid.values(field)
    return grid, values if ceiling is None else np.minimum(values, ceiling)


def draw_contour(scenario, field=None, ax=None, resolution: float = 0.005,
                 ceiling: float | None = None, levels: int = 24) -> dict:
    """U as a heat map with contour lines, over the field's outline and obstacles."""
    ax = ax if ax is not None else new_axes()
    field = field if field is not None else scenario.potential()
    ceiling = default_ceiling(scenario) if ceiling is None else ceiling
    grid, values = sample(field, scenario, resolution, ceiling)
    drawn = draw_field(scenario, ax)
    drawn["field"].set_facecolor("none")
    drawn["grid"], drawn["values"] = grid, values
    drawn["image"] = ax.pcolormesh(grid.x, grid.y, values, cmap="viridis", shading="nearest",
                                   zorder=0.5, rasterized=True)
    drawn["contours"] = ax.contour(grid.x, grid.y, values, levels=levels, colors="white",
                                   linewidths=0.5, alpha=0.6, zorder=0.6)
    ax.figure.colorbar(drawn["image"], ax=ax, shrink=0.8, label=f"U (clipped at {ceiling:.2f})")
    return drawn


def draw_quiver(scenario, field=None, ax=None, spacing: float = 0.05) -> dict:
    """Force directions F/‖F‖ as arrows on a coarse grid (length carries no meaning)."""
    ax = ax if ax is not None else new_axes()
    field = field if field is not None else scenario.potential()
    grid = Grid.over(scenario.field_size, spacing)
    forces = grid.forces(field)
    norm = np.linalg.norm(forces, axis=-1, keepdims=True)
    unit = np.divide(forces, norm, out=np.zeros_like(forces), where=norm > 0)
    drawn = draw_field(scenario, ax)
    drawn["grid"], drawn["forces"] = grid, forces
    drawn["quiver"] = ax.quiver(grid.x, grid.y, unit[..., 0], unit[..., 1], color="#445",
                                angles="xy", scale_units="xy", scale=1 / (0.7 * spacing),
                                width=0.0025, zorder=2)
    return drawn


def draw_surface(scenario, field=None, ax=None, resolution: float = 0.01,
                 ceiling: float | None = None, title: str | None = None,
                 result=None) -> dict:
    """U as a 3-D surface over the field (Figures 2–4), clipped at ``ceiling``.

    ``ax`` must be a 3-D Axes (``new_axes_3d()``) if given. With a ``result``, the path is
    drawn on the surface.
    """
    ax = ax if ax is not None else new_axes_3d()
    field = field if field is not None else scenario.potential()
    ceiling = default_ceiling(scenario) if ceiling is None else ceiling
    grid, values = sample(field, scenario, resolution, ceiling)
    xx, yy = np.meshgrid(grid.x, grid.y)
    drawn: dict = {"axes": ax, "grid": grid, "values": values}
    drawn["surface"] = ax.plot_surface(xx, yy, values, cmap="viridis", rstride=1, cstride=1,
                                       linewidth=0, antialiased=False, rasterized=True)
    if result is not None:
        path = result.path
        z = np.minimum(field.value(path[:, :2]), ceiling)
        (drawn["path"],) = ax.plot(path[:, 0], path[:, 1], z + 0.01, color=COLORS["path"],
                                   lw=2, zorder=10)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("U")
    ax.set_zlim(0, ceiling)
    length, width = scenario.field_size
    ax.set_box_aspect((length, width, 0.6 * max(length, width)))
    ax.view_init(elev=38, azim=-120)
    if title:
        ax.set_title(title)
    return drawn


def new_axes_3d(width: float = 7.0, dpi: int = 120):
    """A fresh 3-D Axes on its own Agg figure."""
    ax = new_axes(width, 0.8 * width, dpi)
    fig = ax.figure
    fig.delaxes(ax)
    return fig.add_subplot(projection="3d")


def plot_kind(scenario, result, kind: str):
    """A whole figure of one kind: ``path``, ``contour``, ``quiver`` or ``surface``."""
    if kind == "path":
        return plot_plan(scenario, result)
    if kind == "surface":
        drawn = draw_surface(scenario, result=result,
                             title=f"{scenario.name}: total potential U and the path")
        return drawn["axes"].figure
    drawn = (draw_contour if kind == "contour" else draw_quiver)(scenario)
    ax = drawn["axes"]
    draw_path(scenario, result, ax, footprints=4)
    ax.set_title(f"{scenario.name}: {'U (clipped) and contours' if kind == 'contour' else 'force directions'}"
                 f", {result.outcome.value.replace('_', ' ')} in {result.steps} steps")
    return ax.figure


KINDS = ("path", "contour", "quiver", "surface")
