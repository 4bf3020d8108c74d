"""Figures and animations. Importing this imports matplotlib; nothing else in pfnav does."""

from pfnav.viz.plots import draw_field, draw_path, new_axes, plot_plan, save_figure

__all__ = ["draw_field", "draw_path", "new_axes", "plot_plan", "save_figure"]
