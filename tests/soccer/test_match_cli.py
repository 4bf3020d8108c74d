import json
import math

import pytest
from typer.testing import CliRunner

from pfnav.bench.restarts import KINDS, places
from pfnav.cli import app

runner = CliRunner()


def run(*args):
    return runner.invoke(app, list(args))


def test_match_prints_the_score_and_report():
    r = run("match", "--seconds", "3", "--seed", "2")
    assert r.exit_code == 0, r.output
    assert "blue (pfnav)" in r.stdout and "yellow (chaser)" in r.stdout
    assert "robot contacts" in r.stdout and "real-time factor" in r.stdout


@pytest.mark.slow
def test_match_json_record_replay_and_gif(tmp_path):
    rec, gif = tmp_path / "m.jsonl", tmp_path / "m.gif"
    r = run("match", "--seconds", "2", "--json", "--record", str(rec), "--blue", "chaser",
            "--noise", "0.002", "--delay", "1")
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    for key in ("score", "goals", "free_balls", "contacts", "ball_stuck_s", "distance_m",
                "real_time_factor"):
        assert key in data
    assert data["blue"] == "chaser" and data["noise_m"] == 0.002
    r = run("replay", str(rec), "--gif", str(gif))
    assert r.exit_code == 0, r.output
    assert "120 ticks" in r.stdout and gif.read_bytes()[:6] == b"GIF89a"
    r = run("replay", str(rec), "--json")
    assert json.loads(r.stdout)["ticks"] == 120


@pytest.mark.parametrize("args,words", [
    (["match", "--seconds", "-1"], "--seconds: input should be greater than 0"),
    (["match", "--seconds", "nan"], "--seconds"),
    (["match", "--blue", "chasr"], "--blue: unknown strategy 'chasr'; did you mean 'chaser'"),
    (["match", "--yellow", "nope.nothing:Team"], "--yellow: cannot import module"),
    (["match", "--periods", "3"], "--periods"),
    (["match", "--noise", "-1"], "--noise: input should be greater than or equal to 0"),
    (["match", "--delay", "-1"], "--delay: input should be greater than or equal to 0"),
    (["bench", "match", "--delay", "61"], "--delay: input should be less than or equal"),
    (["bench", "match", "--noise", "nan"], "--noise"),
    (["bench", "restarts", "--noise", "-0.1"], "--noise: input should be greater"),
    (["bench", "match", "--blue", "pfnav[lead=0.5]"], "lead: expected a whole number"),
    (["match", "--record", "x.txt"], "--record: unknown file type"),
    (["match", "--gif", "no/such/folder/m.gif"], "does not exist"),
    (["replay", "no-such-file.jsonl"], "cannot read"),
    (["bench", "match", "--blue", "nobody"], "--blue: unknown strategy"),
    (["bench", "match", "--seconds", "0"], "--seconds"),
    (["bench", "restarts", "--blue", "nobody"], "--blue: unknown strategy"),
    (["bench", "restarts", "--seconds", "-1"], "--seconds"),
])
def test_bad_input_is_one_line_and_exit_2(args, words):
    r = run(*args)
    assert r.exit_code == 2, r.output
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and words in lines[0] and "Traceback" not in r.output


def test_bench_match_prints_its_table_and_json():
    r = run("bench", "match", "--n", "2", "--seconds", "2", "--json")
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    assert data["n"] == 2 and len(data["matches"]) == 2
    assert data["wins"] + data["draws"] + data["losses"] == 2
    assert [m["a_left"] for m in data["matches"]] == [True, False]  # ends swapped
    r = run("bench", "match", "--n", "1", "--seconds", "1")
    assert r.exit_code == 0 and "goal difference" in r.stdout


def test_bench_restarts_counts_who_scores_first_after_each_kind():
    r = run("bench", "restarts", "--n", "2", "--seconds", "3", "--json")
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    assert [k["kind"] for k in data["kinds"]] == list(KINDS)
    assert len(data["restarts"]) == 2 * len(KINDS) == 16
    for k in data["kinds"]:
        assert k["restarts"] == 2 and k["a_first"] + k["b_first"] + k["neither"] == 2
        rows = [x for x in data["restarts"] if x["kind"] == k["kind"]]
        assert sum(x["first"] == "A" for x in rows) == k["a_first"]
        assert all(x["t"] is None or 0.0 < x["t"] <= 3.0 for x in rows)
    r = run("bench", "restarts", "--n", "1", "--seconds", "1")
    assert r.exit_code == 0 and "A scores first" in r.stdout


def test_the_benches_play_through_the_camera_they_are_given(monkeypatch):
    import pfnav.bench.match as match_bench
    import pfnav.bench.restarts as restarts_bench
    from pfnav.soccer.match import Game, play

    seen = []

    def played(config, **kw):
        seen.append((config.noise_m, config.delay_ticks))
        return play(config, **kw)

    def game(config, **kw):
        seen.append((config.noise_m, config.delay_ticks))
        return Game(config, **kw)

    monkeypatch.setattr(match_bench, "play", played)
    monkeypatch.setattr(restarts_bench, "Game", game)
    r = run("bench", "match", "--n", "1", "--seconds", "1", "--noise", "0.002", "--delay",
            "3", "--json")
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    assert data["noise_m"] == 0.002 and data["delay_ticks"] == 3
    assert seen and set(seen) == {(0.002, 3)}  # the warm-up too
    seen.clear()
    r = run("bench", "restarts", "--n", "1", "--seconds", "1", "--delay", "2")
    assert r.exit_code == 0 and "camera" in r.stdout and "late" in r.stdout
    assert len(seen) == len(restarts_bench.KINDS) and set(seen) == {(0.0, 2)}
    r = run("bench", "match", "--n", "1", "--seconds", "1")
    assert r.exit_code == 0 and "late" not in r.stdout  # a perfect camera: not named


@pytest.mark.parametrize("kind", range(4))
def test_each_restart_is_the_referees_places_for_its_kind(kind):
    # A's kicker 0.1 m from the ball at its kick-off (B's 0.2 m), B's at B's; at a free ball
    # one of each 0.2 m beside it, on a mark in the half named; A at the left end in the
    # even restarts, and both sides of the field by turns.
    sides = set()
    for i in range(4):
        poses, ball, a_left = places(kind, i, seed=3)
        assert a_left == (i % 2 == 0)
        near_a, near_b = (min(math.dist(p[:2], ball) for p in team)
                          for team in (poses[:3], poses[3:]))
        if kind == 0:
            assert near_a == pytest.approx(0.1, abs=0.02) and near_b > 0.17
        elif kind == 1:
            assert near_b == pytest.approx(0.1, abs=0.02) and near_a > 0.17
        else:
            assert near_a == pytest.approx(0.2, abs=0.02) == near_b
            in_a_half = (ball[0] < 0.75) == a_left
            assert in_a_half == (kind == 2) and abs(abs(ball[0] - 0.75) - 0.375) < 1e-9
            sides.add(ball[1] > 0.65)
    assert kind < 2 or sides == {True, False}
    # Each is its own: seeded by (seed, kind, i), not by the order it is played in.
    assert places(kind, 1, seed=3) == places(kind, 1, seed=3) != places(kind, 1, seed=4)


def test_the_example_strategy_plays_by_module_and_class(monkeypatch):
    from pathlib import Path

    monkeypatch.syspath_prepend(str(Path(__file__).parents[2] / "examples"))
    r = run("match", "--seconds", "2", "--blue", "my_team:Swarm", "--json")
    assert r.exit_code == 0, r.output
    assert json.loads(r.stdout)["blue"] == "my_team:Swarm"
