"""The ``univector`` strategy: registered, deterministic, its keeper on its line, its
attacker behind the ball facing the goal, better than chaser, its settings checked."""

import math

import numpy as np
import pytest

from pfnav.errors import PfnavError
from pfnav.soccer import STRATEGIES, MatchConfig, make, play
from pfnav.soccer.field import LENGTH, POST_HIGH, POST_LOW, WIDTH
from pfnav.soccer.keeper import KEEPER_X
from pfnav.soccer.univector import Univector

#: Yellow's idle robots out of the way: beside its goal and on the side walls.
IDLE = [(1.3, 0.1, 0.0), (1.3, 1.2, 0.0), (1.45, 0.4, 0.0)]


def test_registered_by_name_and_taken_from_outside_the_process():
    assert STRATEGIES["univector"] is Univector
    made = make("univector[push=0.1,contest=0.2]", allow_import=False)
    assert made.push == 0.1 and made.contest == 0.2


def test_a_seeded_match_is_the_same_match():
    c = MatchConfig(seconds=10.0, seed=4, blue="univector", yellow="chaser")
    a, b = play(c), play(c)
    assert a.report(timing=False) == b.report(timing=False)
    assert np.array_equal(a.ticks.poses[:len(a.ticks)], b.ticks.poses[:len(b.ticks)])


def test_the_goalkeeper_stays_on_its_line_between_the_posts():
    # The ball far up the field, then pushed about by blue's attacker: the keeper follows
    # it along its line and never leaves the goal mouth.
    poses = [(0.04, 0.65, 0.5 * math.pi), (0.4, 0.65, 0.0), (0.6, 0.4, 0.0), *IDLE]
    r = play(MatchConfig(seconds=8.0, blue="univector", yellow="idle"),
             start=(poses, (0.9, 1.1)))
    keeper = r.ticks.poses[60:len(r.ticks), 0]
    assert np.all(np.abs(keeper[:, 0] - KEEPER_X) < 0.03)
    assert np.all((keeper[:, 1] > POST_LOW) & (keeper[:, 1] < POST_HIGH))
    assert keeper[:, 1].max() - keeper[:, 1].min() > 0.3  # it tracked the ball, post to post


@pytest.mark.parametrize("start", [(0.4, 0.4, 0.0), (0.6, 0.65, -1.5)])
def test_the_attacker_arrives_behind_the_ball_facing_the_goal_and_scores(start):
    ball = (0.9, 0.5)
    poses = [(0.04, 0.65, 0.5 * math.pi), (0.2, 1.1, 0.0), start, *IDLE]
    r = play(MatchConfig(seconds=3.0, blue="univector", yellow="idle"), start=(poses, ball))
    t = r.ticks
    k = next(i for i in range(len(t)) if math.dist(t.balls[i], ball) > 1e-3)  # first touch
    x, y, theta = t.poses[k, 2]
    u = np.array([LENGTH - ball[0], 0.5 * WIDTH - ball[1]])
    u /= np.linalg.norm(u)
    d = t.balls[k] - (x, y)
    assert 0.05 < d @ u < 0.08 and abs(d[0] * u[1] - d[1] * u[0]) < 0.03  # behind, on line
    assert abs(math.remainder(theta - math.atan2(u[1], u[0]), math.pi)) < math.radians(10)
    assert r.score[0] == 1


@pytest.mark.xfail(strict=True, reason="under VSSReferee's rules (soccer/referee) these 16 "
                   "seeds go 22 : 24: 10 penalty kicks against univector (its keeper and "
                   "midfielder crowd its goal area with the ball), 4 against chaser; over 100 "
                   "matches (pfnav bench match -n 100) it still wins, +0.68 [+0.40, +0.96]. "
                   "Crowding its area less is univector's to fix (issue 30 item 6)")
def test_it_beats_chaser_over_a_seeded_set():
    # 16 matches of 60 s, ends swapped in half (about 6 s); 40 gave +0.65 a match under the
    # old referee (free balls only).
    won = lost = scored = conceded = 0
    for seed in range(16):
        r = play(MatchConfig(seconds=60.0, seed=seed, blue="univector", yellow="chaser",
                             blue_left=seed % 2 == 0), record=False)
        a, b = r.score
        scored, conceded = scored + a, conceded + b
        won, lost = won + (a > b), lost + (a < b)
    assert scored > conceded and won >= lost


@pytest.mark.parametrize(("spec", "key"), [
    ("univector[push=-1]", "push"), ("univector[contest=nan]", "contest"),
    ("univector[gain=0]", "gain"), ("univector[cover=99]", "cover"),
    ("univector[nope=1]", "nope")])
def test_a_bad_setting_is_one_line_naming_the_key(spec, key):
    with pytest.raises(PfnavError) as exc:
        make(spec, option="--blue")
    line = str(exc.value)
    assert "\n" not in line and key in line and line.startswith("--blue: ")


def test_pfnav_match_exits_2_on_a_bad_setting():
    from typer.testing import CliRunner

    from pfnav.cli import app

    r = CliRunner().invoke(app, ["match", "--seconds", "1", "--yellow", "univector[lookahead=5]"])
    assert r.exit_code == 2, r.output
    assert r.stderr.startswith("pfnav: error: --yellow: ") and "lookahead" in r.stderr
    assert r.stderr.count("\n") == 1
