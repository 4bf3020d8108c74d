"""``pfnav bench targets``: issue 30's targets, each measured and judged met or missed, at
the edges (a value exactly at its threshold, an interval wholly on one side of 0, no
touches away from the ball at all) and on a tiny run through the CLI."""

import json
import math

import pytest
from typer.testing import CliRunner

from pfnav.bench import match, targets
from pfnav.bench.targets import OPPONENTS, at_least, within_share, zero_within
from pfnav.cli import app

runner = CliRunner()


@pytest.mark.parametrize("value,threshold,met", [
    (0.8, 0.8, True), (0.8 - 1e-12, 0.8, False), (2.0, 2.0, True), (1.99, 2.0, False),
    (math.nan, 0.6, False), (None, 0.6, False), (math.inf, 1.0, False),
])
def test_at_least_meets_a_value_exactly_at_its_threshold(value, threshold, met):
    assert at_least(value, threshold) is met


@pytest.mark.parametrize("low,high,met", [
    (-0.3, 0.4, True), (0.0, 0.5, True), (-0.5, 0.0, True), (0.0, 0.0, True),
    (0.01, 0.9, False), (-0.9, -0.01, False), (math.nan, math.nan, False), (None, 1.0, False),
])
def test_zero_within_holds_its_ends_and_misses_an_interval_wholly_above_or_below(low, high,
                                                                                  met):
    assert zero_within(low, high) is met


@pytest.mark.parametrize("mine,theirs,met", [
    (0, 0, True), (1, 0, False), (1, 10, True), (2, 19, False), (3, 30, True), (0, 5, True),
    (7, 70, True), (29, 290, True), (29, 289, False),
    (4, 30, False),
])
def test_a_tenth_of_chasers_touches_is_judged_on_the_counts_without_dividing(mine, theirs,
                                                                             met):
    assert within_share(mine, theirs) is met


def _row(a_goals, b_goals, *, a_away=0, b_away=0, a_fouls=0, b_fouls=0, rtf=80.0):
    return {"a_goals": a_goals, "b_goals": b_goals, "a_contacts_per_min": 1.0,
            "b_contacts_per_min": 3.0, "a_away": a_away, "b_away": b_away,
            "a_away_per_min": float(a_away), "b_away_per_min": float(b_away),
            "real_time_factor": rtf, "free_balls": 0, "penalty_kicks": 0, "goal_kicks": 0,
            "a_fouls": a_fouls, "b_fouls": b_fouls}


def _judge(chaser, univector, itself) -> dict[str, dict]:
    rows = [{"opponent": name, **r}
            for name, part in zip(OPPONENTS, (chaser, univector, itself)) for r in part]
    s = targets.summarise(rows, team="pfnav", n=len(chaser), seed=0, seconds=60.0)
    assert s["met"] == sum(t["met"] for t in s["targets"])
    return {t["key"]: t for t in s["targets"]}


def test_targets_exactly_at_their_thresholds_are_met():
    # v chaser: 4 wins of 5 (80 %), goal difference +2.0 exactly; v univector 3 of 5 (60 %),
    # +1.0 exactly; v itself: one up, one down (0 within); no touches away from the ball by
    # either side; fouls equal.
    chaser = [_row(3, 0)] * 3 + [_row(2, 1), _row(1, 1)]  # diffs 3, 3, 3, 1, 0: +2.0
    univector = [_row(2, 0), _row(2, 0), _row(1, 0), _row(0, 0), _row(0, 0)]  # +1.0
    itself = [_row(1, 0), _row(0, 1), _row(2, 0), _row(0, 2), _row(0, 0)]
    t = _judge(chaser, univector, itself)
    assert t["chaser_wins"]["value"] == 0.8 and t["chaser_wins"]["met"]
    assert t["chaser_goals"]["value"] == 2.0
    assert t["chaser_goals"]["met"]
    assert t["univector_wins"]["met"] and t["univector_goals"]["met"]
    assert t["itself_goals"]["met"]
    away = t["chaser_away"]
    assert away["value"] is None and away["met"]  # 0 : 0, and no division by zero
    assert all(row["met"] for row in t.values())


