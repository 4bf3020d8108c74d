import math
import zlib

import pytest

from pfnav.errors import PfnavError
from pfnav.soccer.field import BALL_RADIUS, LENGTH, WIDTH
from pfnav.soccer.match import Game, MatchConfig, TickRecord, _frame, play
from pfnav.soccer.record import write_record

AWAY = [(0.3, 1.15, 0.0), (0.5, 1.15, 0.0), (0.7, 1.15, 0.0),
        (1.2, 0.15, 0.0), (1.0, 0.15, 0.0), (0.8, 0.15, 0.0)]


def test_the_attacker_meets_the_ball_facing_the_opponent_goal_and_scores():
    # Blue's attacker off to the side of the ball; yellow stands still, out of the way.
    poses = [(0.9, 0.35, 1.2), (0.2, 0.65, 0.0), (0.05, 0.65, math.pi / 2),
             (1.4, 1.15, 0.0), (1.2, 1.15, 0.0), (1.0, 1.15, 0.0)]
    r = play(MatchConfig(seconds=4.0, blue="pfnav", yellow="idle"), start=(poses, (1.05, 0.55)))
    assert r.goals and r.goals[0][1] == "blue" and r.goals[0][0] < 3.0
    # The first touch: the tick the ball starts to move, the attacker's body on it.
    first = next(i for i, (_, _, b, _, _) in enumerate(r.ticks)
                 if math.hypot(b[0] - 1.05, b[1] - 0.55) > 1e-3)
    _, p, b, _, _ = r.ticks[first]
    assert math.hypot(p[0][0] - b[0], p[0][1] - b[1]) < 0.0375 * math.sqrt(2) + BALL_RADIUS + 0.005
    to_goal = math.atan2(0.5 * WIDTH - b[1], LENGTH - b[0])
    off = abs(math.sin(p[0][2] - to_goal))  # either face
    assert off < math.sin(math.radians(20))


def test_the_attacker_does_not_rock_short_of_the_ball():
    # A start where the strike began facing away from the ball and ended as the robot
    # turned: the strike and the approach took turns, and the attacker drove back and
    # forth short of the ball (12 reversals, the first touch at 2.9 s, the goal at 3.8 s).
    poses = [(0.939, 0.33, 1.117), (0.2, 0.65, 0.0), (0.05, 0.65, math.pi / 2),
             (1.4, 1.15, 0.0), (1.2, 1.15, 0.0), (1.0, 1.15, 0.0)]
    r = play(MatchConfig(seconds=4.0, blue="pfnav", yellow="idle"),
             start=(poses, (1.017, 0.515)))
    first = next(i for i, (_, _, b, _, _) in enumerate(r.ticks)
                 if math.hypot(b[0] - 1.017, b[1] - 0.515) > 1e-3)
    ways = [math.copysign(1.0, c[0][0] + c[0][1]) for _, _, _, c, _ in r.ticks[:first]
            if abs(c[0][0] + c[0][1]) > 0.2]  # driving forward or back, not turning
    assert sum(1 for a, b in zip(ways, ways[1:]) if a != b) <= 1
    assert first < 60  # within a second
    assert r.goals and r.goals[0][1] == "blue" and r.goals[0][0] < 2.0


def test_a_ball_in_a_goal_scores_for_the_other_end_and_the_conceding_side_kicks_off():
    r = play(MatchConfig(seconds=2.0, blue="idle", yellow="idle"),
             start=(AWAY, (0.15, 0.65), (-1.5, 0.0)))
    assert r.score == [0, 1] and r.goals[0][1] == "yellow"
    t = r.goals[0][0]
    after = next(tick for tick in r.ticks if tick[0] > t + 1e-9)
    assert after[2] == pytest.approx((0.75, 0.65), abs=1e-3)  # the ball on the centre mark
    assert after[1][2][0] == pytest.approx(0.65, abs=0.02)  # blue's attacker nearer it
    # The other end: blue defends the right, so the same ball is blue's goal.
    r = play(MatchConfig(seconds=2.0, blue="idle", yellow="idle", blue_left=False),
             start=(AWAY, (0.15, 0.65), (-1.5, 0.0)))
    assert r.score == [1, 0]


def test_a_ball_off_target_is_no_goal():
    r = play(MatchConfig(seconds=2.0, blue="idle", yellow="idle"),
             start=(AWAY, (0.15, 0.3), (-1.5, 0.0)))
    assert r.score == [0, 0]


def test_the_free_ball_rule_fires_in_a_match():
    r = play(MatchConfig(seconds=5.5, blue="idle", yellow="idle"), start=(AWAY, (0.3, 0.3)))
    assert len(r.free_balls) == 1 and r.free_balls[0] == pytest.approx(5.0, abs=0.02)
    assert r.fouls == [(r.free_balls[0], "free-ball", "")]
    t = r.free_balls[0]
    after = next(tick for tick in r.ticks if tick[0] > t + 1e-9)
    assert after[2] == pytest.approx((0.375, 0.25), abs=1e-3)
    assert r.ball_stuck_s == pytest.approx(5.5, abs=0.05)


