"""The targets benchmark: issue 30's targets for the team, each measured, judged met or
missed, in one table.

``pfnav bench targets``: N matches of ``--seconds`` of each pairing, the team under test
(``--blue``, ``pfnav``) as A against ``chaser``, against ``univector`` and against itself,
under the league's rules (``soccer/referee``), played as ``bench match`` plays them (match
i of each pairing seeded from (seed, i) alone, ends swapped in half, one warm-up a process;
``bench/match``'s rows and summaries). The targets (issue 30, "Targets"):

| target | met when |
|---|---|
| A v chaser: wins | A's win rate ≥ 80 % (its 95 % Wilson interval shown) |
| A v chaser: goal difference | the mean (A − B) ≥ +2 (its 95 % Student-t interval shown) |
| A v univector: wins | ≥ 60 % |
| A v univector: goal difference | ≥ +1 |
| A v itself: goal difference | 0 within the 95 % interval |
| conduct: touches caused away from the ball | A's at most a tenth of chaser's, in the same A v chaser matches |
| conduct: fouls committed, v chaser, v univector | A's at most the opponent's (shown a match) |
| conduct: fouls committed, v itself | 0 within the interval of the per-match difference |
| real-time factor | the median match ≥ 50× real time in one process (the slowest shown) |

A value is judged at its point estimate, as the issue states each target (a win rate of
exactly 80 % meets "≥ 80 %"); the interval is shown beside it, and judges the targets that
ask for 0 within it. A touch caused away from the ball is one that began with both robots'
centres over 0.15 m from the ball's, laid on the robot that drove into the other (both at
fault: on each; ``soccer/physics``). Chaser's reference is its own touches in the same
matches, not chaser's against chaser: there both sides face the same play for the same
time, and chaser, which steers round nothing, shows what a team without a navigation layer
causes against the team under test. It is also the stricter yardstick: a team that keeps
clear of chaser's robots lowers chaser's count too, while chaser against chaser, six robots
piling on one ball, causes about twice as many (20 matches of 60 s: 49 a side a match,
against 21 by chaser v pfnav), so a tenth of that would let through twice as many touches.
It needs no more matches either. The ratio is judged as 10 · A's ≤ chaser's on the counts,
so that no touch away from the ball by either side (0 ≤ 0) meets it and chaser's none with
any of A's misses it, without a division. The fouls committed are the penalty and goal
kicks a side gave the other (a free ball is nobody's); a target with no value (no match) is
missed.
"""

from __future__ import annotations

import math
import statistics
from fractions import Fraction

from pfnav.bench import match
from pfnav.bench.dispatch import run_chunks
from pfnav.bench.metrics import wilson

#: The win rates and mean goal differences the team must reach (issue 30, "Targets").
WINS_V_CHASER, GOALS_V_CHASER = 0.80, 2.0
WINS_V_UNIVECTOR, GOALS_V_UNIVECTOR = 0.60, 1.0
#: The team's touches caused away from the ball at most this share of chaser's (exact: a
#: count of exactly a tenth meets it, whatever the floats would round to).
AWAY_SHARE = Fraction(1, 10)
#: A match at least this many times faster than real time, in one process.
REAL_TIME = 50.0
#: The opponents the team plays; "itself" is the team under test.
OPPONENTS = ("chaser", "univector", "itself")


def opponent(team: str, name: str) -> str:
    """The strategy an opponent's name stands for (``itself``: the team)."""
    return team if name == "itself" else name


