import math

import numpy as np
import pytest

from pfnav.fields import Attractive, Repulsive, Sum, Walls
from pfnav.geometry import Obstacle, ObstacleArrays, body_distance

OBSTACLES = ObstacleArrays.from_obstacles([
    Obstacle((0.5, 0.5), "point"),
    Obstacle((0.7, 0.45), "disc", 0.06),
    Obstacle((0.55, 0.68), "square", 0.075, 0.3),
])


def numeric_gradient(field, q, h=1e-7):
    q = np.asarray(q, dtype=float)
    g = np.zeros_like(q)
    for k in range(2):
        e = np.zeros(2)
        e[k] = h
        g[..., k] = (field.value(q + e) - field.value(q - e)) / (2 * h)
    return g


FIELDS = {
    "attractive": Attractive((0.1, 1.2), 1.0),
    "repulsive-center": Repulsive(OBSTACLES, 2.82, 0.14, "center"),
    "repulsive-body": Repulsive(OBSTACLES, 2.82, 0.14, "body", 0.053),
    "walls": Walls((1.5, 1.3), 2.82, 0.14),
}


@pytest.mark.parametrize("name", FIELDS)
def test_gradient_matches_finite_differences(name):
    field = FIELDS[name]
    rng = np.random.default_rng(1)
    q = np.column_stack([rng.uniform(0.35, 0.85, 600), rng.uniform(0.3, 0.85, 600)])
    # Stay 5 mm clear of the bodies, where the distance floor (a guard) flattens U.
    q = q[(body_distance(OBSTACLES, q)[0] - 0.053 > 0.005).all(axis=-1)]
    assert len(q) > 300
    analytic = field.gradient(q)
    numeric = numeric_gradient(field, q)
    scale = np.maximum(1.0, np.abs(analytic))
    close = np.abs(analytic - numeric) <= 1e-4 * scale
    assert close.mean() > 0.99, f"{(~close).sum()} of {len(q)} points disagree"


def test_sum_is_the_sum_of_its_terms():
    total = FIELDS["attractive"] + FIELDS["repulsive-center"] + FIELDS["walls"]
    assert isinstance(total, Sum) and len(total.parts) == 3
    q = np.array([[0.45, 0.52], [1.4, 0.05]])
    expected = sum(FIELDS[k].gradient(q) for k in ("attractive", "repulsive-center", "walls"))
    np.testing.assert_allclose(total.gradient(q), expected)
    np.testing.assert_allclose(total.force(q), -expected)


def test_attractive_is_eq_2():
    f = Attractive((0.1, 1.2), 2.0)
    assert f.value(np.array([0.4, 0.8])) == pytest.approx(0.5 * 2.0 * (0.3**2 + 0.4**2))
    np.testing.assert_allclose(f.gradient(np.array([0.4, 0.8])), [0.6, -0.8])


def test_repulsion_is_eq_3_inside_and_zero_beyond_d0():
    one = ObstacleArrays.from_obstacles([Obstacle((0.5, 0.5), "point")])
    f = Repulsive(one, eta=2.82, d0=0.14)
    d = 0.1
    q = np.array([0.5 + d, 0.5])
    assert f.value(q) == pytest.approx(0.5 * 2.82 * (1 / d - 1 / 0.14) ** 2)
    np.testing.assert_allclose(f.gradient(q), [-2.82 * (1 / d - 1 / 0.14) / d**2, 0.0])
    t = np.linspace(0, 2 * math.pi, 50)
    for r in (0.1400001, 0.2, 1.0):
        ring = np.column_stack([0.5 + r * np.cos(t), 0.5 + r * np.sin(t)])
        assert np.all(f.value(ring) == 0.0)
        assert np.all(f.gradient(ring) == 0.0)


def test_repulsion_stays_finite_on_and_inside_a_body():
    f = Repulsive(OBSTACLES, 2.82, 0.14, "body", 0.053)
    q = np.array([[0.5, 0.5], [0.7, 0.45], [0.55, 0.68], [0.56, 0.69]])
    assert np.all(np.isfinite(f.value(q)))
    assert np.all(np.isfinite(f.gradient(q)))


def test_fields_broadcast_over_grids():
    f = FIELDS["attractive"] + FIELDS["repulsive-center"]
    x, y = np.meshgrid(np.linspace(0, 1.5, 7), np.linspace(0, 1.3, 5))
    grid = np.stack([x, y], axis=-1)
    assert f.value(grid).shape == (5, 7)
    assert f.gradient(grid).shape == (5, 7, 2)
    assert f.value(grid[2, 3]) == pytest.approx(f.value(grid)[2, 3])
