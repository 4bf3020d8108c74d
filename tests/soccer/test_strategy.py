import math
import textwrap

import numpy as np
import pytest

from pfnav.errors import PfnavError
from pfnav.robot.drive import DiffDrive
from pfnav.soccer.field import BALL_RADIUS, LENGTH, POST_HIGH, WIDTH
from pfnav.soccer.match import Game, MatchConfig
from pfnav.soccer.referee import free_ball, kick_off
from pfnav.soccer.roles import FREE_BALL_PLAY, KICK_OFF_PLAY, ROLES, Roles
from pfnav.soccer.strategy import STRATEGIES, Chaser, TeamFrame, drive_at
from pfnav.soccer.teams import make


def frame(own, opponents, ball, ball_velocity=(0.0, 0.0)):
    still = [(0.0, 0.0)] * 3
    return TeamFrame(0.0, list(own), list(opponents), still, still, ball, ball_velocity,
                     (0, 0))


def test_drive_at_goes_forward_at_a_target_ahead_and_backward_at_one_behind():
    robot = DiffDrive()
    left, right = drive_at((0.5, 0.5, 0.0), (0.9, 0.5), 1.0, robot)
    assert left == pytest.approx(1.0) and right == pytest.approx(1.0)
    left, right = drive_at((0.5, 0.5, 0.0), (0.1, 0.5), 1.0, robot)
    assert left == pytest.approx(-1.0) and right == pytest.approx(-1.0)
    left, right = drive_at((0.5, 0.5, 0.0), (0.5, 0.9), 1.0, robot)  # 90° off: turn only
    assert left == pytest.approx(-right) and right > 0.0


def test_the_chaser_drives_every_robot_at_the_ball():
    poses, ball = kick_off(True)
    out = Chaser().act(frame(poses[:3], poses[3:], ball))
    assert len(out) == 3 and all(a == pytest.approx(1.2) and b == pytest.approx(1.2)
                                 for a, b in out)


def test_roles_at_kick_off_follow_the_places_and_do_not_flicker_in_a_still_scene():
    poses, ball = kick_off(True)
    team = Roles()
    f = frame(poses[:3], poses[3:], ball)
    seen = {tuple(team.assign(f)) for _ in range(300)}
    assert seen == {(0, 1, 2)}  # goalkeeper, defender, attacker as they stand


def test_roles_hold_against_jitter_and_change_when_the_game_does():
    team = Roles()
    own = [(0.05, 0.65, 0.0), (0.4, 0.65, 0.0), (0.6, 0.65, 0.0)]
    opponents = [(1.4, 0.65, 0.0), (1.2, 0.3, 0.0), (1.2, 1.0, 0.0)]
    roles = set()
    for k in range(300):  # the camera's noise: 2 mm back and forth on the ball
        d = 0.002 * (1 if k % 2 else -1)
        roles.add(tuple(team.assign(frame(own, opponents, (0.75 + d, 0.65 - d)))))
    assert roles == {(0, 1, 2)}
    # The ball behind the defender, near our goal: the defender, nearest behind it, attacks.
    for _ in range(60):
        out = team.assign(frame(own, opponents, (0.3, 0.3)))
    assert ROLES[out[0]] == "goalkeeper" and ROLES[out[1]] == "attacker"


def test_the_pfnav_team_gives_three_finite_commands_within_the_wheels_limits():
    poses, ball = kick_off(True)
    team = make("pfnav")
    for _ in range(30):
        out = team.act(frame(poses[:3], poses[3:], ball, (0.3, -0.2)))
        assert len(out) == 3
        for a, b in out:
            assert math.isfinite(a) and math.isfinite(b)
            assert abs(a) <= 1.2 + 1e-9 and abs(b) <= 1.2 + 1e-9


def test_registered_names_and_a_module_class(tmp_path, monkeypatch):
    assert {"pfnav", "chaser", "idle"} <= set(STRATEGIES)
    (tmp_path / "myteam.py").write_text(textwrap.dedent("""
        class Forward:
            def __init__(self, rate_hz=60.0, robot=None):
                self.calls = 0
            def reset(self):
                pass
            def act(self, frame):
                self.calls += 1
                return [(0.5, 0.5)] * 3
        class NoAct:
            def __init__(self, rate_hz=60.0, robot=None):
                pass
            def reset(self):
                pass
    """))
    monkeypatch.syspath_prepend(str(tmp_path))
    team = make("myteam:Forward")
    assert team.act(None) == [(0.5, 0.5)] * 3
    with pytest.raises(PfnavError, match="has no act"):
        make("myteam:NoAct")
    with pytest.raises(PfnavError, match="has no 'Missing'"):
        make("myteam:Missing")


