"""Conduct as the league judges it (issue 30 item 7): a touch caused away from the ball is
one that begins with both robots' centres over 0.15 m from the ball's, laid on the robot at
fault (both at fault: on each), counted in the report, the record and ``bench match``."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from pfnav.cli import app
from pfnav.errors import PfnavError
from pfnav.soccer.match import MatchConfig, MatchResult, play
from pfnav.soccer.physics import AWAY_FROM_BALL_M, Physics
from pfnav.soccer.record import read_record, write_record

#: Robots parked far from the scripted ones and from each other.
PARKED = [(0.2, 0.2, 0.0), (0.2, 1.1, 0.0), (0.4, 1.1, 0.0), (1.3, 0.2, 0.0),
          (1.3, 1.1, 0.0), (1.1, 1.1, 0.0)]


def _touch(first: int, second: int, ball, both: bool = False) -> Physics:
    """Robot ``first`` at (0.5, 0.65) drives into ``second`` standing at (0.7, 0.65) (with
    ``both``, the second drives at the first as fast), the ball put at ``ball``."""
    poses = list(PARKED)
    poses[first], poses[second] = (0.5, 0.65, 0.0), (0.7, 0.65, np.pi)
    p = Physics()
    p.place(np.array(poses), ball)
    commands = [(0.0, 0.0)] * 6
    commands[first] = (0.8, 0.8)
    if both:
        commands[second] = (0.8, 0.8)
    for _ in range(40):
        p.step(commands)
    return p


def _result(contacts) -> MatchResult:
    return MatchResult(MatchConfig(seconds=60.0), [0, 0], [], [], contacts, [0.0] * 6, 0.0)


def test_a_touch_far_from_the_ball_is_caused_away_by_the_robot_at_fault():
    p = _touch(0, 3, (1.0, 1.2))
    assert len(p.contacts) == 1
    _, a, b, fault, away = p.contacts[0]
    assert {a, b} == {0, 3} and fault == 0 and away is True
    r = _result(p.contacts)
    assert (r.caused_away(0), r.caused_away(1)) == (1, 0)
    rep = r.report()["contacts"]
    assert (rep["away_from_ball"], rep["blue_caused_away"], rep["yellow_caused_away"]) \
        == (1, 1, 0)


def test_a_touch_with_the_ball_beside_one_robot_is_not_away_from_it():
    # The ball 8 cm from the standing robot's centre, clear of the other's path: only one
    # robot is beyond AWAY_FROM_BALL_M, and "away" asks both to be.
    p = _touch(0, 3, (0.66, 0.72))
    assert len(p.contacts) == 1
    assert p.contacts[0][3] == 0 and p.contacts[0][4] is False
    r = _result(p.contacts)
    assert r.caused(0) == 1 and r.caused_away(0) == 0
    assert r.report()["contacts"]["away_from_ball"] == 0


def test_the_threshold_is_the_issues_centre_to_centre():
    assert AWAY_FROM_BALL_M == 0.15


def test_a_touch_both_at_fault_away_from_the_ball_counts_for_each_team():
    p = _touch(0, 3, (1.0, 1.2), both=True)
    assert p.contacts and p.contacts[0][3] == -1 and p.contacts[0][4] is True
    r = _result(p.contacts[:1])
    assert (r.caused_away(0), r.caused_away(1)) == (1, 1)
    rep = r.report()["contacts"]
    assert rep["away_from_ball"] == 1 and rep["both_at_fault"] == 1


def test_hand_built_contacts_count_away_by_their_flag():
    # blue 0 into yellow 4 away; yellow 5 into blue 1 at the ball; 0 and 3 both, away.
    r = _result([(1, 0, 4, 0, True), (2, 5, 1, 5, False), (3, 0, 3, -1, True)])
    assert (r.caused(0), r.caused(1)) == (2, 2)
    assert (r.caused_away(0), r.caused_away(1)) == (2, 1)


# -- the record --------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def rough():
    """Chasers against chasers, 3 s: contacts, some of them away from the ball."""
    return play(MatchConfig(seconds=3.0, seed=1, blue="chaser", yellow="chaser"))


def test_a_match_counts_its_touches_away_from_the_ball(rough):
    rep = rough.report()["contacts"]
    assert rep["away_from_ball"] == sum(1 for c in rough.contacts if c[4])
    assert 0 < rep["away_from_ball"] < rep["total"]  # some near the ball, some not
    assert rep["blue_caused_away"] <= rep["blue_caused"]
    assert rep["yellow_caused_away"] <= rep["yellow_caused"]
    assert "away from the ball: " in rough.summary()


def test_the_record_round_trips_the_count_away_from_the_ball(rough, tmp_path):
    rec = read_record(write_record(rough, tmp_path / "m.jsonl"))
    assert rec.report["contacts"]["away_from_ball"] == rough.report()["contacts"][
        "away_from_ball"]
    assert rec.report == rough.report(timing=False)


def _edited(rough, tmp_path, edit) -> str:
    lines = write_record(rough, tmp_path / "m.jsonl").read_text().splitlines()
    rep = json.loads(lines[-1])
    edit(rep["report"]["contacts"])
    path = tmp_path / "edited.jsonl"
    path.write_text("\n".join(lines[:-1] + [json.dumps(rep)]) + "\n")
    return str(path)


def test_an_older_record_without_the_count_loads_and_prints_without_it(rough, tmp_path):
    def drop(contacts):
        for key in ("away_from_ball", "blue_caused_away", "yellow_caused_away"):
            del contacts[key]
    path = _edited(rough, tmp_path, drop)
    assert "away_from_ball" not in read_record(path).report["contacts"]
    r = CliRunner().invoke(app, ["replay", path])
    assert r.exit_code == 0, r.output
    assert "robot contacts: " in r.stdout and "away from the ball" not in r.stdout


@pytest.mark.parametrize("edit,words", [
    (lambda c: c.pop("yellow_caused_away"), "contacts.yellow_caused_away: missing"),
    (lambda c: c.update(away_from_ball=c["total"] + 1), "more than the"),
    (lambda c: c.update(blue_caused_away=c["away_from_ball"] + 1), "blue_caused_away"),
    (lambda c: c.update(away_from_ball=-1), "expected a whole number"),
    (lambda c: c.update(blue_caused_away=True), "expected a whole number"),
])
def test_a_record_with_a_bad_count_away_from_the_ball_is_refused(rough, tmp_path, edit,
                                                                  words):
    with pytest.raises(PfnavError, match=words):
        read_record(_edited(rough, tmp_path, edit))


def test_bench_match_counts_the_touches_away_from_the_ball():
    from pfnav.bench.match import match_row, summarise

    row = match_row((0, 1, 3.0, "chaser", "chaser", {}))
    assert row["a_away"] + row["b_away"] > 0
    assert row["a_away_per_min"] == pytest.approx(row["a_away"] * 20.0)
    s = summarise([row, row], a="chaser", b="chaser", n=2, seed=1, seconds=3.0)
    assert (s["a_away"], s["b_away"]) == (2 * row["a_away"], 2 * row["b_away"])
    assert s["b_away_per_min"] == pytest.approx(row["b_away_per_min"])