def test_two_periods_change_ends_and_kick_off_again_at_half_time():
    r = play(MatchConfig(seconds=4.0, blue="chaser", yellow="chaser", periods=2), record=True)
    half = r.ticks[len(r.ticks) // 2]  # the first tick of the second half
    assert half[2] == pytest.approx((0.75, 0.65), abs=1e-3)
    assert all(p[0] > 0.75 for p in half[1][:3])  # blue on the right now
    assert half[1][5][0] == pytest.approx(0.65, abs=0.02)  # yellow kicks off the second


def test_after_half_time_the_goal_at_x_0_is_yellows_and_scores_for_blue():
    game = Game(MatchConfig(seconds=2.0, blue="idle", yellow="idle", periods=2))
    while game.ticks < game.config.ticks // 2:
        game.settle(game.tick())
    game.physics.place(game.physics.state()[0], (0.15, 0.5), (-1.5, 0.0))  # past the keeper
    game.poses, game.ball, game.ball_velocity = game.physics.state()
    for _ in range(30):
        game.settle(game.tick())
    assert game.score == [1, 0] and game.goals[0][1] == "blue"


def test_the_same_seed_gives_the_same_record_byte_for_byte(tmp_path):
    c = MatchConfig(seconds=5.0, seed=7, blue="pfnav", yellow="chaser", noise_m=0.002,
                    delay_ticks=2)
    a = write_record(play(c), tmp_path / "a.jsonl").read_bytes()
    b = write_record(play(c), tmp_path / "b.jsonl").read_bytes()
    assert a == b
    other = MatchConfig(seconds=5.0, seed=8, blue="pfnav", yellow="chaser", noise_m=0.002,
                        delay_ticks=2)
    assert write_record(play(other), tmp_path / "c.jsonl").read_bytes() != a


def test_the_team_on_the_right_sees_the_field_turned_half_round():
    poses = [(0.1 * k + 0.1, 0.2, 0.0) for k in range(6)]
    speeds = [(0.1, 0.2)] * 6
    right = _frame(1.0, poses, (1.0, 0.3), speeds, (0.5, 0.0), [2, 1], team=1, left=False)
    assert right.own[0][:2] == pytest.approx((1.5 - 0.4, 1.3 - 0.2))
    assert right.own[0][2] == pytest.approx(math.pi)
    assert right.ball == pytest.approx((0.5, 1.0)) and right.ball_velocity == (-0.5, -0.0)
    assert right.own_velocities[0] == (-0.1, -0.2) and right.score == (1, 2)
    left = _frame(1.0, poses, (1.0, 0.3), speeds, (0.5, 0.0), [2, 1], team=0, left=True)
    assert left.own == poses[:3] and left.score == (2, 1)


def test_the_report_counts_what_happened():
    r = play(MatchConfig(seconds=10.0, blue="pfnav", yellow="chaser", seed=3))
    rep = r.report()
    assert rep["score"] == {"blue": r.score[0], "yellow": r.score[1]}
    assert rep["contacts"]["total"] == len(r.contacts) > 0
    assert rep["contacts"]["yellow_caused"] > rep["contacts"]["blue_caused"]
    assert all(d > 0.5 for d in rep["distance_m"].values())
    assert rep["real_time_factor"] > 1.0 and "wall_s" not in r.report(timing=False)
    assert "blue (pfnav)" in r.summary()


@pytest.mark.parametrize("kwargs,key", [
    ({"seconds": -1.0}, "seconds"), ({"seconds": math.nan}, "seconds"),
    ({"seconds": 1e9}, "seconds"), ({"noise_m": -0.1}, "noise_m"),
    ({"delay_ticks": 1.5}, "delay_ticks"), ({"periods": 3}, "periods"),
    ({"seed": -1}, "seed"), ({"blue": 3}, "blue"),
])
def test_a_bad_config_is_one_line_naming_the_key(kwargs, key):
    with pytest.raises(PfnavError) as info:
        MatchConfig(**kwargs)
    assert info.value.key == key and "\n" not in str(info.value)


def test_a_strategy_giving_the_wrong_number_of_commands_is_an_error(tmp_path, monkeypatch):
    (tmp_path / "twobots.py").write_text(
        "class Two:\n"
        "    def __init__(self, rate_hz=60.0, robot=None): pass\n"
        "    def reset(self): pass\n"
        "    def act(self, frame): return [(0.0, 0.0)] * 2\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(PfnavError, match="2 commands for 3 robots"):
        play(MatchConfig(seconds=1.0, blue="twobots:Two"))


BAD_STRATEGY = (
    "import math\n"
    "class Bad:\n"
    "    def __init__(self, rate_hz=60.0, robot=None): pass\n"
    "    def reset(self): pass\n"
    "    def act(self, frame): return {ret}\n")


@pytest.mark.parametrize("ret,found", [
    ("[(0.1, 0.1), (math.nan, 0.2), (0.0, 0.0)]", "robot blue1 the wheel speeds (nan, 0.2)"),
    ("[(0.1, 0.1), (0.0, 0.0), (0.3, math.inf)]", "robot blue2 the wheel speeds (0.3, inf)"),
    ("[(0.1, 0.1), (0.0, 0.0), ('a', 0.0)]", "robot blue2 the wheel speeds ('a', 0.0)"),
    ("[(0.1,), (0.0, 0.0), (0.0, 0.0)]", "robot blue0 the wheel speeds (0.1,)"),
    ("[(0.1, 0.1, 0.1)] * 3", "robot blue0 the wheel speeds (0.1, 0.1, 0.1)"),
    ("'abc'", "act() returned 'abc' for 3 robots"),
    ("None", "act() returned None for 3 robots"),
    ("[(0.0, 0.0)] * 2", "act() returned 2 commands for 3 robots"),
    ("[None, None, None]", "robot blue0 the wheel speeds None"),
])
def test_a_strategy_giving_bad_wheel_speeds_is_one_line_naming_it_and_the_robot(
        tmp_path, monkeypatch, ret, found):
    name = f"badwheels{zlib.crc32(ret.encode())}"  # a module of its own for each case
    (tmp_path / f"{name}.py").write_text(BAD_STRATEGY.format(ret=ret))
    monkeypatch.syspath_prepend(str(tmp_path))
    game = Game(MatchConfig(seconds=1.0, blue=f"{name}:Bad"))
    before = game.physics.state()
    with pytest.raises(PfnavError) as info:
        game.tick()
    message = str(info.value)
    assert "\n" not in message and info.value.key == "blue"
    assert f"the strategy '{name}:Bad'" in message and found in message, message
    assert game.physics.state() == before  # nothing reached the physics


def test_a_strategy_giving_nan_wheel_speeds_stops_pfnav_match_with_exit_2(tmp_path,
                                                                          monkeypatch):
    from typer.testing import CliRunner

    from pfnav.cli import app

    (tmp_path / "nanwheels.py").write_text(BAD_STRATEGY.format(ret="[(math.nan,) * 2] * 3"))
    monkeypatch.syspath_prepend(str(tmp_path))
    r = CliRunner().invoke(app, ["match", "--seconds", "1", "--yellow", "nanwheels:Bad"])
    assert r.exit_code == 2, r.output
    assert r.stdout == "" and r.stderr.count("\n") == 1
    assert "yellow: the strategy 'nanwheels:Bad': act() gave robot yellow0" in r.stderr


def test_numpy_wheel_speeds_are_taken_as_plain_floats(tmp_path, monkeypatch):
    (tmp_path / "arraywheels.py").write_text(
        "import numpy as np\n" + BAD_STRATEGY.format(ret="np.full((3, 2), 0.2)"))
    monkeypatch.syspath_prepend(str(tmp_path))
    game = Game(MatchConfig(seconds=1.0, blue="arraywheels:Bad"))
    game.tick()
    assert game.commands[:3] == [(0.2, 0.2)] * 3
    assert all(type(v) is float for c in game.commands for v in c)


def test_the_tick_record_keeps_a_few_hundred_bytes_a_tick():
    r = play(MatchConfig(seconds=2.0, blue="pfnav", yellow="chaser", seed=1))
    assert isinstance(r.ticks, TickRecord) and len(r.ticks) == r.config.ticks == 120
    # Arrays of 280 bytes a tick, not Python tuples of floats (about 2 kB a tick).
    assert r.ticks.nbytes == 280 * 120
    t, poses, ball, wheels, score = r.ticks[-1]
    assert t == pytest.approx(2.0) and len(poses) == 6 and len(wheels) == 6
    assert all(type(v) is float for p in poses for v in p) and score == tuple(r.score)
    assert r.ticks[:2] == [r.ticks[0], r.ticks[1]] and list(r.ticks)[57] == r.ticks[57]
    assert len(play(MatchConfig(seconds=1.0), record=False).ticks) == 0


def test_a_match_of_more_ticks_than_an_hour_at_60_hz_is_refused_before_it_starts():
    with pytest.raises(PfnavError, match=r"219,600 ticks; a match may have at most 216,000") as info:
        Game(MatchConfig(seconds=3600.0, rate_hz=61.0))
    assert info.value.key == "seconds"
    Game(MatchConfig(seconds=3600.0, rate_hz=60.0))  # the longest the CLI plays