@pytest.mark.parametrize("spec,words", [
    ("chasr", "did you mean 'chaser'"), ("", "unknown strategy ''"),
    ("no_such_module_x:Team", "cannot import module"),
    ("math:pi", "cannot be made as a strategy"),
    ("pfnav[contest=-1]", r"contest: .*greater than or equal to 0"),
    ("pfnav[run_up=-0.1]", "approach_run_up"), ("pfnav[hold_s=1e9]", "hold_s"),
    ("pfnav[clear=2]", "clear"), ("pfnav[push=-0.1]", "push"), ("pfnav[keeper_r=9]", "keeper_r"),
])
def test_bad_strategies_are_one_line(spec, words):
    with pytest.raises(PfnavError, match=words) as info:
        make(spec, option="--blue")
    assert "\n" not in str(info.value) and str(info.value).startswith("--blue: ")


def test_the_attackers_strike_is_checked_by_its_window_against_a_robot_beside_its_way():
    # Robot 2 (the attacker) is lined up 12 cm behind the ball; an opponent stands beside
    # its run, farther than ``contest`` from the ball (so not contested): at full speed
    # the strike would pass within the two robots' contact of it.
    own = [(0.04, 0.65, math.pi / 2), (0.3, 0.4, 0.0), (0.45, 0.65, 0.0)]
    opponents = [(0.50, 0.755, 0.0), (1.3, 0.3, 0.0), (1.3, 1.0, 0.0)]
    ball = (0.57, 0.65)
    f = frame(own, opponents, ball)
    old = dict(charge=0.0, contest=0.0)  # the strike, not the charge (tests/soccer/test_charge)
    bare = Roles(guard=False, **old).act(f)[2]
    assert bare == pytest.approx(drive_at(own[2], ball, 1.2, DiffDrive()))
    guarded = Roles(**old).act(f)[2]
    assert guarded != pytest.approx(bare)
    # With the opponent gone, the guarded strike is the bare one.
    clear = frame(own, [(1.3, 0.65, 0.0), (1.3, 0.3, 0.0), (1.3, 1.0, 0.0)], ball)
    assert Roles(**old).act(clear)[2] == pytest.approx(Roles(guard=False, **old).act(clear)[2])


def test_the_keeper_goes_where_a_ball_rolling_at_the_goal_crosses_and_level_with_one_along_it():
    from pfnav.soccer.field import POST_HIGH, POST_LOW
    from pfnav.soccer.roles import KEEPER_X, Roles

    team = Roles()
    own = [(0.04, 0.65, 1.57), (0.3, 0.65, 0.0), (0.6, 0.65, 0.0)]
    away = [(1.2, 0.3, 0.0), (1.2, 0.65, 0.0), (1.2, 1.0, 0.0)]
    # Rolling at the goal from 0.5 m out, aimed 10 cm above its centre: there.
    (kx, ky), _, _ = team.places(frame(own, away, (0.54, 0.65), (-1.0, 0.2)))
    assert kx == KEEPER_X and ky == pytest.approx(0.75)
    # Rolling down along the goal line, 4 cm in front of it (a corner's bounce): level
    # with it, not at the far post, where its crossing far off would send the keeper.
    (_, ky), _, _ = team.places(frame(own, away, (0.08, 0.8), (-0.1, -1.2)))
    assert ky == pytest.approx(0.8)
    # Level with a ball that rolls away, held between the posts.
    (_, ky), _, _ = team.places(frame(own, away, (0.6, 1.1), (0.5, 0.0)))
    assert POST_LOW < ky < POST_HIGH and ky == pytest.approx(POST_HIGH - 0.5 * 0.0375)


