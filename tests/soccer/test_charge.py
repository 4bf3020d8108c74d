"""The pfnav attacker's charge (``soccer/charge``): on the univector field through the ball
at full speed, contesting opponents at the ball and avoiding robots away from it; the
goal's open side; the defender supporting an attack in the opponent half."""

import math

import pytest

from pfnav.errors import PfnavError
from pfnav.robot import Navigator
from pfnav.robot.drive import DiffDrive
from pfnav.soccer import charge
from pfnav.soccer.field import LENGTH, WIDTH
from pfnav.soccer.roles import Roles
from pfnav.soccer.strategy import TeamFrame
from pfnav.soccer.teams import make

OWN = [(0.04, 0.65, math.pi / 2), (0.2, 0.3, 0.0)]
FAR = [(1.3, 0.2, 0.0), (1.3, 1.1, 0.0)]


def frame(own, opponents, ball, ball_velocity=(0.0, 0.0)):
    still = [(0.0, 0.0)] * 3
    return TeamFrame(0.0, list(own), list(opponents), still, still, ball, ball_velocity,
                     (0, 0))


def attacker(team, own, opponents, ball):
    return team.act(frame(own, opponents, ball))[2]


def test_the_charging_attacker_contests_an_opponent_at_the_ball():
    # Robot 2 behind the ball on its line to the goal; an opponent against the ball's far
    # side, 8 cm from it: within ``contest``, so driven at with the ball, as if not there.
    own = OWN + [(0.55, 0.65, 0.0)]
    ball = (0.7, 0.65)
    at_ball = [(0.78, 0.65, 0.0)] + FAR
    alone = [(1.45, 0.65, 0.0)] + FAR
    cmd = attacker(Roles(charge=10.0, contest=0.15), own, at_ball, ball)
    assert cmd == pytest.approx(attacker(Roles(charge=10.0, contest=0.15), own, alone, ball))
    assert min(cmd) == pytest.approx(DiffDrive().max_speed)  # straight on at full speed
    # Not contested (``contest`` 0), the same opponent turns it aside.
    aside = attacker(Roles(charge=10.0, contest=0.0), own, at_ball, ball)
    assert aside[0] != pytest.approx(aside[1], abs=0.05)


def test_the_charging_attacker_still_avoids_an_opponent_away_from_the_ball():
    # An opponent 0.25 m from the ball, 10 cm off the attacker's way to it, on its left:
    # farther than ``contest`` from the ball, so avoided: the attacker turns right.
    own = OWN + [(0.4, 0.65, 0.0)]
    ball = (0.75, 0.65)
    beside = [(0.52, 0.75, 0.0)] + FAR
    clear = [(1.45, 0.65, 0.0)] + FAR
    team = Roles(charge=10.0, contest=0.15)
    free = attacker(Roles(charge=10.0, contest=0.15), own, clear, ball)
    left, right = attacker(team, own, beside, ball)
    assert free[0] == pytest.approx(free[1])  # on its line: straight on
    assert left > right + 0.3  # clockwise, away from the opponent


def test_the_charge_begins_within_charge_of_the_ball_behind_it_or_under_pressure():
    # 0.45 m behind the ball, 3 cm off its line to the goal (inside the cone): charged
    # within ``charge`` 0.6 m, not within 0.4 m.
    own = OWN + [(0.55, 0.68, 0.0)]
    ball = (1.0, 0.65)
    opponents = [(1.45, 0.65, 0.0)] + FAR
    by_field = charge.charge(DiffDrive(), 2, own[2], frame(own, opponents, ball), 0.15)
    assert attacker(Roles(charge=0.6), own, opponents, ball) == pytest.approx(by_field)
    assert attacker(Roles(charge=0.4), own, opponents, ball) != pytest.approx(by_field)
    # Beside the ball (outside the cone), no opponent within 0.5 m of the ball: time to
    # line up, so it goes round by its approach as without the charge; with one 0.3 m from
    # the ball (pressure), it charges from there.
    side = OWN + [(0.9, 0.4, 1.2)]
    free = [(1.45, 1.2, 0.0)] + FAR
    assert attacker(Roles(charge=0.6), side, free, ball) == pytest.approx(
        attacker(Roles(charge=0.0), side, free, ball))
    pressed = [(1.3, 0.65, 0.0)] + FAR
    assert attacker(Roles(charge=0.6), side, pressed, ball) == pytest.approx(
        charge.charge(DiffDrive(), 2, side[2], frame(side, pressed, ball), 0.15))
    assert attacker(Roles(charge=0.6), side, pressed, ball) != pytest.approx(
        attacker(Roles(charge=0.0), side, pressed, ball))
    assert charge.behind_ball(-0.3, 0.16, 0.5) and not charge.behind_ball(-0.3, 0.18, 0.5)
    assert not charge.behind_ball(0.01, 0.0, 0.5)


