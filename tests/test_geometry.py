import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pfnav.geometry import (
    Obstacle,
    ObstacleArrays,
    World,
    body_distance,
    footprint_gaps,
    square_corners,
    wall_gap,
)


def boundary_samples(shape_poly, n=400):
    """Dense points on a closed polygon's boundary."""
    pts = []
    for a, b in zip(shape_poly, np.roll(shape_poly, -1, axis=0)):
        t = np.linspace(0, 1, n // len(shape_poly), endpoint=False)[:, None]
        pts.append(a + t * (b - a))
    return np.concatenate(pts)


def inside_polygon(points, poly):
    """Inside a convex counter-clockwise polygon."""
    inside = np.ones(len(points), bool)
    for a, b in zip(poly, np.roll(poly, -1, axis=0)):
        cross = (b[0] - a[0]) * (points[:, 1] - a[1]) - (b[1] - a[1]) * (points[:, 0] - a[0])
        inside &= cross >= 0
    return inside


def test_body_distance_of_a_square_by_hand():
    sq = ObstacleArrays.from_obstacles([Obstacle((0.0, 0.0), "square", 0.2)])
    d, g = body_distance(sq, np.array([[0.3, 0.0], [0.4, 0.4], [0.05, 0.0]]))
    np.testing.assert_allclose(d[:, 0], [0.2, math.hypot(0.3, 0.3), -0.05])
    np.testing.assert_allclose(g[0, 0], [1, 0])
    np.testing.assert_allclose(g[1, 0], [math.sqrt(0.5)] * 2)


@settings(max_examples=60, deadline=None)
@given(
    x=st.floats(-0.2, 0.2), y=st.floats(-0.2, 0.2),
    theta=st.floats(-math.pi, math.pi), angle=st.floats(-math.pi, math.pi),
    shape=st.sampled_from(["square", "disc", "point"]),
)
def test_footprint_gap_agrees_with_dense_sampling(x, y, theta, angle, shape):
    half = 0.0375
    ob = Obstacle((0.0, 0.0), shape, 0.075 if shape != "point" else 0.0, angle)
    arrays = ObstacleArrays.from_obstacles([ob])
    pose = np.array([x, y, theta])
    gap = float(footprint_gaps(pose, half, arrays)[0])
    robot = square_corners(pose, half)
    robot_edge = boundary_samples(robot)
    if shape == "square":
        other = square_corners((0.0, 0.0, angle), half)
        other_edge = boundary_samples(other)
        overlap = inside_polygon(robot_edge, other).any() or inside_polygon(other_edge, robot).any()
        distance = np.min(np.linalg.norm(robot_edge[:, None] - other_edge[None], axis=-1))
    else:
        r = ob.half
        centre_inside = inside_polygon(np.zeros((1, 2)), robot)[0]
        edge = np.linalg.norm(robot_edge, axis=1).min()
        overlap = centre_inside or edge < r
        distance = 0.0 if centre_inside else max(0.0, edge - r)
    if distance > 2e-3:
        assert not overlap
        assert gap == pytest.approx(distance, abs=2e-3)
    elif overlap and distance == 0.0:
        assert gap <= 1e-3


def test_world_collision_names_what_was_hit():
    world = World((1.5, 1.3), ObstacleArrays.from_obstacles(
        [Obstacle((0.5, 0.5), "square", 0.075), Obstacle((1.0, 0.5), "disc", 0.1)]), 0.075)
    assert world.collision((0.3, 0.3, 0.0)) is None
    assert world.collision((0.56, 0.5, 0.0)) == 0
    assert world.collision((0.5, 0.575, math.pi / 4)) == 0  # corner into the square
    assert world.collision((0.5, 0.58, 0.0)) is None  # flat faces 5 mm apart
    assert world.collision((1.08, 0.5, 0.0)) == 1
    assert world.collision((0.02, 0.5, 0.0)) == -1
    assert world.collision((1.46, 1.26, math.pi / 4)) == -1
    assert wall_gap((0.75, 0.65, 0.0), 0.0375, (1.5, 1.3)) == pytest.approx(0.65 - 0.0375)


@pytest.mark.slow
def test_pose_gaps_memory_grows_with_the_path_not_with_the_path_times_the_bodies():
    import tracemalloc

    from pfnav.geometry import pose_gaps

    rng = np.random.default_rng(5)
    bodies = ObstacleArrays.from_obstacles(
        Obstacle((float(x), float(y)), "square", 0.075, float(a))
        for x, y, a in rng.uniform(0, 10, (2000, 3)))
    poses = np.column_stack([rng.uniform(0, 10, (4000, 2)), rng.uniform(-3, 3, 4000)])
    tracemalloc.start()
    smallest, first = pose_gaps(poses, 0.0375, bodies)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    # All the gaps at once would be 4000 x 2000 x 8 B = 64 MB, and several times that
    # in the separating-axis temporaries.
    assert peak < 64e6, peak
    assert smallest.shape == first.shape == (4000,)
