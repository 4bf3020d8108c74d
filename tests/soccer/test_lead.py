import math
from collections import deque

import pytest

from pfnav.errors import PfnavError
from pfnav.robot.drive import DiffDrive, limit, wheels
from pfnav.soccer.lead import Lead
from pfnav.soccer.match import MatchConfig, play
from pfnav.soccer.strategy import TeamFrame
from pfnav.soccer.teams import make

ROBOT = DiffDrive()
DT = 1.0 / 60.0
STEP = ROBOT.max_accel * DT  # the most a wheel's speed changes in a tick


def frame(own, opponents=((1.0, 0.3, 0.0),) * 3, velocities=((0.0, 0.0),) * 3,
          ball=(0.75, 0.65), ball_velocity=(0.0, 0.0)):
    still = [(0.0, 0.0)] * 3
    return TeamFrame(0.0, list(own), list(opponents), still, list(velocities), ball,
                     ball_velocity, (0, 0))


def test_no_lead_and_no_command_yet_give_the_frame_as_it_is():
    f = frame([(0.2, 0.3, 0.0)] * 3)
    assert Lead(ROBOT, 60.0, 0).ahead(f) is f
    lead = Lead(ROBOT, 60.0, 3)
    assert lead.ahead(f) is f  # nothing sent since the robots were put down
    lead.sent_now([(1.0, 1.0)] * 3)
    assert lead.ahead(f) is not f
    lead.reset()
    assert lead.ahead(f) is f


def test_own_robots_go_on_along_the_commands_sent_as_the_wheels_let_them_act():
    lead = Lead(ROBOT, 60.0, 2)
    for _ in range(5):  # only the last two count
        lead.sent_now([(1.2, 1.2), (-1.2, -1.2), (0.0, 0.0)])
    ahead = lead.ahead(frame([(0.5, 0.5, 0.0), (0.5, 0.5, 0.5 * math.pi), (0.5, 0.5, 1.0)]))
    # From rest the wheels gain STEP a tick: 4 STEP and 5 STEP in the last two.
    run = (4 + 5) * STEP * DT
    assert ahead.own[0] == pytest.approx((0.5 + run, 0.5, 0.0))
    assert ahead.own[1] == pytest.approx((0.5, 0.5 - run, 0.5 * math.pi))
    assert ahead.own[2] == pytest.approx((0.5, 0.5, 1.0))
    assert ahead.own_velocities[0] == pytest.approx((5 * STEP, 0.0))
    assert ahead.own_velocities[1][1] == pytest.approx(-5 * STEP)


def test_a_turn_is_followed_on_its_arc_and_the_heading_stays_wrapped():
    lead = Lead(ROBOT, 60.0, 3)
    left, right = wheels(0.3, 6.0, ROBOT.track)
    lead.wheels = [(left, right)] * 3  # already turning: no acceleration limit met
    for _ in range(3):
        lead.sent_now([(left, right)] * 3)
    start = (0.5, 0.5, math.pi - 0.1)
    x, y, theta = lead.ahead(frame([start] * 3)).own[0]
    turned = start[2] + 3 * 6.0 * DT  # past π: wrapped to the negative side
    assert theta == pytest.approx(turned - 2.0 * math.pi)
    # Each tick along its chord, at the heading half way through the tick (as the
    # physics moves a robot's control body).
    mids = [start[2] + (i + 0.5) * 6.0 * DT for i in range(3)]
    assert x == pytest.approx(0.5 + sum(0.3 * DT * math.cos(a) for a in mids), abs=1e-12)
    assert y == pytest.approx(0.5 + sum(0.3 * DT * math.sin(a) for a in mids), abs=1e-12)


