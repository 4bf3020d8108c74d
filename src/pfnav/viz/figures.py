"""The paper's Figures 2–7, computed by pfnav itself."""

from __future__ import annotations

from pathlib import Path

from pfnav.viz.fields import default_ceiling, draw_surface, new_axes_3d
from pfnav.viz.plots import plot_plan, save_figure

#: The scene whose potential Figures 2–4 show: Experiment I's.
SURFACE_SCENE = "paper-1"
EXPERIMENTS = {5: ("paper-1", "Experiment I"), 6: ("paper-2", "Experiment II"),
               7: ("paper-3", "Experiment III")}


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


def path_figures() -> dict[str, object]:
    """Figures 5, 6 and 7: the experiments' paths; Figure 7's local minimum is marked."""
    from pfnav import load_scenario, plan

    out = {}
    for number, (name, label) in EXPERIMENTS.items():
        scenario = load_scenario(name)
        result = plan(scenario)
        title = (f"Figure {number}. {label}: {result.outcome.value.replace('_', ' ')}, "
                 f"{result.steps} steps, {result.length:.3f} m")
        out[f"fig{number}-{name}"] = plot_plan(scenario, result, title=title)
    return out


def write_paper_figures(out_dir) -> list[Path]:
    """Write Figures 2–7 as PNG files into ``out_dir`` (made if missing)."""
    from pfnav import load_scenario

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    figures = {**surface_figures(load_scenario(SURFACE_SCENE)), **path_figures()}
    return [save_figure(fig, out_dir / f"{stem}.png") for stem, fig in figures.items()]
