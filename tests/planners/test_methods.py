"""The local-minimum methods: paper-3 solved, navigation functions without minima."""

import math

import numpy as np
import pytest
from typer.testing import CliRunner

import pfnav
from pfnav import Outcome
from pfnav.cli import app
from pfnav.geometry import Obstacle
from pfnav.planners import METHODS
from pfnav.planners.chain import first_collision
from pfnav.planners.navfn import (
    GRID_STEP,
    GridField,
    _grid_and_component,
    harmonic_field,
    harmonic_potential,
    occupancy,
    travel_time,
)
from pfnav.scenarios import Scenario

ESCAPES = [m for m in METHODS if m != "paper"]
REQUIRED = {"paper", "random-walk", "virtual-obstacle", "subgoals", "navfn", "harmonic"}


def well_formed(scenario, result):
    path = result.path
    assert path.ndim == 2 and path.shape[1] == 3 and len(path) >= 1
    assert np.isfinite(path).all()
    np.testing.assert_allclose(path[0, :2], scenario.start[:2])
    if result.reached:
        assert math.dist(path[-1, :2], scenario.goal) <= scenario.tolerance
        assert first_collision(scenario.world(), path) is None
        assert result.min_clearance is None or result.min_clearance >= 0.0


@pytest.fixture(scope="module")
def paper3():
    s = pfnav.load_scenario("paper-3")
    return s, {m: pfnav.plan(s, method=m) for m in METHODS}


def test_every_required_method_is_registered():
    assert REQUIRED <= set(METHODS)


def test_paper_3_is_trapped_with_the_paper_and_solved_by_every_other_method(paper3):
    s, results = paper3
    assert results["paper"].outcome is Outcome.LOCAL_MINIMUM
    for name in ESCAPES:
        r = results[name]
        assert r.outcome is Outcome.REACHED, (name, r.summary())
        assert r.method == name
        well_formed(s, r)


def test_heading_stays_tangent_on_chained_paths(paper3):
    s, results = paper3
    for name in ("subgoals", "navfn", "harmonic"):
        path = results[name].path
        step = np.diff(path[:, :2], axis=0)
        moving = np.linalg.norm(step, axis=1) > 0.5 * s.params.delta
        direction = np.arctan2(step[moving, 1], step[moving, 0])
        # θ is the chord of the last steps: within a few degrees of the step's direction,
        # except right at a waypoint's corner.
        err = np.abs(np.angle(np.exp(1j * (path[1:][moving, 2] - direction))))
        assert np.median(err) < math.radians(5), name


def test_random_walk_is_seeded():
    s = pfnav.load_scenario("paper-3")
    a = pfnav.plan(s, method="random-walk", seed=3)
    b = pfnav.plan(s, method="random-walk", seed=3)
    c = pfnav.plan(s, method="random-walk", seed=4)
    np.testing.assert_array_equal(a.path, b.path)
    assert a.path.shape != c.path.shape or not np.array_equal(a.path, c.path)


def test_method_key_in_a_mapping_and_in_plan():
    raw = dict(pfnav.BUILTINS["paper-3"], method="navfn")
    assert pfnav.plan(raw).method == "navfn"
    with pytest.raises(pfnav.ScenarioError, match="allowed: paper"):
        pfnav.plan("paper-3", method="nope")


def test_cli_methods_lists_one_a_line_and_plan_takes_method():
    runner = CliRunner()
    r = runner.invoke(app, ["methods"])
    lines = [ln for ln in r.stdout.splitlines() if ln.strip()]
    names = [ln.split()[0] for ln in lines]
    assert set(names) == set(METHODS) and len(lines) == len(METHODS)
    assert all(len(ln.split(maxsplit=1)) == 2 for ln in lines)
    r = runner.invoke(app, ["plan", "paper-3", "--method", "subgoals"])
    assert r.exit_code == 0 and "reached" in r.stdout
    r = runner.invoke(app, ["plan", "paper-3", "--method", "navfun"])
    assert r.exit_code == 2
    assert "navfn" in r.stderr and "Traceback" not in r.output and len(r.stderr.splitlines()) == 1


