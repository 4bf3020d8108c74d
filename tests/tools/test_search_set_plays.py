"""tools/search_set_plays.py: the set plays' search runs end to end, scores the shipped
plays in the same run, tries a candidate through Roles's public attributes, and refuses bad
arguments in one line."""

import json
import math

import pytest
from toolkit import ROOT, TOOLS, load, numbers
from toolkit import run as run_tool

from pfnav.soccer.match import Game, MatchConfig
from pfnav.soccer.referee import free_ball, kick_off
from pfnav.soccer.roles import FREE_BALL_PLAY, KICK_OFF_PLAY
from pfnav.soccer.teams import make


def test_a_tiny_search_runs_end_to_end_and_scores_the_shipped_plays(tmp_path):
    out = tmp_path / "plays.json"
    run = run_tool("search_set_plays.py", "--budget", "2", "--restarts", "2",
         "--fresh", "2", "--top", "1", "--seconds", "1", "--cut-step", "10",
         "--json", str(out))
    assert run.returncode == 0, run.stderr
    assert "shipped KICK_OFF_PLAY" in run.stdout and "shipped FREE_BALL_PLAY" in run.stdout
    assert "open play" in run.stdout and "KICK_OFF_PLAY = (" in run.stdout
    result = json.loads(out.read_text())
    assert set(result) >= {"tool", "args", "plays", "fresh_seed", "wall_s"}
    assert set(result["plays"]) == {"kickoff", "free_ball"}
    for play, shipped in (("kickoff", KICK_OFF_PLAY), ("free_ball", FREE_BALL_PLAY)):
        r = result["plays"][play]
        assert set(r) >= {"candidates", "top", "shipped", "open_play", "cut", "found"}
        assert len(r["candidates"]) == 2 and len(r["top"]) == 1
        assert [tuple(p) for p in r["shipped"]["script"]] == list(shipped)
        assert r["shipped"]["restarts"] == 2 and r["shipped"]["fresh"]["restarts"] == 2
        assert r["open_play"]["script"] == []
        assert r["cut"][0]["kept"] and r["found"]["kept"]
        for row in r["candidates"]:
            first = row["script"][0]
            assert 5 <= first[2] <= 30 and all(abs(w) <= 1.2 for w in first[:2])
    assert all(math.isfinite(v) for v in numbers(result))


def test_the_plays_are_expanded_as_roles_expands_them():
    tool = load("search_set_plays")
    roles = make("pfnav")
    assert tool.per_tick(KICK_OFF_PLAY) == roles.kick_off_play
    assert tool.per_tick(FREE_BALL_PLAY) == roles.free_ball_play
    assert tool.per_tick(KICK_OFF_PLAY, 120.0) == make("pfnav", rate_hz=120.0).kick_off_play


def test_a_candidate_set_on_the_constructed_strategy_is_what_it_plays():
    tool = load("search_set_plays")
    script = ((0.5, -0.3, 2), (0.2, 0.9, 1))
    # Our kick-off: blue's attacker (robot 2) beside the ball runs the script, tick by tick.
    game = Game(MatchConfig(seconds=1.0), start=kick_off(left_kicks=True))
    tool.set_script(game.teams[0], "kickoff", script)
    played = []
    for _ in range(4):
        game.tick()
        played.append(game.commands[2])
    assert played[:3] == [(0.5, -0.3), (0.5, -0.3), (0.2, 0.9)] and played[3] != (0.2, 0.9)
    # A free ball on blue's right-hand mark (−y): the script mirrored, the wheels swapped.
    poses, ball = free_ball(kick_off(True)[0], (0.375, 0.25))
    game = Game(MatchConfig(seconds=1.0), start=(poses, ball))
    tool.set_script(game.teams[0], "free_ball", script)
    near = min(range(3), key=lambda k: math.dist(poses[k][:2], ball))
    game.tick()
    assert game.commands[near] == (-0.3, 0.5)


def test_the_tail_is_trimmed_phase_by_phase():
    tool = load("search_set_plays")
    script = ((1.0, 0.5, 5), (0.2, 0.4, 10))
    assert tool.trimmed(script, 0) == script
    assert tool.trimmed(script, 5) == ((1.0, 0.5, 5), (0.2, 0.4, 5))
    assert tool.trimmed(script, 10) == ((1.0, 0.5, 5),)
    assert tool.trimmed(script, 12) == ((1.0, 0.5, 3),)
    assert tool.trimmed(script, 15) is None


def test_random_scripts_stay_in_their_ranges_and_follow_the_seed():
    import random

    tool = load("search_set_plays")
    rng, again = random.Random(3), random.Random(3)
    a = [tool.random_script(rng, 1.2) for _ in range(50)]
    assert a == [tool.random_script(again, 1.2) for _ in range(50)]
    assert len(set(a)) == 50
    for s in a:
        assert 1 <= len(s) <= 2 and 5 <= s[0][2] <= 30 and all(1 <= p[2] <= 30 for p in s)
        assert all(abs(w) <= 1.2 and abs(round(w / 0.05) * 0.05 - w) < 1e-9
                   for p in s for w in p[:2])


@pytest.mark.parametrize("argv, says", [
    (["--budget", "0"], "--budget"),
    (["--seconds", "nan"], "--seconds"),
    (["--play", "penalty"], "--play"),
    (["--top", "5", "--budget", "2"], "--top"),
    (["--opponent", "nosuch"], "--opponent"),
    (["--json", "/nonexistent/folder/out.json"], "--json"),
    (["--json", "out.txt"], "--json"),
])
def test_a_bad_argument_is_one_line_and_exit_2(argv, says, capsys):
    tool = load("search_set_plays")
    with pytest.raises(SystemExit) as exit_:
        tool.main(argv)
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("search_set_plays: error:") and says in err


def test_tools_is_not_an_installed_package_and_mypy_checks_it():
    try:
        import tomllib
    except ImportError:  # Python 3.10
        import tomli as tomllib

    assert not (TOOLS / "__init__.py").exists()
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert config["tool"]["setuptools"]["packages"]["find"]["where"] == ["src"]
    assert "tools" in config["tool"]["mypy"]["files"]


@pytest.mark.parametrize("play, kind", [("kickoff", 0), ("free_ball", 2)])
def test_the_shipped_play_set_on_the_strategy_plays_as_the_package_does(play, kind):
    from pfnav.bench.restarts import places

    tool = load("search_set_plays")
    shipped = tool.PLAYS[play][2]

    def run(script, i):
        poses, ball, a_left = places(kind, i, 0)
        game = Game(MatchConfig(seconds=1.0, blue_left=a_left), start=(poses, ball))
        if script is not None:
            tool.set_script(game.teams[0], play, script)
        for _ in range(40):
            game.tick()
        return game.poses, game.ball

    for i in (0, 1, 2, 3):  # both ends, both marks
        assert run(shipped, i) == run(None, i)
    assert run((), 0) != run(None, 0)  # open play is another play
