import math

import numpy as np
import pytest

from pfnav.soccer import field


def test_the_outline_is_the_vsss_field_with_its_corners_and_goals():
    pts = np.array(field.outline())
    assert pts[:, 0].min() == pytest.approx(-0.1) and pts[:, 0].max() == pytest.approx(1.6)
    assert pts[:, 1].min() == 0.0 and pts[:, 1].max() == 1.3
    # Anticlockwise (positive area): the field, 1.5 x 1.3, less four 7 cm corner
    # triangles, plus two goals 0.4 x 0.1.
    x, y = pts[:, 0], pts[:, 1]
    area = 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)
    assert area == pytest.approx(1.5 * 1.3 - 4 * 0.5 * 0.07 ** 2 + 2 * 0.04)


@pytest.mark.parametrize("point,inside", [
    ((0.75, 0.65), True), ((0.01, 0.01), False),  # a corner triangle
    ((-0.05, 0.65), True), ((-0.05, 0.3), False),  # in the goal; beside it
    ((1.55, 0.65), True), ((1.55, 1.0), False), ((0.75, 1.31), False),
])
def test_inside(point, inside):
    assert field.inside(*point) is inside


def test_inside_with_a_margin_keeps_off_the_walls():
    assert field.inside(0.75, 0.02) and not field.inside(0.75, 0.02, margin=0.03)


def test_the_mirror_is_a_half_turn_and_its_own_inverse():
    poses = [(0.2, 0.3, 0.5), (1.4, 1.2, -2.0)]
    once = field.mirror_poses(poses)
    assert once[0][:2] == pytest.approx((1.3, 1.0))
    assert once[0][2] == pytest.approx(0.5 - math.pi)
    assert np.array(field.mirror_poses(once)) == pytest.approx(np.array(poses))


def test_goal_areas():
    assert field.in_goal_area(0.1, 0.65, left=True)
    assert not field.in_goal_area(0.1, 0.65, left=False)
    assert field.in_goal_area(1.45, 0.4, left=False)
    assert not field.in_goal_area(0.2, 0.65, left=True)