def test_opponents_and_the_ball_go_on_along_their_velocities_for_as_long():
    lead = Lead(ROBOT, 60.0, 3)
    lead.sent_now([(0.0, 0.0)] * 3)
    lead.sent_now([(0.0, 0.0)] * 3)  # two of three ticks known: two looked ahead
    f = frame([(0.2, 0.3, 0.0)] * 3, opponents=[(1.0, 0.3, 0.4)] * 3,
              velocities=[(0.6, -0.3), (0.0, 0.0), (-1.2, 0.0)], ball=(0.75, 0.65),
              ball_velocity=(1.5, 0.9))
    ahead = lead.ahead(f)
    h = 2 * DT
    assert ahead.opponents[0] == pytest.approx((1.0 + 0.6 * h, 0.3 - 0.3 * h, 0.4))
    assert ahead.opponents[1] == pytest.approx((1.0, 0.3, 0.4))
    assert ahead.opponents[2] == pytest.approx((1.0 - 1.2 * h, 0.3, 0.4))
    assert ahead.ball == pytest.approx((0.75 + 1.5 * h, 0.65 + 0.9 * h))
    assert ahead.ball_velocity == f.ball_velocity and ahead.t == f.t


def _overshoot(delay: int, ahead: int) -> float:
    """A robot driven onto the line y = 0.6 from y = 0.3 by a proportional control on its
    y, seeing itself ``delay`` ticks late, on the frame brought ``ahead`` ticks on: how
    far past the line it goes (m)."""
    lead = Lead(ROBOT, 60.0, ahead)
    pose = (0.5, 0.3, 0.5 * math.pi)
    seen = deque([pose] * (delay + 1), maxlen=delay + 1)
    last = (0.0, 0.0)
    peak = 0.0
    for _ in range(180):
        shown = lead.ahead(frame([seen[0]] * 3))
        v = max(-1.2, min(1.2, 12.0 * (0.6 - shown.own[0][1])))
        command = [(v, v)] * 3
        lead.sent_now(command)
        last = limit(v, v, last[0], last[1], ROBOT, DT)
        x, y, theta = pose
        pose = (x, y + 0.5 * (last[0] + last[1]) * DT, theta)
        seen.append(pose)
        peak = max(peak, pose[1] - 0.6)
    return peak


def test_looking_ahead_by_the_delay_and_the_tick_takes_the_overshoot_out():
    late = _overshoot(delay=6, ahead=0)
    assert late > 0.02  # steered by where it was: it goes well past
    assert _overshoot(delay=6, ahead=7) < 0.1 * late
    assert _overshoot(delay=0, ahead=1) < 0.002


def test_the_lead_setting_is_checked_and_a_match_with_it_is_the_same_each_time():
    for bad, says in (("pfnav[lead=1.5]", "whole number"), ("pfnav[lead=-1]", "greater"),
                      ("pfnav[lead=61]", "less")):
        with pytest.raises(PfnavError, match=says):
            make(bad)
    config = MatchConfig(seconds=4.0, seed=3, blue="pfnav[lead=3]", noise_m=0.002,
                         delay_ticks=2)
    a, b = play(config), play(config)
    assert a.report(timing=False) == b.report(timing=False)
    assert all(math.isfinite(v) for t in a.ticks for p in t[1] for v in p)


@pytest.mark.slow
def test_with_the_camera_two_frames_late_the_lead_halves_the_touches_pfnav_starts():
    # The touches it causes away from the ball (both robots over 0.15 m from it): since
    # the attacker's charge contests the ball, touches at the ball are play, not a late
    # camera's (all of them: 53 late, 33 ahead; away from the ball 18 and 8).
    def touches(spec: str) -> int:
        return sum(play(MatchConfig(seconds=20.0, seed=s, blue=spec, yellow="chaser",
                                    delay_ticks=2, blue_left=s % 2 == 0),
                        record=False).caused_away(0) for s in range(8))

    late, ahead = touches("pfnav"), touches("pfnav[lead=3]")
    assert late >= 10  # steered by where the robots were, it runs into them
    assert ahead <= 0.6 * late
