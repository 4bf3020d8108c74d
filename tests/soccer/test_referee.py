import itertools
import math

import pytest

from pfnav.soccer import referee as ref
from pfnav.soccer.field import BALL_RADIUS, LENGTH, inside


@pytest.mark.parametrize("x,y,call", [
    (-BALL_RADIUS - 1e-4, 0.65, ref.GOAL_LEFT),    # wholly over the line
    (-BALL_RADIUS + 1e-4, 0.65, None),             # still touching it
    (0.0, 0.65, None),                             # on the line
    (-0.05, 0.44, None),                           # beside the post: off target
    (LENGTH + BALL_RADIUS + 1e-4, 0.84, ref.GOAL_RIGHT),
    (LENGTH + 0.01, 0.65, None),
    (0.75, 0.65, None),
])
def test_a_goal_is_the_ball_wholly_across_the_line_between_the_posts(x, y, call):
    assert ref.crossed(x, y) == call


#: Six robots far from both goal areas and from the ball at (0.3, 0.3) (blue's first).
AWAY = [(0.6, 1.1, 0.0), (0.7, 1.1, 0.0), (0.8, 1.1, 0.0), (0.6, 0.9, 0.0), (0.7, 0.9, 0.0),
        (0.8, 0.9, 0.0)]


def test_the_free_ball_fires_after_five_seconds_of_a_stuck_ball_and_not_before():
    r = ref.Referee(rate_hz=60.0)
    calls = [r.judge((0.3, 0.3), (0.05, 0.0), AWAY) for _ in range(300)]
    assert calls[:299] == [None] * 299 and calls[299] == ref.FREE_BALL  # 4.98 s: nothing
    assert r.kicker == -1
    r.restart()
    assert r.judge((0.3, 0.3), (0.0, 0.0), AWAY) is None


def test_a_moving_ball_restarts_the_stuck_clock():
    r = ref.Referee(rate_hz=60.0)
    for k in range(1200):
        speed = 0.5 if k % 250 == 0 else 0.0
        assert r.judge((0.3, 0.3), (speed, 0.0), AWAY) is None


def _judge(r, ball, poses, ticks, speed=0.5):
    """The calls of ``ticks`` ticks of the same scene, the ball moving at ``speed``."""
    return [r.judge(ball, (speed, 0.0), poses) for _ in range(ticks)]


def _with(poses, **at):
    out = list(poses)
    for k, p in at.items():
        out[int(k[1:])] = p
    return out


IN_LEFT = (0.08, 0.6)  # the ball in the left goal area (blue's, blue on the left)


def test_two_defenders_in_their_area_with_the_ball_for_three_seconds_is_a_penalty():
    poses = _with(AWAY, r0=(0.05, 0.65, 0.0), r1=(0.1, 0.8, 0.0))  # blue's keeper and one
    calls = _judge(ref.Referee(), IN_LEFT, poses, 180)
    assert calls[:179] == [None] * 179 and calls[179] == ref.PENALTY_KICK


def test_the_penalty_goes_to_the_other_side_and_the_goalkeeper_counts():
    r = ref.Referee()
    poses = _with(AWAY, r0=(0.05, 0.65, 0.0), r1=(0.1, 0.8, 0.0))
    assert _judge(r, IN_LEFT, poses, 180)[-1] == ref.PENALTY_KICK and r.kicker == 1
    assert r.goalkeeper(0) == 0  # robot 0 and 1 tie at 180 ticks: the lower number


def test_one_defender_in_the_area_is_no_foul():
    poses = _with(AWAY, r0=(0.05, 0.65, 0.0))
    assert set(_judge(ref.Referee(), IN_LEFT, poses, 600)) == {None}


def test_two_defenders_without_the_ball_in_the_area_is_no_foul():
    poses = _with(AWAY, r0=(0.05, 0.65, 0.0), r1=(0.1, 0.8, 0.0))
    assert set(_judge(ref.Referee(), (0.3, 0.3), poses, 600)) == {None}


def test_two_attackers_in_the_opponents_area_for_three_seconds_is_a_goal_kick():
    r = ref.Referee()
    poses = _with(AWAY, r3=(0.05, 0.65, 0.0), r4=(0.1, 0.8, 0.0))  # yellow in blue's area
    calls = _judge(r, IN_LEFT, poses, 180)
    assert calls[:179] == [None] * 179 and calls[179] == ref.GOAL_KICK and r.kicker == 0


def test_one_attacker_in_the_opponents_area_is_no_foul():
    poses = _with(AWAY, r3=(0.05, 0.65, 0.0), r0=(0.1, 0.8, 0.0))  # one of each team
    assert set(_judge(ref.Referee(), IN_LEFT, poses, 600)) == {None}


