"""The match benchmark: N seeded matches between two strategies, ends swapped in half.

``pfnav bench match``: match i of seed S is seeded from (S, i) alone; strategy A plays blue
and B yellow, blue defending the goal at x = 0 in the even matches and the other end in the
odd ones. Per match: the score, the contacts each side's robots drove into, the fouls the
referee called by kind and those each side committed (the penalty and goal kicks it gave
the other; ``soccer/referee``, VSSReferee's rules), the contacts each side caused away from
the ball (both robots' centres over 0.15 m from the ball's as the contact began; both at
fault counts for each), the real-time factor. In all: A's wins, draws and losses, the mean
goal difference (A − B) with its 95 % Student-t interval, each side's contacts a minute and
those away from the ball a minute, the fouls by kind and each side's committed, and the
real-time factor (median, and the slowest match; each process warms up once first,
untimed).
"""

from __future__ import annotations

import math
import statistics

import numpy as np

from pfnav.bench.dispatch import run_chunks
from pfnav.soccer.match import MatchConfig, play
from pfnav.soccer.referee import GOAL_KICK, PENALTY_KICK


def match_seed(seed: int, i: int) -> int:
    """Match i's seed, from (seed, i) alone."""
    return int(np.random.SeedSequence([seed, i]).generate_state(1, dtype=np.uint64)[0] >> 1)


#: The strategy pairs this process has warmed up (``match_row``).
_WARM: set[tuple[str, str]] = set()


def match_row(task) -> dict:
    """One match: ``task`` = (index, seed, seconds, strategy A, strategy B, config keys).
    The first of a pair in a process follows a half-second match, not timed: what loads
    once a process (numba's compiled Navigator code) is not a match's speed."""
    i, seed, seconds, a, b, config = task
    if (a, b) not in _WARM:
        play(MatchConfig(seconds=0.5, blue=a, yellow=b, **config), record=False)
        _WARM.add((a, b))
    c = MatchConfig(seconds=seconds, seed=match_seed(seed, i), blue=a, yellow=b,
                    blue_left=(i % 2 == 0), **config)
    r = play(c, record=False)
    return {"match": i, "seed": c.seed, "a_left": c.blue_left,
            "a_goals": r.score[0], "b_goals": r.score[1],
            "a_contacts_per_min": r.per_minute(0), "b_contacts_per_min": r.per_minute(1),
            "a_away": r.caused_away(0), "b_away": r.caused_away(1),
            "a_away_per_min": r.caused_away(0) * 60.0 / r.time_s,
            "b_away_per_min": r.caused_away(1) * 60.0 / r.time_s,
            "contacts": len(r.contacts), "free_balls": len(r.free_balls),
            "penalty_kicks": sum(1 for f in r.fouls if f[1] == PENALTY_KICK),
            "goal_kicks": sum(1 for f in r.fouls if f[1] == GOAL_KICK),
            "a_fouls": r.committed(0), "b_fouls": r.committed(1),
            "real_time_factor": r.real_time_factor}


def match_chunk(tasks: list) -> list[dict]:
    """``match_row`` over a chunk of matches (what one worker does)."""
    return [match_row(t) for t in tasks]


def run_matches(n: int, seed: int, seconds: float = 60.0, a: str = "pfnav",
                b: str = "chaser", progress=None, *, jobs: int = 1, scheduler=None,
                **config) -> list[dict]:
    """One row a match, in order: here, on ``jobs`` local processes or a Dask
    ``scheduler`` (a match a task). The real-time factor is each match's own, in the
    process that played it."""
    return run_chunks(match_chunk, match_tasks(n, seed, seconds, a, b, **config), chunk=1,
                      jobs=jobs, scheduler=scheduler, progress=progress)


def match_tasks(n: int, seed: int, seconds: float, a: str, b: str, **config) -> list[tuple]:
    """The ``match_row`` tasks of N matches of A v B (``config``: MatchConfig keys), to run
    with ``match_chunk`` alone or beside other pairings' (``bench/targets``)."""
    return [(i, seed, seconds, a, b, config) for i in range(n)]


def t_interval(values: list[float], level: float = 0.95) -> tuple[float, float, float]:
    """The mean and its Student-t interval; the interval is the mean itself for one value
    and (nan, nan, nan) for none."""
    if not values:
        return math.nan, math.nan, math.nan
    m = statistics.fmean(values)
    if len(values) < 2:
        return m, m, m
    from scipy.stats import t

    half = t.ppf(0.5 + 0.5 * level, len(values) - 1) * statistics.stdev(values) \
        / math.sqrt(len(values))
    return m, m - half, m + half