def test_the_attacker_pushes_a_ball_ahead_of_it_at_once_under_pressure_where_the_way_is_clear():
    # The push, without the charge (``charge=0``; tests/soccer/test_charge). The attacker
    # 14 cm from the ball, the ball ahead of it (toward the opponent end) but 45° off its
    # line to the goal: not lined up, so without ``push`` it goes round. An opponent
    # 0.25 m from the ball, behind it: pressure, not in the way.
    own = [(0.04, 0.65, math.pi / 2), (0.3, 0.4, 0.0), (0.6, 0.5, 0.8)]
    ball = (0.7, 0.6)
    away = [(0.75, 0.35, 0.0), (1.3, 0.3, 0.0), (1.3, 1.0, 0.0)]
    through = drive_at(own[2], ball, 1.2, DiffDrive())
    assert Roles(charge=0.0).act(frame(own, away, ball))[2] == pytest.approx(through)
    assert Roles(push=0.0, charge=0.0).act(frame(own, away, ball))[2] != pytest.approx(through)
    # An opponent 15 cm beyond the ball on the push's line: no push, the approach as
    # without one.
    for opponents in ([(0.85, 0.7, 0.0)] + away[1:],
                      [(1.3, 0.65, 0.0)] + away[1:]):  # no opponent near: time to line up
        f = frame(own, opponents, ball)
        assert Roles(charge=0.0).act(f)[2] == pytest.approx(Roles(push=0.0, charge=0.0).act(f)[2])
    # The ball behind it (toward its own goal): no push either.
    f = frame(own[:2] + [(0.8, 0.7, 0.8)], away, ball)
    assert Roles(charge=0.0).act(f)[2] == pytest.approx(Roles(push=0.0, charge=0.0).act(f)[2])
    # The nearest opponent 0.65 m off, still: no pressure; coming at the ball at 1 m/s
    # (there in 0.65 s): pressure, a push.
    far = [(0.7, 1.25, 0.0), (1.3, 0.3, 0.0), (1.3, 1.0, 0.0)]
    for speed, pushed in ((0.0, False), (1.0, True)):
        f = frame(own, far, ball)._replace(
            opponent_velocities=[(0.0, -speed), (0.0, 0.0), (0.0, 0.0)])
        assert (Roles(charge=0.0).act(f)[2] == pytest.approx(through)) is pushed


def test_the_goalkeeper_keeps_its_role_near_its_goal():
    # A ball in our corner, the keeper near its post: by distances alone the keeper's role
    # goes to the robot 0.25 m out and the keeper attacks (and leaves its goal).
    own = [(0.053, 0.508, 3.0), (0.272, 0.639, -2.2), (0.35, 0.9, 0.0)]
    opponents = [(0.25, 0.15, 0.0), (0.35, 0.2, 0.0), (0.4, 0.25, 0.0)]
    f = frame(own, opponents, (0.137, 0.022))
    for keeper_r, keeper in ((0.0, 2), (0.4, 0)):
        team = Roles(keeper_r=keeper_r)
        for _ in range(60):
            roles = team.assign(f)
        assert ROLES[roles[keeper]] == "goalkeeper"
    # Out of its goal (0.6 m from the centre), the keeper's role goes by the distances.
    out = [(0.6, 0.65, 0.0), (0.05, 0.65, 0.0), (0.9, 0.65, 0.0)]
    team = Roles()
    for _ in range(60):
        roles = team.assign(frame(out, opponents, (1.0, 0.65)))
    assert ROLES[roles[1]] == "goalkeeper"


def test_the_goalkeeper_sliding_on_its_line_stops_short_of_a_teammate_in_its_way():
    # The keeper on its line facing +y, the ball level with y = 0.75 further up.
    keeper = (0.04, 0.6, math.pi / 2)
    away = [(1.3, 0.65, 0.0), (1.3, 0.3, 0.0), (1.3, 1.0, 0.0)]
    ball = (0.5, 0.75)
    free = Roles().act(frame([keeper, (0.3, 0.3, 0.0), (0.6, 0.65, 0.0)], away, ball))[0]
    assert 0.5 * (free[0] + free[1]) > 0.5  # up the line, toward 0.75
    # A teammate on the line 8 cm up: the keeper slides no nearer it.
    held = Roles().act(frame([keeper, (0.05, 0.68, 0.0), (0.6, 0.65, 0.0)], away, ball))[0]
    assert 0.5 * (held[0] + held[1]) <= 0.0