def enclosed_ball(**kw):
    """A ball inside a closed ring of robots, face to face: no robot gets there."""
    ring = [(0.75 + 0.1125 * math.cos(a), 0.65 + 0.1125 * math.sin(a))
            for a in np.linspace(0, 2 * math.pi, 11)[:-1]]
    return Scenario(start=(0.2, 0.2, 0.0), goal=(0.75, 0.65),
                    obstacles=tuple(Obstacle(c, "disc", 0.075) for c in ring),
                    name="enclosed", **kw)


def test_every_method_is_bounded_and_returns_an_outcome_when_there_is_no_way():
    s = enclosed_ball(max_steps=600)
    for name in METHODS:
        r = METHODS[name].run(s.replace(method=name))
        assert r.outcome is not Outcome.REACHED, name
        well_formed(s, r)
    assert METHODS["navfn"].run(s).outcome is Outcome.NO_PATH
    assert METHODS["subgoals"].run(s).outcome is Outcome.NO_PATH


def _neighbour_offsets():
    return [(di, dj) for di in (-1, 0, 1) for dj in (-1, 0, 1) if (di, dj) != (0, 0)]


def _shifted(a, di, dj, fill):
    out = np.full_like(a, fill)
    nx, ny = a.shape
    out[max(0, -di):nx - max(0, di), max(0, -dj):ny - max(0, dj)] = \
        a[max(0, di):nx - max(0, -di), max(0, dj):ny - max(0, -dj)]
    return out


@pytest.mark.parametrize("name,h", [("paper-3", GRID_STEP), ("paper-2", 0.01), ("paper-1", 0.01)])
def test_navigation_function_has_no_local_minimum_on_the_free_grid(name, h):
    s = pfnav.load_scenario(name)
    grid, reach, _ = _grid_and_component(s, h)
    t = travel_time(s, grid, reach)
    t_free = np.where(reach, t, np.inf)
    lower = np.zeros(grid.shape, bool)
    for di, dj in _neighbour_offsets():
        lower |= _shifted(t_free, di, dj, np.inf) < t_free
    xy = grid.xy
    goal = np.hypot(xy[..., 0] - s.goal[0], xy[..., 1] - s.goal[1]) <= grid.h * (1 + 1e-9)
    # The goal's own node is the minimum; elsewhere a strictly lower neighbour.
    assert t_free[goal].min() == t_free.min()
    stuck = reach & ~goal & ~lower
    assert reach.sum() > 1000 and not stuck.any(), np.argwhere(stuck)[:5]


def test_harmonic_potential_has_no_interior_minimum_on_the_free_grid():
    s = pfnav.load_scenario("paper-3")
    grid, reach, _ = _grid_and_component(s, 0.01)
    xy = grid.xy
    goal = reach & (np.hypot(xy[..., 0] - s.goal[0], xy[..., 1] - s.goal[1]) <= grid.h)
    psi = harmonic_potential(grid, reach, goal)
    assert ((psi >= 0) & (psi <= 1 + 1e-12)).all()
    psi_free = np.where(reach, psi, -np.inf)
    higher = np.zeros(grid.shape, bool)
    for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)):
        higher |= _shifted(psi_free, di, dj, -np.inf) > psi_free
    assert not (reach & ~goal & ~higher).any()
    # It is harmonic: each unknown node is the mean of its four neighbours.
    inner = reach & ~goal
    mean4 = sum(_shifted(psi, di, dj, 0.0) for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1))) / 4
    assert np.abs((psi - mean4)[inner]).max() < 1e-10


