"""The motion benchmark's figure: success with Wilson intervals beside the scenes with a
collision, and the arrival heading errors of the runs given an approach direction."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from pfnav.viz.plots import save_figure


def plot_motion(summary: dict, rows: list[dict], path) -> None:
    """Two panels: per Navigator, the share reached (Wilson 95 % error bars) and the share
    of scenes with any collision; and the heading error at the ball (box plots, the
    approach Navigators' reached runs)."""
    navs = summary["navigators"]
    names = [s["name"] for s in navs]
    x = np.arange(len(names))
    rate = np.array([s["success_rate"] for s in navs], dtype=float) * 100
    low = np.array([s["wilson_low"] for s in navs], dtype=float) * 100
    high = np.array([s["wilson_high"] for s in navs], dtype=float) * 100
    runs = np.array([max(s["runs"], 1) for s in navs], dtype=float)
    hit = np.array([s["collision_scenes"] for s in navs], dtype=float) / runs * 100
    fig = Figure(figsize=(11, 4.2), layout="tight")
    FigureCanvasAgg(fig)
    a, b = fig.subplots(1, 2)
    w = 0.4
    a.bar(x - w / 2, np.nan_to_num(rate), w, color="#4c72b0", label="reached")
    known = np.isfinite(rate)
    if known.any():  # a bound a hair inside the rate must not make a negative bar
        below = np.clip(rate[known] - low[known], 0.0, None)
        above = np.clip(high[known] - rate[known], 0.0, None)
        a.errorbar(x[known] - w / 2, rate[known], yerr=[below, above], fmt="none",
                   ecolor="k", capsize=3)
    a.bar(x + w / 2, hit, w, color="#c44e52", label="scenes with a collision")
    a.set_xticks(x, names, rotation=30, ha="right")
    a.set_ylim(0, 105)
    a.set_ylabel("% of scenes")
    a.set_title(f"among moving robots (n = {summary['n']}, seed {summary['seed']})")
    a.legend(loc="lower right", fontsize=8)
    errors = [[r["heading_error_deg"] for r in rows if r["navigator"] == name
               and r["reached"] and r["heading_error_deg"] is not None
               and math.isfinite(r["heading_error_deg"])] for name in names]
    shown = [(name, e) for name, e in zip(names, errors) if e]
    if shown:
        b.boxplot([e for _, e in shown], showfliers=True)
        b.set_xticks(np.arange(1, len(shown) + 1), [n for n, _ in shown], rotation=30,
                     ha="right")
        b.set_ylim(0, 180)
    else:
        b.text(0.5, 0.5, "no reached run with an approach direction", ha="center",
               va="center", transform=b.transAxes)
        b.set_xticks([])
    b.set_ylabel("heading error at the ball (°)")
    b.set_title("arrival heading (approach Navigators, reached runs)")
    fig.set_dpi(120)
    save_figure(fig, path)
