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


def test_the_free_ball_fires_after_ten_seconds_of_a_stuck_ball_and_not_before():
    r = ref.Referee(rate_hz=60.0)
    calls = [r.judge((0.3, 0.3), (0.05, 0.0)) for _ in range(600)]
    assert calls[:599] == [None] * 599 and calls[599] == ref.FREE_BALL
    r.restart()
    assert r.judge((0.3, 0.3), (0.0, 0.0)) is None


def test_a_moving_ball_restarts_the_stuck_clock():
    r = ref.Referee(rate_hz=60.0)
    for k in range(1200):
        speed = 0.5 if k % 500 == 0 else 0.0
        assert r.judge((0.3, 0.3), (speed, 0.0)) is None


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
