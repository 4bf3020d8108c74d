"""The differential drive's exact arc, its wheel speeds and its limits."""

import math

import numpy as np
import pytest

import pfnav
from pfnav.robot.drive import DiffDrive, arc, limit, wheels


def test_equal_wheels_drive_a_straight_line():
    x, y, th = arc(0.1, 0.2, math.radians(30), 0.5, 0.5, 0.075, 2.0)
    assert (x, y) == pytest.approx((0.1 + math.cos(math.radians(30)),
                                    0.2 + math.sin(math.radians(30))), abs=1e-12)
    assert th == pytest.approx(math.radians(30), abs=1e-15)


def test_opposite_wheels_turn_on_the_spot():
    x, y, th = arc(0.5, 0.5, 0.0, -0.3, 0.3, 0.075, 0.1)
    assert (x, y) == pytest.approx((0.5, 0.5), abs=1e-15)
    assert th == pytest.approx(0.6 / 0.075 * 0.1)


@pytest.mark.parametrize("left,right", [(0.2, 0.6), (0.9, -0.1), (-0.5, -0.2), (1.2, 1.1999)])
def test_an_arc_keeps_its_radius_and_matches_fine_euler_steps(left, right):
    track, dt = 0.075, 0.05
    x, y, th = arc(0.0, 0.0, 0.0, left, right, track, dt)
    radius = track / 2 * (right + left) / (right - left)
    centre = (0.0, radius)  # left of the start's heading
    assert math.hypot(x - centre[0], y - centre[1]) == pytest.approx(abs(radius), rel=1e-9)
    # The exact arc is the limit of ever finer Euler steps.
    ex, ey, et = 0.0, 0.0, 0.0
    n = 200_000
    v, w = (left + right) / 2, (right - left) / track
    for _ in range(n):
        ex += v * math.cos(et) * dt / n
        ey += v * math.sin(et) * dt / n
        et += w * dt / n
    assert (x, y, th) == pytest.approx((ex, ey, et), abs=1e-6)


def test_a_nearly_straight_arc_has_no_cancellation():
    x, y, th = arc(0.0, 0.0, 0.0, 1.0, 1.0 + 1e-12, 0.075, 1 / 60)
    assert x == pytest.approx(1 / 60, rel=1e-12) and abs(y) < 1e-12


def test_wheels_give_the_speed_and_turn_asked():
    left, right = wheels(0.4, 2.0, 0.075)
    assert ((left + right) / 2, (right - left) / 0.075) == pytest.approx((0.4, 2.0))


def test_limits_hold_and_keep_the_curvature():
    robot = DiffDrive()
    dt = 1 / 60
    left, right = limit(3.0, 1.5, 0.0, 0.0, robot, dt)
    step = robot.max_accel * dt
    assert max(abs(left), abs(right)) == pytest.approx(step)
    assert right / left == pytest.approx(0.5)
    # Given time, the speed cap holds with the same ratio.
    last = (0.0, 0.0)
    for _ in range(100):
        last = limit(3.0, 1.5, *last, robot, dt)
    assert last == pytest.approx((robot.max_speed, robot.max_speed / 2))


@pytest.mark.parametrize("key", ["size", "track", "wheel_radius", "max_speed", "max_accel"])
@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf])
def test_bad_robot_values_are_refused_by_name(key, bad):
    with pytest.raises(pfnav.ScenarioError) as info:
        DiffDrive(**{key: bad})
    assert info.value.key == f"robot.{key}"


def test_the_defaults_are_a_vss_robot():
    r = DiffDrive()
    assert (r.size, r.track, r.wheel_radius, r.max_speed) == (0.075, 0.075, 0.026, 1.2)
    assert r.reach == pytest.approx(0.075 / math.sqrt(2))
    assert np.isfinite(r.max_accel) and r.max_accel > 0
