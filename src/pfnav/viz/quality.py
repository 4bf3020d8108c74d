"""The quality benchmark's figure: success with Wilson intervals, and length ratios."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from pfnav.viz.plots import save_figure


def plot_quality(summary: dict, rows: list[dict], path) -> None:
    """Success rates with Wilson error bars, and the length ratios as box plots."""
    methods = [m["name"] for m in summary["methods"]]
    rate = np.array([m["success_rate"] for m in summary["methods"]]) * 100
    low = np.array([m["wilson_low"] for m in summary["methods"]]) * 100
    high = np.array([m["wilson_high"] for m in summary["methods"]]) * 100
    fig = Figure(figsize=(11, 4.2), layout="tight")
    FigureCanvasAgg(fig)
    a, b = fig.subplots(1, 2)
    x = np.arange(len(methods))
    a.bar(x, np.nan_to_num(rate), color="#4c72b0")
    # No solvable scene: no rate and no bar to put an interval on.
    known = np.isfinite(rate)
    if known.any():
        below = np.clip(rate[known] - low[known], 0.0, None)
        above = np.clip(high[known] - rate[known], 0.0, None)
        a.errorbar(x[known], rate[known], yerr=[below, above], fmt="none", ecolor="k",
                   capsize=4)
    a.set_xticks(x, methods, rotation=30, ha="right")
    a.set_ylabel("reached the ball, % of solvable scenes")
    a.set_ylim(0, 105)
    a.set_title(f"success, 95% Wilson interval (n = {summary['solvable']})")
    ratios = [[r["length_ratio"] for r in rows if r["method"] == m and r["length_ratio"]]
              for m in methods]
    if any(ratios):
        # A method with no reached run gets an empty box (NaN), not a zero on a log axis.
        b.boxplot([v or [math.nan] for v in ratios], showfliers=True)
        b.set_yscale("log")
    else:
        b.text(0.5, 0.5, "no reached run", ha="center", va="center", transform=b.transAxes)
        b.set_xlim(0.5, len(methods) + 0.5)
    b.set_xticks(x + 1, methods, rotation=30, ha="right")
    b.set_ylabel("path length / shortest collision-free path")
    b.set_title("path length ratio (reached runs)")
    fig.set_dpi(120)
    save_figure(fig, path)
