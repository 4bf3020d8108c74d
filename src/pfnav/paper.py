"""The paper's experiments and figures, planned here and drawn by ``viz``.

Soares & Alsina's Experiments I–III are the built-in scenarios ``paper-1`` … ``paper-3``;
Figures 2–4 show Experiment I's potential surfaces, Figures 5–7 the three experiments'
paths. :func:`write_figures` plans them and hands the plans to ``viz`` to draw, so that
``viz`` draws what it is given and plans nothing.
"""

from __future__ import annotations

from pathlib import Path

from pfnav.planners.api import plan
from pfnav.planners.result import PlanResult
from pfnav.scenarios.io import load_scenario
from pfnav.scenarios.model import Scenario

#: The scene whose potential Figures 2–4 show: Experiment I's.
SURFACE_SCENE = "paper-1"
#: Figure number: (built-in scenario, the paper's name for it).
EXPERIMENTS = {5: ("paper-1", "Experiment I"), 6: ("paper-2", "Experiment II"),
               7: ("paper-3", "Experiment III")}


def experiments() -> list[tuple[int, str, Scenario, PlanResult]]:
    """Each experiment planned: (figure number, label, Scenario, PlanResult)."""
    out = []
    for number, (name, label) in EXPERIMENTS.items():
        scenario = load_scenario(name)
        out.append((number, label, scenario, plan(scenario)))
    return out


def write_figures(out_dir) -> list[Path]:
    """Plan the experiments and write Figures 2–7 as PNG files into ``out_dir``."""
    from pfnav.viz.figures import write_paper_figures  # matplotlib loads only to draw

    return write_paper_figures(out_dir, load_scenario(SURFACE_SCENE), experiments())
