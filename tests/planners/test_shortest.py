"""The exact reference: hand-computed shortest paths and the yes/no decision."""

import math

import numpy as np
import pytest

import pfnav
from pfnav.geometry import Obstacle, ObstacleArrays, body_distance
from pfnav.planners.shortest import decide, grown_polygon, scenario_reference
from pfnav.scenarios.traps import gap_wall

FIELD = (1.5, 1.3)


def arrays(*obstacles):
    return ObstacleArrays.from_obstacles(obstacles)


def test_no_obstacle_is_the_straight_line():
    ref = decide((0.2, 0.3), (1.1, 0.9), arrays(), FIELD, 0.05)
    assert ref.solvable
    assert ref.length == pytest.approx(math.dist((0.2, 0.3), (1.1, 0.9)), abs=1e-12)
    assert ref.lower == pytest.approx(ref.length, abs=1e-12)


def test_one_disc_in_the_way_is_two_tangents_and_an_arc():
    # A point grown by R, start and goal at D on either side: by hand,
    # L = 2·sqrt(D² − R²) + R·(π − 2·acos(R/D)).
    R, D = 0.1, 0.3
    hand = 2 * math.sqrt(D * D - R * R) + R * (math.pi - 2 * math.acos(R / D))
    ref = decide((0.75 - D, 0.65), (0.75 + D, 0.65), arrays(Obstacle((0.75, 0.65))), FIELD, R)
    assert ref.lower <= hand <= ref.length
    assert ref.length == pytest.approx(hand, rel=1e-3)
    # Not the straight line, which crosses the disc.
    assert ref.length > 2 * D + 0.01


def test_one_square_in_the_way_by_hand():
    # Square of half side 0.05 at (0.75, 0.65), grown by 0.05, start and goal 0.3 from its
    # centre on its axis: tangent 0.25 to the corner arc, arc 0.05·atan2-angle 2·11.31°,
    # the flat top 0.1, then the same mirrored.
    ref = decide((0.45, 0.65), (1.05, 0.65), arrays(Obstacle((0.75, 0.65), "square", 0.1)),
                 FIELD, 0.05)
    arc = 0.05 * 2 * math.atan2(0.05, 0.25)
    hand = 2 * (0.25 + arc) + 0.1
    assert ref.lower <= hand <= ref.length
    assert ref.length == pytest.approx(hand, rel=1e-3)


def test_a_grown_obstacle_across_the_field_leaves_no_path():
    wide = arrays(Obstacle((0.75, 0.65), "disc", 1.1))  # radius 0.55 + 0.1 > half the width
    assert not decide((0.1, 0.65), (1.4, 0.65), wide, FIELD, 0.1).solvable
    # The same obstacle with a smaller robot leaves a way round.
    assert decide((0.05, 0.65), (1.45, 0.65), wide, FIELD, 0.04).solvable


def test_start_inside_a_grown_obstacle_has_no_path():
    ref = decide((0.70, 0.65), (1.2, 0.65), arrays(Obstacle((0.75, 0.65))), FIELD, 0.1)
    assert not ref.solvable and ref.path is None and math.isinf(ref.length)


def test_the_reference_path_clears_every_body_by_the_reach():
    obstacles = arrays(Obstacle((0.6, 0.6), "square", 0.075, 0.3),
                       Obstacle((0.8, 0.7), "square", 0.075), Obstacle((0.7, 0.4), "disc", 0.06))
    ref = decide((0.3, 0.5), (1.1, 0.6), obstacles, FIELD, 0.053)
    assert ref.solvable
    pts = np.vstack([a + np.linspace(0, 1, 200)[:, None] * (b - a)
                     for a, b in zip(ref.path[:-1], ref.path[1:])])
    d, _ = body_distance(obstacles, pts)
    assert d.min() >= 0.053 - 1e-9