def test_a_rolling_ball_is_deflected_at_the_opponent_goal_from_where_it_will_be():
    # The ball rolls toward our end at 0.8 m/s with an opponent dribbling it from behind;
    # a robot 0.3 m to the side of its way.
    ball, rolling = (0.8, 0.9), (-0.8, 0.0)
    opponents = [(0.87, 0.9, 0.0), (1.3, 0.3, 0.0), (1.3, 1.0, 0.0)]
    pose = (0.5, 0.6, 0.0)
    team = Roles()
    x, y, normal = team.deflection(pose, frame([pose] * 3, opponents, ball, rolling))
    nx, ny = math.cos(normal), math.sin(normal)
    # The face meets the ball on its way, ahead of it...
    off = team.robot.half + BALL_RADIUS
    px, py = x + off * nx, y + off * ny
    assert py == pytest.approx(0.9) and px < ball[0]
    # ...and a ball glancing off it (mirrored about its normal) goes at the goal's centre.
    ux, uy = -1.0, 0.0
    rx, ry = ux - 2.0 * (ux * nx + uy * ny) * nx, uy - 2.0 * (ux * nx + uy * ny) * ny
    gx, gy = LENGTH - px, 0.5 * WIDTH - py
    assert rx * gy - ry * gx == pytest.approx(0.0, abs=1e-9) and rx * gx + ry * gy > 0.0
    # No deflection: a slow ball; one rolling at the opponent end, or into its goal; no
    # opponent behind it; a robot too far off to get there in time.
    at = (0.5, 0.6, 0.0)
    for b, v, o, p in [(ball, (-0.2, 0.0), opponents, at),
                       ((1.0, 0.6), (0.8, 0.1), opponents, at),
                       ((1.2, 0.45), (0.6, 0.6), [(1.1, 0.35, 0.0)] + opponents[1:], at),
                       (ball, rolling, [(0.6, 0.9, 0.0), (0.3, 0.3, 0.0), (0.2, 1.0, 0.0)], at),
                       (ball, (-1.5, 0.0), opponents, (1.4, 0.1, 0.0))]:
        assert team.deflection(p, frame([p] * 3, o, b, v)) is None


def test_the_deflecting_robot_stands_still_there_turning_its_face_to_the_normal():
    ball, rolling = (0.8, 0.9), (-0.8, 0.0)
    opponents = [(0.87, 0.9, 0.0), (1.3, 0.3, 0.0), (1.3, 1.0, 0.0)]
    team = Roles()
    # The place depends on where the robot is (the nearest it reaches in time): a robot
    # at its place has it there.
    x, y = 0.5, 0.6
    for _ in range(10):
        x, y, normal = team.deflection((x, y, 0.0), frame([(x, y, 0.0)] * 3, opponents,
                                                           ball, rolling))
    assert team.deflection((x, y, 0.0), frame([(x, y, 0.0)] * 3, opponents, ball,
                                              rolling)) == pytest.approx((x, y, normal))
    keeper, defender = (0.04, 0.65, math.pi / 2), (0.2, 0.3, 0.0)
    for heading, turning in ((normal, False), (normal + math.pi, False),
                             (normal + 0.4, True)):
        own = [keeper, defender, (x, y, heading)]
        left, right = Roles().act(frame(own, opponents, ball, rolling))[2]
        assert left == pytest.approx(-right)  # no way made: still, or turning in place
        assert (abs(left) > 0.1) is turning
    # Without ``deflect`` (``pfnav[deflect=0]``) the attacker goes for the ball instead.
    off = make("pfnav[deflect=0]")
    left, right = off.act(frame(own, opponents, ball, rolling))[2]
    assert left != pytest.approx(-right)
    # 0.2 m short of its place, facing it: it runs straight there (without ``deflect``
    # it turns toward the ball).
    own = [keeper, defender, (x - 0.2, y, 0.0)]
    left, right = Roles().act(frame(own, opponents, ball, rolling))[2]
    assert 0.5 * (left + right) > 0.1 and abs(left - right) < 0.01
    left, right = off.act(frame(own, opponents, ball, rolling))[2]
    assert abs(left - right) > 0.05


def test_the_kicker_runs_the_kick_off_play_at_its_own_kick_off_only():
    script = [(left, right) for left, right, ticks in KICK_OFF_PLAY for _ in range(ticks)]
    ours, ball = kick_off(True)  # our attacker 0.1 m from the ball
    theirs, _ = kick_off(False)  # ours 0.2 m off, theirs 0.1 m
    team = Roles()
    played = [team.act(frame(ours[:3], ours[3:], ball))[2] for _ in range(len(script) + 1)]
    assert played[:-1] == script and played[-1] != script[-1]  # then it plays
    team.reset()  # the next kick-off: again
    assert team.act(frame(ours[:3], ours[3:], ball))[2] == script[0]
    # Not with ``kickoff`` off, not at the other side's kick-off, not with the ball off the
    # mark or rolling; and the play is decided at the play's first frame, not later.
    assert make("pfnav[kickoff=0]").act(frame(ours[:3], ours[3:], ball))[2] != script[0]
    for own, opponents, b, v in [(theirs[:3], theirs[3:], ball, (0.0, 0.0)),
                                 (ours[:3], ours[3:], (0.78, 0.65), (0.0, 0.0)),
                                 (ours[:3], ours[3:], ball, (0.3, 0.0))]:
        late = Roles()
        assert late.act(frame(own, opponents, b, v))[2] != script[0]
        assert late.act(frame(ours[:3], ours[3:], ball))[2] != script[0]
    # At 30 Hz the play lasts as long, to a tick: about half the ticks.
    assert abs(len(Roles(rate_hz=30.0).kick_off_play) / 30.0 - len(script) / 60.0) <= 1.0 / 30.0


