"""The charge's berth (``Roles``'s ``berth``, ``soccer/charge``): the charging attacker
turns fully away from a robot it avoids while their gap is within ``berth`` more than the
univector avoidance's full-weight gap, so that it goes round a teammate or an opponent
away from the ball instead of driving into it (issue 30's touches away from the ball)."""

import math

import pytest

from pfnav.errors import PfnavError
from pfnav.robot.drive import DiffDrive
from pfnav.soccer import charge
from pfnav.soccer.roles import Roles
from pfnav.soccer.strategy import TeamFrame, drive_at
from pfnav.soccer.teams import make

FAR = [(1.3, 0.2, 0.0), (1.3, 1.1, 0.0), (1.45, 0.65, 0.0)]
BALL = (0.75, 0.65)


def frame(own, opponents=FAR):
    still = [(0.0, 0.0)] * 3
    return TeamFrame(0.0, list(own), list(opponents), still, still, BALL, (0.0, 0.0), (0, 0))


def turn(berth, own, opponents=FAR):
    """Robot 2's charge: its right wheel less its left (> 0 turns left)."""
    left, right = charge.charge(DiffDrive(), 2, own[2], frame(own, opponents), 0.15,
                                berth=berth)
    return right - left


def away_from(ox, oy, pose):
    """The charge's wheel speeds heading straight away from a robot at (ox, oy)."""
    x, y, _ = pose
    phi = math.atan2(y - oy, x - ox)
    robot = DiffDrive()
    return drive_at(pose, (x + charge.CARROT * math.cos(phi), y + charge.CARROT * math.sin(phi)),
                    robot.max_speed, robot, charge.CHARGE_GAIN)


def test_the_berth_turns_the_charge_fully_away_from_a_teammate_beside_its_way():
    # Robot 2 behind the ball on its line to the goal; its teammate 0.15 m ahead on its left,
    # 8 cm off its way (a gap of 0.095 m: beyond the full-weight 0.035 m, a partial turn
    # right without a berth). With berth 0.1 m it is within the full weight: it heads
    # straight away from the teammate.
    own = [(0.04, 0.65, math.pi / 2), (0.55, 0.73, 0.0), (0.4, 0.65, 0.0)]
    assert turn(0.0, own) < -0.05  # turned right, away from it, partly
    assert away_from(0.55, 0.73, own[2]) == pytest.approx(charge.charge(
        DiffDrive(), 2, own[2], frame(own), 0.15, berth=0.1))
    assert away_from(0.55, 0.73, own[2]) != pytest.approx(charge.charge(
        DiffDrive(), 2, own[2], frame(own), 0.15, berth=0.0))
    # Nobody near its way: the berth changes nothing.
    clear = [(0.04, 0.65, math.pi / 2), (0.2, 0.2, 0.0), (0.4, 0.65, 0.0)]
    assert turn(0.1, clear) == pytest.approx(turn(0.0, clear))
    assert turn(0.0, clear) == pytest.approx(0.0, abs=1e-9)  # straight on at the ball


def test_the_berth_turns_the_charge_away_from_an_opponent_away_from_the_ball_only():
    # An opponent where the teammate was: farther than ``contest`` from the ball, so avoided
    # by the berth as the teammate is; at the ball (within ``contest``) it is contested,
    # berth or none.
    own = [(0.04, 0.65, math.pi / 2), (0.2, 0.2, 0.0), (0.4, 0.65, 0.0)]
    beside = [(0.55, 0.73, 0.0)] + FAR[:2]
    assert away_from(0.55, 0.73, own[2]) == pytest.approx(charge.charge(
        DiffDrive(), 2, own[2], frame(own, beside), 0.15, berth=0.1))
    at_ball = [(0.83, 0.65, 0.0)] + FAR[:2]
    assert turn(0.1, own, at_ball) == pytest.approx(turn(0.0, own, at_ball))



def test_the_attacker_charges_with_its_berth():
    # Robot 2, the attacker, charging with an opponent away from the ball beside its way.
    own = [(0.04, 0.65, math.pi / 2), (0.2, 0.2, 0.0), (0.4, 0.65, 0.0)]
    beside = [(0.55, 0.73, 0.0)] + FAR[:2]
    by_field = charge.charge(DiffDrive(), 2, own[2], frame(own, beside), 0.15, berth=0.1)
    assert Roles(charge=10.0, berth=0.1).act(frame(own, beside))[2] == pytest.approx(by_field)
    assert Roles(charge=10.0, berth=0.0).act(frame(own, beside))[2] != pytest.approx(by_field)


@pytest.mark.parametrize("spec", ["pfnav[berth=-0.1]", "pfnav[berth=2]", "pfnav[berth=nan]"])
def test_a_bad_berth_is_one_line(spec):
    with pytest.raises(PfnavError, match="berth") as info:
        make(spec, option="--blue")
    assert "\n" not in str(info.value) and str(info.value).startswith("--blue: ")
