"""The league's fouls in a match (issue 30 item 3): each team placed at every restart,
legally; the referee's default for a missing or illegal placement, its goalkeeper's place
to the robot longest in the goal area; the same seed the same match, fouls and all."""

import math

import pytest

from pfnav.soccer import placement
from pfnav.soccer.field import CENTRE, LENGTH, WIDTH, mirror_poses
from pfnav.soccer.match import Game, MatchConfig, play
from pfnav.soccer.strategy import STRATEGIES, Idle, strategy

#: Blue's keeper and one more in their area with the ball: a penalty kick at 3 s.
CROWDED = ([(0.05, 0.65, 0.0), (0.1, 0.8, 0.0), (0.7, 1.1, 0.0), (1.2, 1.1, 0.0),
            (1.1, 0.2, 0.0), (0.9, 1.1, 0.0)], (0.08, 0.55))


def _restarts(monkeypatch):
    """Every placement a match makes: (foul, ours for the left side, left's three poses in
    its view, right's in its view, the ball in each view)."""
    seen = []
    put_down = Game._restart

    def restart(self, places, ball):
        foul, team = self.last_restart
        left_ours = team == self.left_team
        right_ours = team == 1 - self.left_team
        seen.append((foul, left_ours, list(places[:3]), ball, right_ours,
                     mirror_poses(places[3:]), (LENGTH - ball[0], WIDTH - ball[1])))
        put_down(self, places, ball)

    monkeypatch.setattr(Game, "_restart", restart)
    return seen


@pytest.mark.parametrize("config,start", [
    (dict(seconds=30.0, seed=4, blue="pfnav", yellow="chaser"), None),
    (dict(seconds=30.0, seed=1, blue="chaser", yellow="univector"), None),
    (dict(seconds=3.5, blue="idle", yellow="chaser"), CROWDED),
    (dict(seconds=3.5, blue="pfnav", yellow="univector", blue_left=False),
     (mirror_poses(CROWDED[0][3:]) + mirror_poses(CROWDED[0][:3]),
      (LENGTH - CROWDED[1][0], WIDTH - CROWDED[1][1]))),
    (dict(seconds=4.0, seed=2, blue="pfnav", yellow="pfnav", periods=2), None),
])
def test_every_placement_in_a_match_is_legal(monkeypatch, config, start):
    seen = _restarts(monkeypatch)
    play(MatchConfig(**config), record=False, start=start)
    fouls = {s[0] for s in seen}
    assert "KICKOFF" in fouls or start is not None
    for foul, left_ours, left, ball, right_ours, right, right_ball in seen:
        assert placement.check(left, foul, left_ours, ball) is None, (foul, left, ball)
        assert placement.check(right, foul, right_ours, right_ball) is None, (foul, right)


def test_two_defenders_in_the_area_give_a_penalty_placed_on_the_mark(monkeypatch):
    seen = _restarts(monkeypatch)
    r = play(MatchConfig(seconds=3.5, blue="idle", yellow="idle"), start=CROWDED)
    assert r.fouls == [(pytest.approx(3.0, abs=0.02), "penalty-kick", "yellow")]
    assert r.report()["fouls_committed"] == {"blue": 1, "yellow": 0}
    foul, left_ours, left, ball, right_ours, right, _ = seen[-1]
    assert foul == "PENALTY_KICK" and right_ours and not left_ours
    assert ball == pytest.approx((CENTRE[0] - 0.375, CENTRE[1]))  # before blue's goal
    assert sum(placement._in_area(x, y, own=True) for x, y, _ in left) == 1


def test_the_default_puts_the_goalkeeper_on_the_robot_longest_in_its_area():
    # Blue's robot 2 stands in its area; the ball sticks far away: a free ball at 5 s.
    poses = [(0.6, 1.1, 0.0), (0.7, 1.1, 0.0), (0.05, 0.65, 0.0), (1.2, 1.1, 0.0),
             (1.1, 1.1, 0.0), (0.9, 1.1, 0.0)]
    game = Game(MatchConfig(seconds=5.5, blue="idle", yellow="idle"), start=(poses, (0.3, 0.3)))
    while not game.fouls:
        game.settle(game.tick())
    assert game.fouls[0][1] == "free-ball"
    assert game.poses[2][:2] == pytest.approx((0.075, 0.65), abs=0.011)  # home, jittered
    assert math.dist(game.poses[0][:2], (0.175, 0.25)) < 0.02  # the nearer: beside the ball


@strategy("test-placer")
class Placer(Idle):
    """Idle, with a placement given from outside."""

    given: object = None

    def placement(self, foul, ours, ball):
        """What the test gave."""
        return type(self).given


def test_a_legal_placement_is_taken_and_an_illegal_one_replaced(monkeypatch):
    legal = [(0.1, 0.65, 0.0), (0.5, 0.3, 0.0), (0.5, 1.0, 0.0)]
    monkeypatch.setattr(Placer, "given", legal)
    game = Game(MatchConfig(seconds=1.0, blue="test-placer", yellow="idle"))
    for got, want in zip(game.poses[:3], legal):
        assert got[:2] == pytest.approx(want[:2], abs=0.011)
    for bad in ([(0.1, 0.65, 0.0), (0.12, 0.65, 0.0), (0.5, 1.0, 0.0)],  # overlapping
                [(0.1, 0.65, 0.0), (0.1, 0.8, 0.0), (0.5, 1.0, 0.0)],    # two in the area
                [(0.9, 0.65, 0.0), (0.5, 0.3, 0.0), (0.5, 1.0, 0.0)],    # on their half
                [(0.1, 0.65, 0.0), (math.nan, 0.3, 0.0), (0.5, 1.0, 0.0)],
                "three poses", None):
        monkeypatch.setattr(Placer, "given", bad)
        game = Game(MatchConfig(seconds=1.0, blue="test-placer", yellow="idle"))
        assert game.poses[0][:2] == pytest.approx((0.075, 0.65), abs=0.011)  # the default
        assert game.poses[2][:2] == pytest.approx((0.65, 0.65), abs=0.011)  # the kicker


def test_the_same_seed_gives_the_same_match_with_fouls():
    # pfnav's attack before its charge (issue 30): this seed's match has both fouls.
    config = MatchConfig(seconds=30.0, seed=4, blue="pfnav[charge=0,contest=0]",
                         yellow="chaser")
    a, b = play(config), play(config)
    assert {f[1] for f in a.fouls} == {"free-ball", "goal-kick"}
    assert a.fouls == b.fouls and a.report(timing=False) == b.report(timing=False)
    for name in ("times", "poses", "balls", "wheels", "scores"):
        assert (getattr(a.ticks, name) == getattr(b.ticks, name)).all()


def test_the_test_strategy_is_registered_once():
    assert STRATEGIES["test-placer"] is Placer
