"""The ``pfnav`` strategy's goalkeeper and defender under the league's rules: the defender's
place is never in its own goal area (two of a team there with the ball for 3 s is a
penalty, the goalkeeper counted), and the goalkeeper clears a still ball out of its area
(a ball stuck there with only defenders near is a penalty too)."""

import math

import pytest

from pfnav.soccer import assign
from pfnav.soccer.field import AREA_DEPTH, AREA_WIDTH, CENTRE, LENGTH, WIDTH
from pfnav.soccer.match import Game, MatchConfig
from pfnav.soccer.referee import PENALTY_KICK, area_of
from pfnav.soccer.roles import Roles
from pfnav.soccer.strategy import TeamFrame

AWAY = [(1.3, 0.3, math.pi), (1.3, 0.65, math.pi), (1.3, 1.0, math.pi)]


def frame(own, opponents, ball, ball_velocity=(0.0, 0.0)):
    still = [(0.0, 0.0)] * 3
    return TeamFrame(0.0, list(own), list(opponents), still, still, ball, ball_velocity,
                     (0, 0))


def _outside_by(x: float, y: float) -> float:
    """How far (x, y) is outside the left goal area's rectangle (negative: inside)."""
    return max(x - AREA_DEPTH, abs(y - CENTRE[1]) - 0.5 * AREA_WIDTH)


def test_the_defenders_place_is_never_in_its_goal_area_for_any_ball():
    # With ``keep_out``, every ball on a 1 cm grid over our half (the area and the goal's
    # mouth included): the defender's place is outside the area by its margin. Without it
    # (the default), a ball near the goal puts it half way there, inside the area.
    own = [(0.04, 0.65, math.pi / 2), (0.3, 0.65, 0.0), (0.6, 0.65, 0.0)]
    team = Roles(keep_out=1)
    worst = math.inf
    for i in range(0, 76):
        for j in range(3, 128):
            ball = (0.01 * i, 0.01 * j)
            _, (dx, dy), _ = team.places(frame(own, AWAY, ball))
            assert math.isfinite(dx) and math.isfinite(dy)
            worst = min(worst, _outside_by(dx, dy))
    assert worst >= assign.AREA_MARGIN - 1e-9
    # Far out, the place is the shot lane's 0.35 m, as before.
    _, (dx, dy), _ = team.places(frame(own, AWAY, (0.75, 0.65)))
    assert (dx, dy) == pytest.approx((assign.DEFENDER_R, 0.65))


def test_the_defenders_place_stays_on_the_shot_lane_out_of_the_area():
    # The ball in the corner of our area: the place on the line from the goal's centre
    # through the ball, just past the area's side.
    own = [(0.04, 0.65, math.pi / 2), (0.3, 0.65, 0.0), (0.6, 0.65, 0.0)]
    _, (dx, dy), _ = Roles(keep_out=1).places(frame(own, AWAY, (0.1, 0.4)))
    assert dx * (0.4 - 0.65) == pytest.approx((dy - 0.65) * 0.1)  # on the lane
    assert _outside_by(dx, dy) == pytest.approx(assign.AREA_MARGIN)


@pytest.mark.parametrize("ball", [(0.04, 0.39), (0.04, 0.91), (0.1, 0.6)])
def test_the_keeper_clears_a_still_ball_in_its_area_before_it_is_stuck(ball):
    # The keeper at its post, the ball still in the area's corner against the end wall
    # beside the post (where univector's attacker leaves it), or in front of the goal;
    # the opponents away. Before, the keeper cleared only a ball in front of its centre
    # (x beyond its own): the ball stayed 5 s and it was a penalty kick.
    keeper_y = 0.47 if ball[1] < CENTRE[1] else 0.83
    poses = [(0.05, keeper_y, math.pi / 2), (0.45, 0.3, 0.0), (0.6, 0.9, 0.0),
             (1.3, 0.3, math.pi), (1.3, 0.65, math.pi), (1.3, 1.0, math.pi)]
    game = Game(MatchConfig(seconds=6.0, blue="pfnav", yellow="idle"), start=(poses, ball))
    out = None
    for tick in range(game.config.ticks):
        call = game.tick()
        assert call != PENALTY_KICK
        if out is None and area_of(*game.ball) < 0:
            out = tick * game.dt
        game.settle(call)
    # Cleared within 1.5 s of ``stuck_s`` (2 s), well before the referee's 5 s.
    assert out is not None and out < 3.5


def test_the_keeper_leaves_a_moving_ball_beside_it_to_its_spin_and_line():
    # The stuck clear is for a still ball: a ball at the keeper's side that has been still
    # less than ``stuck_s`` (or is moving) gets the keeper's ordinary play, as before.
    own = [(0.05, 0.47, math.pi / 2), (0.45, 0.3, 0.0), (0.6, 0.9, 0.0)]
    f = frame(own, AWAY, (0.04, 0.37))
    team, old = Roles(), Roles(stuck_s=5.0)
    for _ in range(int(1.9 * 60)):
        assert team.act(f)[0] == pytest.approx(old.act(f)[0])
    for _ in range(int(0.2 * 60)):
        cmd = team.act(f)[0]
    assert cmd != pytest.approx(old.act(f)[0])


def test_the_defender_goes_into_its_area_by_default_as_before():
    # The default (keep_out=0) is the place as it was, half way to a ball near the goal,
    # inside the area (kept out, a tie over 200 matches with more touches: docs/notes).
    own = [(0.04, 0.65, math.pi / 2), (0.3, 0.65, 0.0), (0.6, 0.65, 0.0)]
    _, (dx, dy), _ = Roles().places(frame(own, AWAY, (0.1, 0.6)))
    assert area_of(dx, dy) == 0 and (dx, dy) == pytest.approx((0.05, 0.625))
    _, (dx, dy), _ = Roles(keep_out=1).places(frame(own, AWAY, (0.1, 0.6)))
    assert area_of(dx, dy) == -1


@pytest.mark.parametrize("spec,words", [
    ("pfnav[stuck_s=-1]", "stuck_s"), ("pfnav[stuck_s=6]", "stuck_s"),
])
def test_bad_defence_settings_are_one_line(spec, words):
    from pfnav.errors import PfnavError
    from pfnav.soccer.teams import make

    with pytest.raises(PfnavError, match=words) as info:
        make(spec, option="--blue")
    assert "\n" not in str(info.value) and str(info.value).startswith("--blue: ")


def test_the_same_scenes_hold_for_the_team_on_the_right():
    # The mirror of the stuck-ball scene at the other end, for the team defending x = L.
    poses = [(1.3, 0.3, 0.0), (1.3, 0.65, 0.0), (1.3, 1.0, 0.0),
             (LENGTH - 0.05, WIDTH - 0.47, -math.pi / 2), (LENGTH - 0.45, WIDTH - 0.3, math.pi),
             (LENGTH - 0.6, WIDTH - 0.9, math.pi)]
    game = Game(MatchConfig(seconds=6.0, blue="idle", yellow="pfnav", blue_left=True),
                start=(poses, (LENGTH - 0.04, WIDTH - 0.39)))
    for _ in range(game.config.ticks):
        call = game.tick()
        assert call != PENALTY_KICK
        game.settle(call)