def test_targets_just_short_and_intervals_off_zero_are_missed():
    chaser = [_row(3, 0)] * 3 + [_row(0, 1), _row(1, 1)]  # 3 of 5 wins, +1.8
    univector = [_row(0, 1, a_fouls=2, b_fouls=1)] * 5
    itself = [_row(2, 0, a_fouls=1), _row(1, 0, a_fouls=2), _row(3, 0, a_fouls=1)]  # above 0
    chaser[0] = {**chaser[0], "a_away": 1, "b_away": 0}  # chaser none, pfnav one
    t = _judge(chaser, univector, itself + itself[:2])
    assert not t["chaser_wins"]["met"] and not t["chaser_goals"]["met"]
    assert not t["itself_goals"]["met"]  # wholly above 0
    assert t["itself_goals"]["low"] > 0.0
    away = t["chaser_away"]
    assert away["value"] is None and not away["met"]
    assert not t["univector_fouls"]["met"]  # 10 against 5
    assert not t["itself_fouls"]["met"]  # A's wholly above B's
    assert t["chaser_fouls"]["met"]  # 0 : 0


def test_the_itself_interval_wholly_below_zero_is_missed():
    below = [_row(0, 2), _row(0, 2), _row(0, 1), _row(0, 2), _row(0, 2), _row(0, 1)]
    t = _judge([_row(1, 0)] * 6, [_row(1, 0)] * 6, below)
    assert t["itself_goals"]["high"] < 0.0
    assert not t["itself_goals"]["met"]


def test_the_real_time_factor_is_judged_on_the_median_and_shows_the_slowest():
    fast = [_row(1, 0, rtf=60.0)] * 2 + [_row(1, 0, rtf=20.0)]
    t = _judge(fast, fast, fast)
    rtf = t["real_time"]
    assert rtf["value"] == 60.0 and rtf["met"] and rtf["note"] == "slowest 20x"
    slow = [_row(1, 0, rtf=49.9)] * 3
    assert not _judge(slow, slow, slow)[
        "real_time"]["met"]


def test_the_value_is_shown_with_its_interval_and_a_dash_for_none():
    assert targets.shown({"kind": "rate", "value": 0.8, "low": 0.5, "high": 0.9}) \
        == "80.0 % [50.0, 90.0]"
    assert targets.shown({"kind": "share", "value": None, "low": None, "high": None}) == "-"
    assert targets.shown({"kind": "factor", "value": 61.4, "low": None, "high": None}) == "61x"


@pytest.fixture(scope="module")
def tiny():
    r = runner.invoke(app, ["bench", "targets", "-n", "2", "--seconds", "2", "--json"])
    assert r.exit_code == 0, r.output
    return json.loads(r.stdout)


def test_the_targets_bench_json_has_every_target_judged(tiny):
    names = [t["target"] for t in tiny["targets"]]
    assert len(names) == 10 and len(set(names)) == 10
    assert {t["key"] for t in tiny["targets"]} == {
        "chaser_wins", "chaser_goals", "univector_wins", "univector_goals", "itself_goals",
        "chaser_away", "chaser_fouls", "univector_fouls", "itself_fouls", "real_time"}
    assert all(isinstance(t["met"], bool) for t in tiny["targets"])
    assert tiny["met"] == sum(t["met"] for t in tiny["targets"])
    assert set(tiny["pairings"]) == set(OPPONENTS)
    assert len(tiny["matches"]) == 2 * len(OPPONENTS)
    # the pairings are bench match's own summaries, A the team under test
    assert tiny["pairings"]["itself"]["b"] == "pfnav" == tiny["pairings"]["chaser"]["a"]
    assert tiny["pairings"]["chaser"]["n"] == 2
    assert tiny["pairings"]["chaser"] == match.summarise(
        [r for r in tiny["matches"] if r["opponent"] == "chaser"], a="pfnav", b="chaser",
        n=2, seed=0, seconds=2.0)


def test_the_targets_table_prints_every_target_met_or_missed(tiny):
    from rich.console import Console

    console = Console(width=250, record=True)
    targets.render(tiny, console)
    text = console.export_text()
    for t in tiny["targets"]:
        line = next(ln for ln in text.splitlines() if t["target"] in ln)
        assert line.strip("│ ").split("│")[-1].strip() == ("met" if t["met"] else "missed")
    assert f"{tiny['met']} of 10 targets met" in text


def test_a_bad_team_is_one_line_naming_the_option():
    r = runner.invoke(app, ["bench", "targets", "-n", "2", "--blue", "nobody"])
    assert r.exit_code == 2
    lines = [ln for ln in r.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and "--blue" in lines[0], r.output


def test_one_match_is_refused_as_no_interval_rather_than_judged_on_its_value():
    # with one match, t_interval's interval is the value itself: v itself's "0 within"
    # would be judged on a point (met only by a draw), so the bench asks for two
    r = runner.invoke(app, ["bench", "targets", "-n", "1", "--seconds", "1"])
    assert r.exit_code == 2
    lines = [ln for ln in r.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and "--n" in lines[0] and "at least 2" in lines[0], r.output
