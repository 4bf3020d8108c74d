"""The ``pfnav`` strategy's way out of a crowded goal area (``crowd_s``, ``soccer/crowd``):
two of a team in its own area with the ball there for 3 s is a penalty kick; past
``crowd_s`` of that, the field players in the area leave it, the goalkeeper stays."""

import math

import pytest

from pfnav.bench.match import match_seed
from pfnav.errors import PfnavError
from pfnav.soccer import crowd
from pfnav.soccer.assign import AREA_MARGIN, ATTACKER, DEFENDER, GOALKEEPER
from pfnav.soccer.field import AREA_DEPTH, in_goal_area
from pfnav.soccer.match import Game, MatchConfig
from pfnav.soccer.referee import PENALTY_KICK
from pfnav.soccer.roles import Roles
from pfnav.soccer.strategy import TeamFrame

STILL = [(0.0, 0.0)] * 3
AWAY = [(1.3, 0.3, math.pi), (1.3, 0.65, math.pi), (1.3, 1.0, math.pi)]


def frame(own, ball):
    return TeamFrame(0.0, list(own), list(AWAY), STILL, STILL, ball, (0.0, 0.0), (0, 0))


def test_a_crowd_is_the_ball_and_two_of_the_team_in_its_area():
    keeper, inside, outside = (0.04, 0.65, 1.57), (0.1, 0.45, 0.0), (0.5, 0.45, 0.0)
    assert crowd.crowded(frame([keeper, inside, outside], (0.1, 0.7)))
    assert not crowd.crowded(frame([keeper, outside, outside], (0.1, 0.7)))  # one
    assert not crowd.crowded(frame([keeper, inside, outside], (0.3, 0.7)))  # ball out


@pytest.mark.parametrize(("y", "place"), [
    (0.45, (AREA_DEPTH + AREA_MARGIN, 0.45)),
    (0.2, (AREA_DEPTH + AREA_MARGIN, 0.3)),  # kept level with the area's side
    (1.1, (AREA_DEPTH + AREA_MARGIN, 1.0)),
])
def test_the_way_out_is_the_areas_front(y, place):
    # Out of the front, away from the end wall: by the nearer side, a robot pinned there
    # by the ball and the opponents pressing it along the wall stayed in.
    assert crowd.exit_place(y) == pytest.approx(place)
    assert not in_goal_area(*crowd.exit_place(y), left=True)


def test_after_crowd_s_the_field_players_in_the_area_leave_and_the_keeper_stays():
    # The keeper and the defender in the area with the ball: for crowd_s (1 s) the
    # commands are the roles' own; from then on the defender's drives it out of the front
    # (it faces +x: both wheels forward), the keeper's and the attacker's (outside) stay.
    team = Roles(crowd_s=1.0)
    seen = frame([(0.04, 0.65, math.pi / 2), (0.1, 0.45, 0.0), (0.5, 0.45, 0.0)], (0.1, 0.7))
    roles = [GOALKEEPER, DEFENDER, ATTACKER]
    mine = [(0.1, 0.1), (0.2, 0.2), (0.3, 0.3)]
    for _ in range(59):
        out = list(mine)
        team.crowd.leave(team.robot, seen, roles, out)
        assert out == mine
    out = list(mine)
    team.crowd.leave(team.robot, seen, roles, out)
    assert out[0] == mine[0] and out[2] == mine[2]
    assert out[1][0] > 0.0 and out[1][1] > 0.0
    # The crowd gone (the ball out), the count starts again.
    team.crowd.leave(team.robot, frame(seen.own, (0.3, 0.7)), roles, list(mine))
    assert team.crowd.ticks == 0


def test_bounded_by_the_referees_three_seconds():
    assert Roles(crowd_s=0).crowd.limit == 0
    with pytest.raises(PfnavError, match="crowd_s"):
        Roles(crowd_s=3.5)


def test_a_crowd_penalty_of_a_seeded_match_is_not_given_away():
    # Match 3 of ``bench match --seed 0`` against univector: by default the keeper and the
    # attacker stand in the area with the ball for 3 s and univector gets a penalty kick at
    # 4.77 s; with crowd_s the attacker leaves the area first.
    def penalties(spec):
        c = MatchConfig(seconds=6.0, seed=match_seed(0, 3), blue=spec, yellow="univector",
                        blue_left=False)
        game, calls = Game(c), []
        for _ in range(c.ticks):
            call = game.tick()
            if call == PENALTY_KICK:
                calls.append(round(game.ticks * game.dt, 2))
            game.settle(call)
        return calls

    assert penalties("pfnav[crowd_s=0]") == [4.77]
    assert penalties("pfnav[crowd_s=1.5]") == []