def test_grid_field_gradient_matches_finite_differences():
    rng = np.random.default_rng(0)
    values = rng.normal(size=(12, 9))
    f = GridField(values, 0.1, (0.55, 0.45), cone=0.0)
    q = rng.uniform([0.05, 0.05], [1.05, 0.75], size=(50, 2))
    eps = 1e-7
    num = np.stack([(f.value(q + [eps, 0]) - f.value(q - [eps, 0])) / (2 * eps),
                    (f.value(q + [0, eps]) - f.value(q - [0, eps])) / (2 * eps)], axis=-1)
    np.testing.assert_allclose(f.gradient(q), num, rtol=1e-5, atol=1e-6)
    for p in q[:10]:  # the scalar fast path agrees with the array path
        np.testing.assert_allclose(f.gradient(p), f.gradient(p[None])[0])
    # It composes with the paper's terms like any Field.
    total = f + pfnav.load_scenario("paper-3").potential()
    assert total.gradient(q).shape == (50, 2)


def test_occupancy_frees_exactly_the_nodes_where_the_disc_clears_everything():
    s = pfnav.load_scenario("paper-3")
    grid = occupancy(s, 0.02)
    world = s.world()
    xy = grid.xy.reshape(-1, 2)
    free = grid.free.reshape(-1)
    # Free for the disc means collision-free for the square at any heading.
    for heading in (0.0, 0.4, 1.1):
        poses = np.column_stack([xy[free], np.full(free.sum(), heading)])
        assert (world.clearance(poses) >= -1e-12).all()
    assert harmonic_field(s)[0] is not None


def test_grid_methods_stay_bounded_on_huge_worlds():
    from pfnav.geometry import Obstacle
    from pfnav.planners import navfn

    big = pfnav.Scenario(start=(0.5, 0.5, 0.0), goal=(199.0, 149.0), field_size=(200.0, 150.0),
                         obstacles=(Obstacle((100.0, 75.0), "square", 0.075),))
    grid = navfn.occupancy(big)
    nodes = grid.shape[0] * grid.shape[1]
    assert nodes * (len(big.obstacles) + 4) <= 1.01 * navfn.MAX_GRID_VALUES
    assert grid.h > navfn.GRID_STEP  # coarsened, not 6,000 x 4,000 x 5
    crowd = pfnav.Scenario(start=(0.1, 0.1, 0.0), goal=(2.9, 2.9), field_size=(3.0, 3.0),
                           obstacles=tuple(Obstacle((0.5 + 0.01 * i, 1.5), "point")
                                           for i in range(201)))
    with pytest.raises(pfnav.ScenarioError, match="at most 200 obstacles"):
        pfnav.plan(crowd, method="subgoals")


@pytest.mark.parametrize("name", ["navfn", "harmonic", "subgoals"])
def test_methods_back_out_of_a_start_the_disc_model_calls_blocked(name):
    # Face to face with another robot, 5 mm apart: valid for the square, but inside the
    # obstacle grown by the disc that holds the footprint at any heading.
    s = pfnav.load_scenario({"start": [0.58, 0.5, 0], "goal": [0.2, 0.5],
                             "obstacles": [{"center": [0.5, 0.5]}]})
    r = pfnav.plan(s, method=name)
    assert r.reached, r.summary()
    assert r.min_clearance > 0


@pytest.mark.parametrize("heading,reached", [(90, True), (0, False)])
def test_subgoals_backs_out_along_the_heading_only(heading, reached):
    # Between two robots, 5 mm from each: facing across the gap the robot can drive out;
    # facing one of them it can neither drive nor turn (the square sweeps its disc).
    s = pfnav.load_scenario({"start": [0.58, 0.5, heading], "goal": [0.2, 0.62],
                             "obstacles": [{"center": [0.5, 0.5]}, {"center": [0.66, 0.5]}]})
    r = pfnav.plan(s, method="subgoals")
    if reached:
        assert r.reached and r.min_clearance > 0, r.summary()
        assert r.diagnostics["plan"].startswith("backed out")
        # The first leg keeps the heading: a differential-drive robot backing out.
        out = r.path[: int(0.06 / s.params.delta)]
        assert np.allclose(out[:, 2], s.start[2]) and np.allclose(out[:, 0], 0.58)
    else:
        assert r.outcome is Outcome.NO_PATH, r.summary()
