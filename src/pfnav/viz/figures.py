"""The paper's Figures 2–7, drawn from the scenes and plans they are given."""

from __future__ import annotations

from pathlib import Path

from pfnav.viz.fields import default_ceiling, draw_surface, new_axes_3d
from pfnav.viz.plots import plot_plan, save_figure


def surface_figures(scenario) -> dict[str, object]:
    """Figures 2, 3 and 4: the attractive, repulsive and total potential surfaces."""
    ceiling = default_ceiling(scenario)
    out = {}
    for number, name, field, title in (
        (2, "attractive", scenario.attraction(), "Figure 2. The attractive potential surface"),
        (3, "repulsive", scenario.repulsion(), "Figure 3. The repulsive potential surface"),
        (4, "total", scenario.potential(), "Figure 4. The potential surface"),
    ):
        drawn = draw_surface(scenario, field, new_axes_3d(), ceiling=ceiling, title=title)
        out[f"fig{number}-{name}"] = drawn["axes"].figure
    return out


def path_figures(experiments) -> dict[str, object]:
    """Figures 5, 6 and 7 from ``(number, label, scenario, result)`` entries; a local
    minimum is marked where a plan has one (Figure 7's)."""
    out = {}
    for number, label, scenario, result in experiments:
        title = (f"Figure {number}. {label}: {result.outcome.value.replace('_', ' ')}, "
                 f"{result.steps} steps, {result.length:.3f} m")
        out[f"fig{number}-{scenario.name}"] = plot_plan(scenario, result, title=title)
    return out


def write_paper_figures(out_dir, surface_scenario, experiments) -> list[Path]:
    """Write Figures 2–7 as PNG files into ``out_dir`` (made if missing).

    ``surface_scenario`` is the scene of Figures 2–4, ``experiments`` the planned
    experiments of Figures 5–7 (``pfnav.paper.experiments()`` gives the paper's).
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    figures = {**surface_figures(surface_scenario), **path_figures(experiments)}
    return [save_figure(fig, out_dir / f"{stem}.png") for stem, fig in figures.items()]