def run_targets(n: int, seed: int, seconds: float = 60.0, team: str = "pfnav", *,
                jobs: int = 1, scheduler=None, progress=None) -> list[dict]:
    """N rows a pairing (``bench/match``'s ``match_row``, with ``opponent``), the pairings
    in the order of ``OPPONENTS``, all in one run: here, on ``jobs`` processes or Dask."""
    tasks = [task for name in OPPONENTS
             for task in match.match_tasks(n, seed, seconds, team, opponent(team, name))]
    rows = run_chunks(match.match_chunk, tasks, chunk=1, jobs=jobs, scheduler=scheduler,
                      progress=progress)
    return [{"opponent": OPPONENTS[k // n], **row} for k, row in enumerate(rows)]


def judged(key: str, target: str, threshold: str, kind: str, value, met: bool, *,
           low=None, high=None, note: str = "") -> dict:
    """A target's row: its key (``chaser_wins``: the opponent, then what), what it is, its
    threshold as shown, how its value reads (``kind``:
    ``rate``, ``goals``, ``share``, ``fouls``, ``factor``), the value and its interval
    (None where there is none), whether it is met, and a note shown beside the value."""
    return {"key": key, "target": target, "threshold": threshold, "kind": kind, "value": value,
            "low": low, "high": high, "met": bool(met), "note": note}


def _numbers(*values) -> bool:
    """Whether every value is a number, neither None nor NaN nor infinite."""
    return all(v is not None and math.isfinite(v) for v in values)


def at_least(value, threshold: float) -> bool:
    """``value ≥ threshold`` (a missing value is not)."""
    return _numbers(value) and value >= threshold


def zero_within(low, high) -> bool:
    """0 inside [low, high], the ends included (a missing interval does not hold it)."""
    return _numbers(low, high) and low <= 0.0 <= high


def within_share(mine: int, theirs: int, share: Fraction = AWAY_SHARE) -> bool:
    """``mine`` at most ``share`` of ``theirs``, on the counts, exactly (mine ≤ share ·
    theirs): no division, so that theirs of 0 is met by mine of 0 alone."""
    return mine <= share * theirs


def _wins(team: str, name: str, s: dict, threshold: float) -> dict:
    low, high = wilson(s["wins"], s["wins"] + s["draws"] + s["losses"])
    return judged(f"{name}_wins", f"{team} v {name}: wins", f"≥ {threshold:.0%}", "rate", s["win_rate"],
                  at_least(s["win_rate"], threshold), low=low, high=high,
                  note=f"{s['wins']}-{s['draws']}-{s['losses']}")


def _goals(team: str, name: str, s: dict, threshold: float | None) -> dict:
    mean, low, high = (s["goal_difference_mean"], s["goal_difference_low"],
                       s["goal_difference_high"])
    met = zero_within(low, high) if threshold is None else at_least(mean, threshold)
    shown = "0 within the interval" if threshold is None else f"≥ {threshold:+g}"
    return judged(f"{name}_goals", f"{team} v {name}: goal difference", shown, "goals", mean, met, low=low,
                  high=high, note=f"goals {s['a_goals']} : {s['b_goals']}")


def _fouls(team: str, name: str, s: dict, rows: list[dict]) -> dict:
    mean, low, high = match.t_interval([float(r["a_fouls"] - r["b_fouls"]) for r in rows])
    mine, theirs = s["a_fouls"], s["b_fouls"]
    if name == "itself":
        return judged("itself_fouls", "conduct v itself: fouls committed, A − B a match",
                      "0 within the interval", "fouls", mean, zero_within(low, high),
                      low=low, high=high, note=f"A {mine} : B {theirs}")
    return judged(f"{name}_fouls", f"conduct v {name}: fouls committed, {team}'s − {name}'s a match",
                  f"{team}'s ≤ {name}'s", "fouls", mean, bool(rows) and mine <= theirs, low=low,
                  high=high, note=f"{team} {mine} : {name} {theirs}")


def targets(team: str, pairings: dict[str, dict], rows: dict[str, list[dict]]) -> list[dict]:
    """Every target's row, from each pairing's ``bench/match`` summary and rows."""
    chaser, univector, itself = (pairings[name] for name in OPPONENTS)
    mine, theirs = chaser["a_away"], chaser["b_away"]
    out = [_wins(team, "chaser", chaser, WINS_V_CHASER),
           _goals(team, "chaser", chaser, GOALS_V_CHASER),
           _wins(team, "univector", univector, WINS_V_UNIVECTOR),
           _goals(team, "univector", univector, GOALS_V_UNIVECTOR),
           _goals(team, "itself", itself, None),
           judged("chaser_away", f"conduct v chaser: touches caused away from the ball, {team}'s / "
                  "chaser's", f"≤ {float(AWAY_SHARE):g}", "share",
                  mine / theirs if theirs else None, bool(rows["chaser"])
                  and within_share(mine, theirs),
                  note=f"{team} {mine} : chaser {theirs}")]
    out += [_fouls(team, name, pairings[name], rows[name]) for name in OPPONENTS]
    rtf = [r["real_time_factor"] for name in OPPONENTS for r in rows[name]]
    median = statistics.median(rtf) if rtf else math.nan
    slowest = min(rtf) if rtf else math.nan
    out.append(judged("real_time", "real-time factor, a match in one process (median)",
                      f"≥ {REAL_TIME:g}x", "factor", median, at_least(median, REAL_TIME),
                      note=f"slowest {slowest:.0f}x" if rtf else ""))
    return out


def summarise(rows: list[dict], *, team: str, n: int, seed: int, seconds: float) -> dict:
    """Each pairing's ``bench/match`` summary, every target's row, and how many are met."""
    by = {name: [r for r in rows if r["opponent"] == name] for name in OPPONENTS}
    pairings = {name: match.summarise(by[name], a=team, b=opponent(team, name), n=len(by[name]),
                                      seed=seed, seconds=seconds) for name in OPPONENTS}
    rows_of = targets(team, pairings, by)
    return {"benchmark": "targets", "n": n, "seed": seed, "seconds": seconds, "team": team,
            "targets": rows_of, "met": sum(t["met"] for t in rows_of),
            "pairings": pairings}


#: How each kind of value is written, and its unit (after the value, not in its interval).
_FORMATS = {"rate": ("{:.1f}", 100.0, " %"), "goals": ("{:+.2f}", 1.0, ""),
            "share": ("{:.3f}", 1.0, ""), "fouls": ("{:+.2f}", 1.0, ""),
            "factor": ("{:.0f}", 1.0, "x")}


def _number(kind: str, v) -> str | None:
    if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v):
        return None
    spec, scale, _ = _FORMATS[kind]
    return spec.format(scale * v)


def shown(t: dict) -> str:
    """A target's value as the table shows it: the value and its unit, then its interval
    where it has one ("-" for a value that is not there)."""
    value = _number(t["kind"], t["value"])
    if value is None:
        return "-"
    value += _FORMATS[t["kind"]][2]
    low, high = _number(t["kind"], t.get("low")), _number(t["kind"], t.get("high"))
    return value if low is None or high is None else f"{value} [{low}, {high}]"


def render(summary: dict, console) -> None:
    """The targets' table, printed on ``console`` (a rich Console)."""
    from rich.table import Table

    s = summary
    t = Table(title=f"issue 30's targets: {s['n']} matches of {s['seconds']:g} s a pairing "
                    f"(seed {s['seed']}), {s['team']} (A) v chaser, univector and itself, "
                    "ends swapped in half")
    t.add_column("target", justify="left")
    for col in ("threshold", "measured [95%]", "counts"):
        t.add_column(col, justify="right")
    t.add_column("met", justify="center")
    for row in s["targets"]:
        t.add_row(row["target"], row["threshold"], shown(row), str(row["note"] or "-"),
                  "met" if row["met"] else "missed")
    console.print(t)
    console.print(f"{s['met']} of {len(s['targets'])} targets met")