def test_outer_polygon_holds_the_grown_body_and_inner_lies_in_it():
    for kind, size in ((2, 0.075), (1, 0.05), (0, 0.0)):
        o = arrays(Obstacle((0.5, 0.5), ["point", "disc", "square"][kind], size, 0.4))
        outer = grown_polygon(int(o.kinds[0]), o.centers[0], float(o.half[0]),
                              float(o.cos[0]), float(o.sin[0]), 0.05, 8, True)
        inner = grown_polygon(int(o.kinds[0]), o.centers[0], float(o.half[0]),
                              float(o.cos[0]), float(o.sin[0]), 0.05, 8, False)
        d_out, _ = body_distance(o, outer)
        d_in, _ = body_distance(o, inner)
        assert d_out.min() >= 0.05 - 1e-12  # outer vertices outside the grown body
        assert np.allclose(d_in, 0.05)  # inner vertices on it
        radius = 0.05 + (0.0 if kind == 2 else float(o.half[0]))  # of the arcs
        assert d_out.max() <= radius / math.cos(math.pi / 32) - (radius - 0.05) + 1e-12


@pytest.mark.parametrize("gap,solvable", [(1.30, False), (1.40, False), (1.43, True), (2.0, True)])
def test_a_gap_opens_exactly_at_the_discs_diameter(gap, solvable):
    # The enclosing disc has diameter √2 robot widths: 1.414.
    s = gap_wall(3, gap=gap)
    assert scenario_reference(s).solvable is solvable


def test_compiled_visibility_equals_the_numpy_tests():
    # roadmap() runs the compiled twin of the box + separating-axis tests unless
    # engine="reference"; the two must block the very same segments.
    from pfnav.planners.compiled import visibility
    from pfnav.planners.shortest import EPS, _segments_blocked, grown_polygons, visible

    rng = np.random.default_rng(3)
    bodies = ObstacleArrays.from_obstacles(
        Obstacle(tuple(rng.uniform(0.2, 1.3, 2)), ["point", "disc", "square"][k % 3],
                 float(rng.uniform(0.02, 0.1)), float(rng.uniform(-3, 3))) for k in range(7))
    polys = grown_polygons(bodies, 0.053, k=8, outer=True)
    p = rng.uniform(0.0, 1.5, (4000, 2))
    q = rng.uniform(0.0, 1.5, (4000, 2))
    q[:200] = p[:200]  # zero-length segments too
    expected = np.ones(len(p), bool)
    for poly in polys:
        expected &= ~_segments_blocked(p, q, poly)
    got = np.ones(len(p), bool)
    visibility.visible(p, q, polys, EPS, got)
    ref = np.ones(len(p), bool)
    visible(p, q, polys, EPS, ref)  # the reference, with its box pre-test
    assert 0 < expected.sum() < len(p)
    np.testing.assert_array_equal(got, expected)
    np.testing.assert_array_equal(ref, expected)


def test_subgoals_plans_the_same_with_either_engine():
    s = pfnav.load_scenario("paper-3")
    a = pfnav.plan(s, method="subgoals")
    b = pfnav.plan(s, method="subgoals", engine="reference")
    assert a.reached and a.outcome is b.outcome
    np.testing.assert_allclose(a.path, b.path, rtol=0, atol=1e-9)


@pytest.mark.parametrize("n", [1, 2, 3, 7, 50])
@pytest.mark.parametrize("rows", [1, 3, 1000])
def test_pair_blocks_are_the_upper_triangle_in_order(n, rows):
    from pfnav.planners.shortest import _pair_rows

    i, j = np.triu_indices(n, k=1)
    parts = [_pair_rows(n, a, a + rows) for a in range(0, n, rows)]
    np.testing.assert_array_equal(np.concatenate([p[0] for p in parts]), i)
    np.testing.assert_array_equal(np.concatenate([p[1] for p in parts]), j)


def test_small_pair_blocks_give_the_same_graph(monkeypatch):
    from pfnav.planners import shortest

    s = pfnav.load_scenario("paper-3")
    whole, whole_ref = pfnav.plan(s, method="subgoals"), scenario_reference(s)
    monkeypatch.setattr(shortest, "PAIRS_BLOCK", 50)
    blocks, blocks_ref = pfnav.plan(s, method="subgoals"), scenario_reference(s)
    np.testing.assert_array_equal(whole.path, blocks.path)
    assert blocks_ref.solvable and blocks_ref.length == whole_ref.length
    np.testing.assert_array_equal(blocks_ref.path, whole_ref.path)