@pytest.mark.parametrize("blue_left", [True, False])
def test_the_kick_off_play_sends_the_ball_back_to_the_kickers_left_corner(blue_left):
    # Against chaser, pfnav (blue) kicking off from either end, the places jittered as the
    # match does (±1 cm, ±0.2 rad): 0.8 s on, the ball is deep in the kicker's own half on
    # its left (+y in its view), beside its goal mouth; without the play it is not, in
    # most of the same kick-offs.
    def where(spec, seed):
        places, ball = kick_off(left_kicks=blue_left)
        if not blue_left:  # blue's first: the right team's
            places = places[3:] + places[:3]
        rng = np.random.default_rng(seed)
        shaken = np.asarray(places) + rng.uniform(-1.0, 1.0, (6, 3)) * (0.01, 0.01, 0.2)
        game = Game(MatchConfig(seed=seed, blue=spec, yellow="chaser", blue_left=blue_left),
                    start=(shaken.tolist(), ball))
        for _ in range(48):
            game.tick()
        x, y = game.ball
        return (x, y) if blue_left else (LENGTH - x, WIDTH - y)

    seeds = range(6)
    played = [where("pfnav", s) for s in seeds]
    assert all(x < 0.3 and y > POST_HIGH for x, y in played)
    plain = [where("pfnav[kickoff=0]", s) for s in seeds]
    assert sum(x < 0.3 and y > POST_HIGH for x, y in plain) <= 1


def test_the_free_ball_play_runs_in_our_half_mirrored_on_the_right_mark():
    script = [(left, right) for left, right, ticks in FREE_BALL_PLAY for _ in range(ticks)]
    keeper = (0.075, 0.65, 0.0)
    opponents = [(1.425, 0.65, math.pi), (0.575, 1.05, math.pi), (0.575, 0.25, math.pi)]
    on_left = frame([keeper, (0.175, 1.05, 0.0), (0.175, 0.25, 0.0)], opponents,
                    (0.375, 1.05))
    team = Roles()
    assert [team.act(on_left)[1] for _ in range(len(script))] == script
    on_right = frame([keeper, (0.175, 1.05, 0.0), (0.175, 0.25, 0.0)], opponents,
                     (0.375, 0.25))
    assert Roles().act(on_right)[2] == (script[0][1], script[0][0])
    # Not in the opponent half, nor with ``free_ball`` off.
    there = frame([keeper, (0.925, 1.05, 0.0), (0.925, 0.25, 0.0)], opponents,
                  (1.125, 1.05))
    assert Roles().act(there)[1] != script[0]
    assert make("pfnav[free_ball=0]").act(on_left)[1] != script[0]


def test_the_free_ball_play_has_chasers_carry_the_ball_out_of_our_half():
    # A free ball called near our left corner: the referee's places, jittered. 1.5 s on,
    # with the play the ball has been carried out along the wall 0.7 m or more up the
    # field in most of them; without it, in few.
    def where(spec, seed):
        places, ball = free_ball(kick_off(True)[0], (0.2, 1.2))
        rng = np.random.default_rng(seed)
        shaken = np.asarray(places) + rng.uniform(-1.0, 1.0, (6, 3)) * (0.01, 0.01, 0.2)
        game = Game(MatchConfig(seed=seed, blue=spec, yellow="chaser"),
                    start=(shaken.tolist(), ball))
        for _ in range(90):
            game.tick()
        return game.ball[0]

    seeds = range(12)
    assert sum(where("pfnav", s) > 0.7 for s in seeds) >= 9
    assert sum(where("pfnav[free_ball=0]", s) > 0.7 for s in seeds) <= 3
