"""The pfnav strategy's set plays at a penalty kick and a goal kick, each side's (issue 30
item 5): placements the referee takes, for every foul, side, end and ball place; the
taker's strike, the keeper facing a penalty, the goal kick struck out; the restarts bench's
new kinds."""

import math

import pytest

from pfnav.bench import restarts
from pfnav.soccer import placement, setplay
from pfnav.soccer.field import AREA_DEPTH, CENTRE, FREE_BALL_X, FREE_BALL_Y, LENGTH, WIDTH
from pfnav.soccer.keeper import KEEPER_X
from pfnav.soccer.match import Game, MatchConfig
from pfnav.soccer.referee import GOAL_LEFT, GOAL_RIGHT, kick_off
from pfnav.soccer.roles import Roles
from pfnav.soccer.strategy import TeamFrame

CX, CY = CENTRE
#: Where the referee puts the ball, in the view of the team that takes the kick (the goal
#: kick's on either side of the goal area: the league's referee puts it on the
#: goalkeeper's).
BALLS = {"KICKOFF": [CENTRE],
         "FREE_BALL": [(CX + sx * FREE_BALL_X, CY + sy * FREE_BALL_Y)
                       for sx in (-1, 1) for sy in (-1, 1)],
         "PENALTY_KICK": [(CX + placement.PENALTY_X, CY)],
         "GOAL_KICK": [(AREA_DEPTH, CY + placement.GOAL_KICK_Y),
                       (AREA_DEPTH, CY - placement.GOAL_KICK_Y)]}


def _frame(own, opponents, ball, v=(0.0, 0.0)):
    return TeamFrame(0.0, list(own), list(opponents), [(0.0, 0.0)] * 3, [(0.0, 0.0)] * 3,
                     ball, v, (0, 0))


@pytest.mark.parametrize("blue_left", [True, False])
@pytest.mark.parametrize("foul", sorted(BALLS))
def test_every_placement_is_the_teams_own_and_legal(foul, blue_left):
    # Each colour at each end, taking the kick and not, each ball place (the four free-ball
    # quadrants, both sides of a goal kick's area): the match's own path takes pfnav's
    # placement (``placement.own`` is None where one is illegal).
    game = Game(MatchConfig(seconds=1, blue="pfnav", yellow="pfnav", blue_left=blue_left))
    game.tick()  # a frame seen: the free ball's placement is made from it
    for team in game.teams:
        for ours in (True, False):
            for ball in BALLS[foul]:
                seen = ball if ours else (LENGTH - ball[0], WIDTH - ball[1])
                poses = placement.own(team, foul, ours, seen)
                if foul == "GOAL_KICK" and not ours:  # the referee's default, kept
                    assert poses is None and team.placement(foul, ours, seen) is None
                    continue
                assert poses is not None, (foul, ours, seen)
                assert placement.check(poses, foul, ours, seen) is None
    # The league's free kick is left to the referee's default, and so is a ball put where
    # the placement's places would be illegal.
    assert Roles().placement("FREE_KICK", True, (CX + placement.PENALTY_X, CY)) is None
    assert setplay.placement("GOAL_KICK", True, (CX, CY + 0.6), None) is None


def test_the_restart_is_kept_from_the_placement_to_its_first_frame_only():
    team = Roles()
    ball = (CX + placement.PENALTY_X, CY)
    poses = team.placement("PENALTY_KICK", True, ball)
    team.reset()  # the match resets the team after placing it: the foul is kept
    away = [(1.45, CY, 0.5 * math.pi), (0.8, 0.4, math.pi), (0.8, 0.9, math.pi)]
    team.act(_frame(poses, away, ball))
    assert team.kicker == 2 and isinstance(team.script, setplay.Steered)
    assert team.restart is None
    team.reset()  # the next restart, not placed for: no steered play
    team.act(_frame(poses, away, ball))
    assert team.kicker == -1
    # Placed for a penalty but put on the referee's default (the taker 0.1 m behind the
    # ball, not where pfnav's placement puts it): no play.
    team.placement("PENALTY_KICK", True, ball)
    team.reset()
    default = placement.default("PENALTY_KICK", True, ball)
    team.act(_frame(default, away, ball))
    assert team.kicker == -1


