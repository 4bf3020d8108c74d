"""A tuning study's figure: every trial on its first two objectives, the Pareto front
joined, the defaults marked."""

from __future__ import annotations

import math

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from pfnav.viz.plots import save_figure


def plot_front(report: dict, path) -> None:
    """The trials and the front (a study of one objective: the values by trial)."""
    objectives = report["objectives"]
    fig = Figure(figsize=(6.5, 4.6), layout="tight")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    trials = [t for t in report["all"] if all(math.isfinite(v) for v in t["values"])]
    front = {t["trial"] for t in report["front"]}
    if len(objectives) == 1:
        ax.plot([t["trial"] for t in trials], [t["values"][0] for t in trials], "o",
                color="#8c9bbd", ms=4)
        ax.set_xlabel("trial")
        ax.set_ylabel(objectives[0])
    else:
        xs = [t["values"][0] for t in trials]
        ys = [t["values"][1] for t in trials]
        ax.plot(xs, ys, "o", color="#8c9bbd", ms=4, label="trials")
        best = sorted((t["values"][0], t["values"][1]) for t in trials if t["trial"] in front)
        if best:
            ax.plot([p[0] for p in best], [p[1] for p in best], "o-", color="#c0392b",
                    ms=6, label="Pareto front")
        d = next((t for t in trials if t["trial"] == 0), None)
        if d is not None:
            ax.plot([d["values"][0]], [d["values"][1]], "k*", ms=12, label="defaults")
        ax.set_xlabel(objectives[0])
        ax.set_ylabel(objectives[1])
        ax.legend(fontsize=8)
    ax.set_title(f"tune {report['bench']}: {report['trials']} trials, {report['n']} scenes "
                 f"(seed {report['seed']})", fontsize=10)
    save_figure(fig, path)