def test_the_charge_shoots_at_the_open_side_of_the_goal():
    keeper_high = [(1.45, 0.72, 0.0)] + FAR
    assert charge.open_side(frame(OWN + [(0.5, 0.65, 0.0)], keeper_high, (0.8, 0.65)),
                            0.12) == pytest.approx(0.5 * WIDTH - 0.12)
    keeper_low = [(1.45, 0.6, 0.0)] + FAR
    assert charge.open_side(frame(OWN + [(0.5, 0.65, 0.0)], keeper_low, (0.8, 0.65)),
                            0.12) == pytest.approx(0.5 * WIDTH + 0.12)
    # No opponent near its goal, or ``shoot`` 0: the centre.
    assert charge.open_side(frame(OWN, [(1.0, 0.72, 0.0)] + FAR, (0.8, 0.65)), 0.12) == 0.65
    assert charge.open_side(frame(OWN, keeper_high, (0.8, 0.65)), 0.0) == 0.65
    # The charge aims there: behind the ball on its line to the open side, facing along
    # it, it drives straight on; aimed at the centre, it would turn.
    ux, uy = LENGTH - 0.8, 0.5 * WIDTH - 0.12 - 0.65
    n = math.hypot(ux, uy)
    own = OWN + [(0.8 - 0.15 * ux / n, 0.65 - 0.15 * uy / n, math.atan2(uy, ux))]
    f = frame(own, keeper_high, (0.8, 0.65))
    left, right = charge.charge(DiffDrive(), 2, own[2], f, 0.15, 0.12)
    centre = charge.charge(DiffDrive(), 2, own[2], f, 0.15, 0.0)
    assert left == pytest.approx(right) and centre[0] != pytest.approx(centre[1], abs=0.05)


def test_the_defender_supports_an_attack_in_the_opponent_half_only():
    own = [(0.04, 0.65, math.pi / 2), (0.4, 0.5, 0.0), (0.9, 0.65, 0.0)]
    opponents = [(1.45, 0.65, 0.0)] + FAR
    ball = (1.0, 0.65)  # in the opponent half
    robot = DiffDrive()
    nav = Navigator(robot, 60.0)
    f = frame(own, opponents, ball)
    others = [p[:2] for p in own[:1] + own[2:] + opponents]
    wanted = charge.support(robot, Roles().navigators[1], 0.3, own[1], ball, others,
                            [(0.0, 0.0)] * 5)
    team = Roles(support=0.3)
    assert team.act(f)[1] == pytest.approx(wanted)
    assert Roles(support=0.0).act(f)[1] != pytest.approx(wanted)
    # The place: 0.3 m behind the ball on its line to the goal's centre.
    nav.reset()
    ball = (0.6, 0.65)  # in its own half: the defender's own play, support or not
    f = frame(own[:2] + [(0.5, 0.65, 0.0)], opponents, ball)
    assert Roles(support=0.3).act(f)[1] == pytest.approx(Roles(support=0.0).act(f)[1])


def test_support_place_is_behind_the_ball_inside_the_walls():
    robot = DiffDrive()
    calls = []

    class Recorder:
        def step(self, pose, place, others, velocities):
            calls.append(place)
            return type("C", (), {"left": 0.0, "right": 0.0})()

    charge.support(robot, Recorder(), 0.3, (0.5, 0.5, 0.0), (1.0, 0.65), [], [])
    assert calls[-1] == pytest.approx((0.7, 0.65))
    charge.support(robot, Recorder(), 0.3, (0.5, 0.5, 0.0), (LENGTH - 0.03, 0.03), [], [])
    x, y = calls[-1]
    assert robot.reach <= x <= LENGTH - robot.reach and robot.reach <= y


@pytest.mark.parametrize("spec,words", [
    ("pfnav[charge=-1]", "charge"), ("pfnav[charge=nan]", "charge"),
    ("pfnav[shoot=0.3]", "shoot"), ("pfnav[support=-0.1]", "support"),
    ("pfnav[support=9]", "support"), ("pfnav[ahead_s=-1]", "ahead_s"),
    ("pfnav[cone=-0.5]", "cone"),
])
def test_bad_attack_settings_are_one_line(spec, words):
    with pytest.raises(PfnavError, match=words) as info:
        make(spec, option="--blue")
    assert "\n" not in str(info.value) and str(info.value).startswith("--blue: ")