def summarise(rows: list[dict], *, a: str, b: str, n: int, seed: int, seconds: float,
              noise_m: float = 0.0, delay_ticks: int = 0) -> dict:
    """Wins, draws, losses (A's), goal difference with its interval, contacts a minute,
    real-time factor; the camera's noise and delay as given."""
    diff = [float(r["a_goals"] - r["b_goals"]) for r in rows]
    mean, low, high = t_interval(diff)
    rtf = [r["real_time_factor"] for r in rows]
    return {
        "benchmark": "match", "n": n, "seed": seed, "seconds": seconds, "a": a, "b": b,
        "noise_m": noise_m, "delay_ticks": delay_ticks,
        "wins": sum(d > 0 for d in diff), "draws": sum(d == 0 for d in diff),
        "losses": sum(d < 0 for d in diff),
        "win_rate": sum(d > 0 for d in diff) / len(diff) if diff else math.nan,
        "goal_difference_mean": mean, "goal_difference_low": low,
        "goal_difference_high": high,
        "a_goals": sum(r["a_goals"] for r in rows), "b_goals": sum(r["b_goals"] for r in rows),
        "a_contacts_per_min": statistics.fmean(r["a_contacts_per_min"] for r in rows)
        if rows else math.nan,
        "b_contacts_per_min": statistics.fmean(r["b_contacts_per_min"] for r in rows)
        if rows else math.nan,
        "a_away": sum(r["a_away"] for r in rows), "b_away": sum(r["b_away"] for r in rows),
        "a_away_per_min": statistics.fmean(r["a_away_per_min"] for r in rows)
        if rows else math.nan,
        "b_away_per_min": statistics.fmean(r["b_away_per_min"] for r in rows)
        if rows else math.nan,
        "free_balls": sum(r["free_balls"] for r in rows),
        "penalty_kicks": sum(r["penalty_kicks"] for r in rows),
        "goal_kicks": sum(r["goal_kicks"] for r in rows),
        "a_fouls": sum(r["a_fouls"] for r in rows), "b_fouls": sum(r["b_fouls"] for r in rows),
        "real_time_factor_median": statistics.median(rtf) if rtf else math.nan,
        "real_time_factor_min": min(rtf) if rtf else math.nan,
    }


def camera(summary: dict) -> str:
    """The camera's noise and delay for a table's title (nothing for a perfect one)."""
    noise, delay = summary.get("noise_m", 0.0), summary.get("delay_ticks", 0)
    return f"; camera {noise:g} m noise, {delay} frames late" if noise or delay else ""


def render(summary: dict, console) -> None:
    """The summary's table, printed on ``console`` (a rich Console)."""
    from rich.table import Table

    def fmt(v, spec):
        return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) \
            else format(v, spec)

    s = summary
    t = Table(title=f"{s['n']} matches of {s['seconds']:g} s (seed {s['seed']}{camera(s)}): "
                    f"{s['a']} (A) v {s['b']} (B), ends swapped in half")
    for col in ("A wins", "draws", "A losses", "goals A : B", "goal difference [95% t]",
                "A touches/min", "B touches/min", "away from the ball A : B /min",
                "fouls: free ball, penalty, goal kick",
                "fouls committed A : B", "real-time factor (median, slowest)"):
        t.add_column(col, justify="right")
    t.add_row(str(s["wins"]), str(s["draws"]), str(s["losses"]),
              f"{s['a_goals']} : {s['b_goals']}",
              f"{fmt(s['goal_difference_mean'], '+.2f')} [{fmt(s['goal_difference_low'], '+.2f')}"
              f", {fmt(s['goal_difference_high'], '+.2f')}]",
              fmt(s["a_contacts_per_min"], ".2f"), fmt(s["b_contacts_per_min"], ".2f"),
              # a summary from before the count away from the ball has none: a dash
              f"{fmt(s['a_away_per_min'], '.2f')} : {fmt(s['b_away_per_min'], '.2f')}"
              if "a_away_per_min" in s else "-",
              # a summary from before the league's fouls has none: a dash
              f"{s['free_balls']}, {s['penalty_kicks']}, {s['goal_kicks']}"
              if "penalty_kicks" in s else "-",
              f"{s['a_fouls']} : {s['b_fouls']}" if "a_fouls" in s else "-",
              f"{fmt(s['real_time_factor_median'], '.0f')}x, "
              f"{fmt(s['real_time_factor_min'], '.0f')}x")
    console.print(t)