def test_a_crowd_that_leaves_the_area_restarts_its_clock():
    r = ref.Referee()
    poses = _with(AWAY, r0=(0.05, 0.65, 0.0), r1=(0.1, 0.8, 0.0))
    for _ in range(4):
        assert set(_judge(r, IN_LEFT, poses, 170)) == {None}
        assert set(_judge(r, (0.3, 0.3), poses, 1)) == {None}


def test_after_the_swap_the_ends_change():
    r = ref.Referee()
    r.swap()  # blue (0-2) now defends the right end: its two robots on the left attack
    poses = _with(AWAY, r0=(0.05, 0.65, 0.0), r1=(0.1, 0.8, 0.0))
    assert _judge(r, IN_LEFT, poses, 180)[-1] == ref.GOAL_KICK and r.kicker == 0


def test_a_ball_stuck_in_a_goal_area_is_a_penalty_unless_both_teams_are_near():
    only_defender = _with(AWAY, r0=(0.05, 0.6, 0.0))  # 0.03 m from the ball
    r = ref.Referee()
    calls = _judge(r, IN_LEFT, only_defender, 300, speed=0.0)
    assert calls[:299] == [None] * 299 and calls[299] == ref.PENALTY_KICK and r.kicker == 1
    both = _with(only_defender, r3=(0.08, 0.7, 0.0))  # 0.1 m: within 1.5 robot lengths
    r = ref.Referee()
    assert _judge(r, IN_LEFT, both, 300, speed=0.0)[-1] == ref.FREE_BALL and r.kicker == -1
    beyond = _with(only_defender, r3=(0.08, 0.72, 0.0))  # 0.12 m: not near
    assert _judge(ref.Referee(), IN_LEFT, beyond, 300, speed=0.0)[-1] == ref.PENALTY_KICK


def test_the_ball_going_into_a_goal_area_restarts_the_stuck_clock():
    r = ref.Referee()
    assert set(_judge(r, (0.3, 0.3), AWAY, 200, speed=0.0)) == {None}
    calls = _judge(r, IN_LEFT, AWAY, 300, speed=0.0)
    assert calls[:299] == [None] * 299 and calls[299] == ref.PENALTY_KICK


def test_the_goalkeeper_is_the_robot_longest_in_its_own_area():
    r = ref.Referee()
    _judge(r, (0.3, 0.3), _with(AWAY, r2=(0.05, 0.65, 0.0)), 10)
    _judge(r, (0.3, 0.3), _with(AWAY, r1=(0.05, 0.65, 0.0)), 5)
    _judge(r, (0.3, 0.3), _with(AWAY, r4=(0.05, 0.65, 0.0)), 50)  # yellow's in blue's area
    assert r.goalkeeper(0) == 2 and r.goalkeeper(1) == 0


@pytest.mark.parametrize("x,y,area", [(0.149, 0.65, 0), (0.15, 0.65, -1), (0.1, 0.99, 0),
                                      (0.1, 1.0, -1), (-0.05, 0.65, 0), (1.36, 0.31, 1),
                                      (0.75, 0.65, -1)])
def test_the_goal_area_is_vssreferees(x, y, area):
    assert ref.area_of(x, y) == area


def _apart(poses, ball):
    for a, b in itertools.combinations(poses, 2):
        assert math.hypot(a[0] - b[0], a[1] - b[1]) > 0.11
    for p in poses:
        assert inside(p[0], p[1], margin=0.053)
        assert math.hypot(p[0] - ball[0], p[1] - ball[1]) > 0.06


@pytest.mark.parametrize("left_kicks", [True, False])
def test_kick_off_places_are_apart_and_the_kicker_is_nearer(left_kicks):
    poses, ball = ref.kick_off(left_kicks)
    _apart(poses, ball)
    assert ball == (0.75, 0.65)
    left_attacker, right_attacker = poses[2], poses[5]
    nearer = abs(left_attacker[0] - 0.75) < abs(right_attacker[0] - 0.75)
    assert nearer is left_kicks


@pytest.mark.parametrize("ball", [(0.2, 0.2), (1.3, 0.2), (0.3, 1.2), (1.4, 1.25)])
def test_free_ball_places_are_apart_and_on_the_quadrants_mark(ball):
    poses, _ = ref.kick_off(True)
    placed, spot = ref.free_ball(poses, ball)
    assert (spot[0] < 0.75) == (ball[0] < 0.75) and (spot[1] < 0.65) == (ball[1] < 0.65)
    assert abs(spot[0] - 0.75) == pytest.approx(0.375)
    assert abs(spot[1] - 0.65) == pytest.approx(0.4)
    _apart(placed, spot)


def test_the_reports_foul_kinds_are_the_referees():
    from pfnav.soccer.recordcheck import FOUL_KINDS

    assert tuple(ref.VSSREF_FOULS) == FOUL_KINDS