def _restart(kind: int, i: int, blue: str, yellow: str, seconds: float = 2.0):
    """Restart i of a bench kind (4: A's penalty, 5: B's, 6: A's goal kick, 7: B's), A
    blue, played from the strategies' own placements; the game, A at the left end."""
    a_left = i % 2 == 0
    game = Game(MatchConfig(seconds=seconds, seed=i, blue=blue, yellow=yellow,
                            blue_left=a_left), start=(kick_off(True)[0], CENTRE))
    poses, ball, _ = restarts.places(kind, i, 0, game.teams)
    game.physics.place(poses, ball)
    game.poses, game.ball, game.ball_velocity = game.physics.state()
    return game, a_left


def _mine(xy, left: bool):
    """A field point in the view of the team at the ``left`` end."""
    return xy if left else (LENGTH - xy[0], WIDTH - xy[1])


def test_the_penalty_scores_against_an_idle_keeper_within_a_second():
    # From either end, the places jittered: the strike at the corner beats a keeper that
    # stands still on its line, every time, within a second (the referee's default
    # placement and open play did in 7 of 20 within 3 s).
    scored = 0
    for i in range(6):
        game, a_left = _restart(4, i, "pfnav", "idle", seconds=1.0)
        for _ in range(game.config.ticks):
            call = game.tick()
            if call in (GOAL_LEFT, GOAL_RIGHT):
                scored += call == (GOAL_RIGHT if a_left else GOAL_LEFT)
                break
    assert scored == 6


def test_the_keeper_facing_a_penalty_stands_on_its_line_and_slides_to_the_takers_aim():
    # pfnav takes a penalty against pfnav: the taker aims at its left corner (the keeper's
    # right, −y in the keeper's view). The keeper starts on its line facing along it and,
    # before the ball reaches it, has slid toward where the taker's line crosses its line.
    for i in range(4):
        game, a_left = _restart(5, i, "pfnav", "pfnav", seconds=1.0)
        keeper = game.teams[0]
        x, y, theta = _mine(game.poses[0][:2], a_left) + (game.poses[0][2],)
        assert abs(x - KEEPER_X) < 0.015 and abs(math.cos(theta)) < 0.25
        assert abs(y - CY) < 0.015
        game.tick()
        assert keeper.kicker == 0 and keeper.script.kind == setplay.KEEP
        aim = keeper.script.at[1]
        assert aim < CY - 0.05  # the taker's line, toward the corner on the keeper's right
        for _ in range(8):  # the ball struck, not there yet
            game.tick()
            bx, _ = _mine(game.ball, a_left)
            assert bx > 0.15
        x, y = _mine(game.poses[0][:2], a_left)
        assert abs(x - KEEPER_X) < 0.02 and y < CY - 0.04


def test_the_goal_kick_is_struck_out_toward_the_middle():
    # pfnav's goal kick, from either end and either side of the area, the opponents
    # standing where the referee's default puts them: half a second on, the ball is out
    # of its end and nearer the long axis.
    for i in range(4):
        game, a_left = _restart(6, i, "pfnav", "idle", seconds=1.0)
        _, y0 = _mine(game.ball, a_left)
        game.tick()
        assert game.teams[0].kicker == 2
        for _ in range(29):
            game.tick()
        x, y = _mine(game.ball, a_left)
        assert x > 0.4 and abs(y - CY) < abs(y0 - CY) - 0.1, (i, x, y)


def test_the_restarts_bench_has_the_penalty_and_goal_kicks_of_each_side():
    rows = restarts.run_restarts(1, 0, seconds=0.5)
    kinds = [r["kind"] for r in rows]
    assert kinds == list(restarts.KINDS) and len(kinds) == 8
    assert {"A's penalty kick", "B's penalty kick", "A's goal kick", "B's goal kick"} <= set(
        kinds)
    summary = restarts.summarise(rows, a="pfnav", b="chaser", n=1, seed=0, seconds=0.5)
    assert [k["kind"] for k in summary["kinds"]] == kinds
