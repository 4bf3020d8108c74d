import math

import numpy as np
import pytest

from pfnav.soccer import field
from pfnav.soccer.match import MatchConfig, play
from pfnav.soccer.physics import TOLERANCE, Physics

FAR = [(0.2, 0.2, 0.0), (0.2, 1.1, 0.0), (0.4, 1.1, 0.0), (1.3, 0.2, 0.0), (1.3, 1.1, 0.0),
       (1.1, 1.1, 0.0)]


def _run(physics, commands, ticks):
    for _ in range(ticks):
        physics.step(commands)


def test_a_robot_follows_its_wheels_in_free_space():
    p = Physics()
    p.place(np.array([(0.4, 0.65, 0.0)] + FAR[1:]), (1.0, 1.2))
    cmd = [(0.6, 0.6)] + [(0.0, 0.0)] * 5
    _run(p, cmd, 60)  # 1 s: accelerating at 7.6 m/s² takes 5 ticks
    poses, _, _ = p.state()
    x, y, th = poses[0]
    assert x - 0.4 == pytest.approx(0.6 * (1.0 - 0.5 * 0.6 / 7.6), abs=0.01)
    assert y == pytest.approx(0.65, abs=1e-3) and th == pytest.approx(0.0, abs=0.01)


def test_a_turn_on_the_spot_keeps_the_centre():
    p = Physics()
    p.place(np.array([(0.5, 0.65, 0.0)] + FAR[1:]), (1.0, 1.2))
    cmd = [(-0.3, 0.3)] + [(0.0, 0.0)] * 5
    _run(p, cmd, 30)
    poses, _, _ = p.state()
    omega = 0.6 / 0.075
    assert poses[0][0] == pytest.approx(0.5, abs=2e-3)
    assert poses[0][1] == pytest.approx(0.65, abs=2e-3)
    # 0.5 s at 8 rad/s, less the ramp of the wheels' acceleration (about 2 ticks).
    expected = math.atan2(math.sin(omega * (0.5 - 0.02)), math.cos(omega * (0.5 - 0.02)))
    assert poses[0][2] == pytest.approx(expected, abs=0.1)


def test_the_wheels_are_held_to_the_limits():
    p = Physics()
    p.place(np.array(FAR), (1.0, 1.2))
    p.step([(5.0, -5.0)] * 6)
    step = p.robot.max_accel / 60.0
    assert np.abs(p.wheels).max() == pytest.approx(step)
    _run(p, [(5.0, 4.0)] * 6, 120)
    assert np.abs(p.wheels).max() == pytest.approx(p.robot.max_speed)


def test_a_rolling_ball_slows_by_its_friction_and_bounces_off_the_walls():
    p = Physics(rolling=0.3)
    p.place(np.array(FAR), (0.75, 0.65), (1.0, 0.0))
    _run(p, [(0.0, 0.0)] * 6, 30)
    _, _, v = p.state()
    assert v[0] == pytest.approx(1.0 - 0.3 * 0.5, abs=0.01)
    p.place(np.array(FAR), (1.2, 1.0), (3.0, 0.0))  # hard into the right wall, off the goal
    xs, vs = [], []
    for _ in range(30):
        p.step([(0.0, 0.0)] * 6)
        xs.append(p.state()[1][0])
        vs.append(p.state()[2][0])
    assert max(xs) <= field.LENGTH - field.BALL_RADIUS + TOLERANCE
    back = [v for v in vs if v < 0.0]  # it came back, slower: the wall's restitution 0.6
    assert back and 0.4 * 3.0 < -back[0] < 0.8 * 3.0


def test_a_contact_is_counted_once_and_laid_on_the_robot_that_drove_into_the_other():
    p = Physics()
    poses = [(0.5, 0.65, 0.0), (0.7, 0.65, 0.0)] + FAR[2:]
    p.place(np.array(poses), (1.0, 1.2))
    cmd = [(0.8, 0.8)] + [(0.0, 0.0)] * 5
    _run(p, cmd, 40)
    assert len(p.contacts) == 1
    tick, a, b, fault, _away = p.contacts[0]
    assert {a, b} == {0, 1} and fault == 0


def test_a_robot_spinning_into_another_is_the_one_at_fault():
    p = Physics()
    poses = [(0.5, 0.65, 0.0), (0.585, 0.65, 0.0)] + FAR[2:]  # 1 cm apart, face to face
    p.place(np.array(poses), (1.0, 1.2))
    _run(p, [(1.0, -1.0)] + [(0.0, 0.0)] * 5, 30)
    # The first touch is the spinning robot's; the one standing is never alone at fault
    # (a later touch, as it rocks back, may be laid on both).
    assert p.contacts and p.contacts[0][3] == 0
    assert all(c[3] != 1 for c in p.contacts)


@pytest.mark.slow
def test_no_robot_overlaps_a_wall_or_another_beyond_the_tolerance_in_a_rough_match(
        monkeypatch):
    worst = []
    step = Physics.step

    def checked(self, commands):
        step(self, commands)
        worst.append(self.overlap())

    monkeypatch.setattr(Physics, "step", checked)
    result = play(MatchConfig(seconds=20.0, blue="chaser", yellow="chaser", seed=1),
                  record=True)
    assert len(result.contacts) > 20  # it was rough
    assert 0.0 < max(worst) <= TOLERANCE
    # and nobody left the field
    for _, poses, _ball, _, _ in result.ticks:
        for x, y, _ in poses:
            assert field.inside(x, y)
