import math

import pytest

from pfnav.bench.match import match_seed, summarise, t_interval


def test_t_interval_at_the_edges():
    assert all(math.isnan(v) for v in t_interval([]))
    assert t_interval([2.0]) == (2.0, 2.0, 2.0)
    assert t_interval([1.0, 1.0, 1.0]) == (1.0, 1.0, 1.0)  # no spread: no width
    m, low, high = t_interval([0.0, 2.0])
    assert m == 1.0 and low == pytest.approx(1.0 - 12.706 * 1.0 / 1.0, abs=1e-3)
    assert high == pytest.approx(2.0 * m - low)


def _row(a, b, **kw):
    return {"a_goals": a, "b_goals": b, "a_contacts_per_min": 1.0, "b_contacts_per_min": 3.0,
            "real_time_factor": 80.0, "free_balls": 2, "penalty_kicks": 1, "goal_kicks": 0,
            "a_fouls": 1, "b_fouls": 0, "a_away": 0, "b_away": 2, "a_away_per_min": 0.0,
            "b_away_per_min": 2.0, **kw}


@pytest.mark.parametrize("rows,wins,draws,losses", [
    ([_row(3, 0)] * 4, 4, 0, 0), ([_row(0, 2)] * 3, 0, 0, 3), ([_row(1, 1)], 0, 1, 0),
    ([_row(2, 1), _row(0, 0), _row(0, 1)], 1, 1, 1),
])
def test_summarise_counts_all_wins_none_and_one_match(rows, wins, draws, losses):
    s = summarise(rows, a="A", b="B", n=len(rows), seed=0, seconds=60.0)
    assert (s["wins"], s["draws"], s["losses"]) == (wins, draws, losses)
    assert s["goal_difference_low"] <= s["goal_difference_mean"] <= s["goal_difference_high"]
    assert s["a_contacts_per_min"] == 1.0 and s["real_time_factor_min"] == 80.0
    n = len(rows)
    assert (s["free_balls"], s["penalty_kicks"], s["goal_kicks"]) == (2 * n, n, 0)
    assert (s["a_fouls"], s["b_fouls"]) == (n, 0)
    assert (s["a_away"], s["b_away"], s["b_away_per_min"]) == (0, 2 * n, 2.0)


def test_summarise_of_no_match_is_nan_not_an_error():
    s = summarise([], a="A", b="B", n=0, seed=0, seconds=60.0)
    assert s["wins"] == 0 and math.isnan(s["goal_difference_mean"])


def test_match_seeds_depend_on_the_seed_and_index_only():
    assert match_seed(0, 1) == match_seed(0, 1) != match_seed(0, 2) != match_seed(1, 1)


def test_a_match_row_counts_the_fouls():
    from pfnav.bench.match import match_row

    row = match_row((0, 0, 5.5, "idle", "idle", {}))  # the ball still on the centre mark
    assert (row["free_balls"], row["penalty_kicks"], row["goal_kicks"]) == (1, 0, 0)
    assert row["a_fouls"] == row["b_fouls"] == 0
