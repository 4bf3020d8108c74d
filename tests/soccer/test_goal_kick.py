"""A goal kick's ball beside the goal area on its goalkeeper's side (VSSReferee's
``placeFrame``): the referee's own goalkeeper takes a side at random, the ball follows it;
a team that places its robot in its area on one side has the ball there."""

import pytest

from pfnav.soccer import placement
from pfnav.soccer.field import CENTRE
from pfnav.soccer.match import Game, MatchConfig
from pfnav.soccer.strategy import Idle, strategy

CY = CENTRE[1]
#: Two of yellow's robots in blue's goal area with the ball: blue's goal kick at 3 s.
SIEGE = ([(0.6, 1.1, 0.0), (0.7, 1.1, 0.0), (0.9, 1.1, 0.0), (0.05, 0.5, 0.0),
          (0.1, 0.8, 0.0), (1.2, 1.1, 0.0)], (0.08, 0.65))


def _goal_kick(config):
    """The match up to its first foul (it must be blue's goal kick): the game."""
    game = Game(config, start=SIEGE)
    while not game.fouls:
        game.settle(game.tick())
    assert game.fouls[0][1:] == ("goal-kick", "blue")
    return game


def test_the_referees_goalkeeper_takes_a_side_and_the_ball_follows_it():
    sides = []
    for seed in range(10):
        game = _goal_kick(MatchConfig(seconds=4.0, seed=seed, blue="idle", yellow="idle"))
        bx, by = game.ball
        upper = by > CY
        assert (bx, by) == pytest.approx(placement.goal_kick_ball(upper))
        keeper = game.poses[game.referee.goalkeeper(0)]
        assert placement.keeper_side([keeper]) is upper  # the goalkeeper on the ball's side
        sides.append(upper)
    assert set(sides) == {True, False}  # either side, as the coin falls


@strategy("test-goal-kicker")
class Kicker(Idle):
    """Idle; at its goal kick its goalkeeper goes on the side given from outside."""

    upper = True

    def placement(self, foul, ours, ball):
        """The goalkeeper in the goal area on the side given, the others outside."""
        if foul != "GOAL_KICK" or not ours:
            return None
        s = 1.0 if type(self).upper else -1.0
        return [(0.075, CY + s * 0.2, 0.0), (0.45, CY + s * 0.3, 0.0),
                (0.35, CY - s * 0.3, 0.0)]


@pytest.mark.parametrize("upper", [True, False])
def test_a_teams_goalkeeper_placed_on_a_side_has_the_ball_there(monkeypatch, upper):
    monkeypatch.setattr(Kicker, "upper", upper)
    for seed in range(4):  # whichever side the coin gives
        game = _goal_kick(MatchConfig(seconds=4.0, seed=seed, blue="test-goal-kicker",
                                      yellow="idle"))
        assert game.ball == pytest.approx(placement.goal_kick_ball(upper))
        assert game.poses[0][:2] == pytest.approx((0.075, CY + (0.2 if upper else -0.2)),
                                                  abs=0.011)  # its own place, jittered


def test_the_default_goal_kick_placement_stands_on_the_balls_side():
    for upper in (True, False):
        ball = placement.goal_kick_ball(upper)
        poses = placement.default("GOAL_KICK", True, ball)
        assert placement.keeper_side(poses) is upper
        assert placement.check(poses, "GOAL_KICK", True, ball) is None
    assert placement.keeper_side([(0.5, CY, 0.0)] * 3) is None
