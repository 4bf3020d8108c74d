"""Figures and animations. Importing this imports matplotlib; nothing else in pfnav does.

Every ``draw_*`` function takes an optional matplotlib ``Axes`` and returns a dict of what
it drew; everything works headless (Agg, no pyplot).
"""

from pfnav.viz.animate import Animation, animate
from pfnav.viz.fields import KINDS, draw_contour, draw_quiver, draw_surface, new_axes_3d, plot_kind
from pfnav.viz.figures import write_paper_figures
from pfnav.viz.plots import draw_field, draw_path, new_axes, plot_plan, save_figure
from pfnav.viz.quality import plot_quality

__all__ = [
    "KINDS", "Animation", "animate", "draw_contour", "draw_field", "draw_path", "draw_quiver",
    "draw_surface", "new_axes", "new_axes_3d", "plot_kind", "plot_plan", "plot_quality",
    "save_figure",
    "write_paper_figures",
]
