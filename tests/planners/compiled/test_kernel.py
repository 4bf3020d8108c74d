"""The compiled kernel against the readable reference: same path, same outcome, same
measurements. Speed is the benchmark's business (``pfnav bench speed``), not the tests'."""

import math
import subprocess
import sys

import numpy as np
import pytest

import pfnav
from pfnav.fields import Attractive, Field
from pfnav.geometry import Obstacle
from pfnav.planners.compiled import (
    clearance,
    descent,
    fields,
    geometry,
    gridfield,
    layout,
    problem,
    scratch,
)
from pfnav.planners.descent import descend
from pfnav.planners.engine import descend_scenario
from pfnav.planners.step import DEFAULT_DETECTOR
from pfnav.scenarios import Params, Scenario, WallParams
from pfnav.scenarios.random import random_soccer_scenes


def assert_same(a, b, tol=1e-9):
    """Two PlanResults: same outcome and steps, paths and measurements within tol."""
    assert a.outcome is b.outcome, (a.summary(), b.summary())
    assert a.steps == b.steps, (a.summary(), b.summary())
    np.testing.assert_allclose(a.path, b.path, rtol=0, atol=tol)
    assert a.hit == b.hit
    assert (a.minimum is None) == (b.minimum is None)
    if a.minimum is not None:
        np.testing.assert_allclose(a.minimum, b.minimum, rtol=0, atol=tol)
    assert a.length == pytest.approx(b.length, abs=tol)
    assert (a.min_clearance is None) == (b.min_clearance is None)
    if a.min_clearance is not None:
        assert a.min_clearance == pytest.approx(b.min_clearance, abs=tol)


def both(scenario):
    return (pfnav.plan(scenario, engine="kernel"), pfnav.plan(scenario, engine="reference"))


@pytest.mark.parametrize("name", ["paper-1", "paper-2", "paper-3"])
def test_kernel_gives_the_reference_path_on_the_paper_scenarios(name):
    k, r = both(name)
    assert_same(k, r)


def _mixed(scenario, rng):
    """The scene's robots as a mix of turned squares, discs and points."""
    out = []
    for o in scenario.obstacles:
        kind = rng.integers(0, 3)
        if kind == 0:
            out.append(Obstacle(o.center, "point"))
        elif kind == 1:
            out.append(Obstacle(o.center, "disc", float(rng.uniform(0.03, 0.08))))
        else:
            out.append(o)
    return scenario.replace(obstacles=tuple(out))


def random_cases():
    rng = np.random.default_rng(7)
    cases = []
    for i, s in enumerate(random_soccer_scenes(12, seed=31)):
        cases.append((f"center-{i}", s))
    for i, s in enumerate(random_soccer_scenes(8, seed=32)):
        cases.append((f"body-{i}", s.replace(distance="body")))
    for i, s in enumerate(random_soccer_scenes(8, seed=33)):
        cases.append((f"walls-{i}", s.replace(walls=WallParams(2.0, 0.1))))
    for i, s in enumerate(random_soccer_scenes(8, seed=34)):
        cases.append((f"mixed-{i}", _mixed(s, rng).replace(
            distance="body" if i % 2 else "center", walls=WallParams() if i % 3 else None)))
    for i, s in enumerate(random_soccer_scenes(4, seed=35)):
        cases.append((f"limit-{i}", s.replace(max_steps=150 + 37 * i)))
    # No repulsion: the robot drives into a robot or, with the ball by a wall, the wall.
    for i, s in enumerate(random_soccer_scenes(4, seed=36)):
        cases.append((f"blind-{i}", s.replace(params=Params(eta=0.0))))
    cases.append(("blind-wall", Scenario(start=(0.75, 0.65, 0.3), goal=(1.47, 0.65),
                                         params=Params(eta=0.0))))
    # libm's hypot and CPython's differ by an ulp in the norm at step 787 here, and the
    # paths part by millimetres a hundred steps later.
    tie = random_soccer_scenes(36, seed=53)[35]
    cases.append(("walls-hypot-tie", tie.replace(walls=WallParams())))
    in_the_way = (Obstacle((0.2, 1.1), "disc", 0.05), Obstacle((0.75, 0.66), "square", 0.075,
                                                                0.4))
    cases.append(("blind-robot", Scenario(start=(0.3, 0.65, 0.0), goal=(1.2, 0.65),
                                          obstacles=in_the_way, params=Params(eta=0.0))))
    return cases


CASES = random_cases()


@pytest.mark.parametrize("name,scenario", CASES, ids=[c[0] for c in CASES])
def test_kernel_gives_the_reference_path_on_random_scenes(name, scenario):
    k, r = both(scenario)
    assert_same(k, r)


def test_the_random_cases_cover_every_outcome_and_hit():
    outcomes = {pfnav.plan(s).outcome for _, s in CASES}
    # no_path is a grid or graph method's verdict; a descent never gives it
    assert outcomes == set(pfnav.Outcome) - {pfnav.Outcome.NO_PATH}
    hits = {pfnav.plan(s).hit for _, s in CASES}
    assert -1 in hits and any(h is not None and h >= 0 for h in hits)


def crowd(n, seed=0, size=3.0):
    """``n`` small random points, discs and turned squares on a size × size field, clear
    of a start and a goal."""
    rng = np.random.default_rng(seed)
    start, goal = np.array([0.3, 0.3]), np.array([size - 0.3, size - 0.4])
    bodies = []
    while len(bodies) < n:
        c = rng.uniform(0.0, size, 2)
        if min(np.linalg.norm(c - start), np.linalg.norm(c - goal)) < 0.15:
            continue
        kind = ("point", "disc", "square")[rng.integers(0, 3)]
        width = 0.0 if kind == "point" else float(rng.uniform(0.005, 0.02))
        bodies.append(Obstacle((float(c[0]), float(c[1])), kind, width,
                               float(rng.uniform(-3, 3))))
    return Scenario(start=(0.3, 0.3, 0.5), goal=tuple(goal), obstacles=tuple(bodies),
                    params=Params(d0=0.05), field_size=(size, size), max_steps=3000)


@pytest.mark.parametrize("distance", ["center", "body"])
def test_grid_equals_brute_force_with_many_obstacles(distance):
    s = crowd(400, seed=1).replace(distance=distance)
    p = problem.pack_scenario(s)
    grid = descent.run_problem(p, grid=True)
    plain = descent.run_problem(p, grid=False)
    assert grid[1] == plain[1] and grid[3] == plain[3] and len(grid[0]) == len(plain[0])
    assert len(grid[0]) > 100
    # Contributions are added in index order either way: the very same bits.
    np.testing.assert_array_equal(grid[0], plain[0])
    assert grid[4] == pytest.approx(plain[4], abs=1e-12)
    assert grid[5] == pytest.approx(plain[5], abs=1e-12)


def test_grid_plan_equals_the_reference_with_many_obstacles():
    s = crowd(150, seed=2).replace(max_steps=600)
    assert len(s.obstacles) > layout.GRID_MIN_OBSTACLES
    k, r = both(s)
    assert_same(k, r)


def test_grid_clearance_far_from_every_obstacle_is_still_exact():
    # Obstacles only in a far corner: the path's neighbourhood holds none, so the
    # clearance comes from the check against every obstacle.
    bodies = tuple(Obstacle((2.5 + 0.01 * (i % 10), 2.5 + 0.01 * (i // 10)), "point")
                   for i in range(60))
    s = Scenario(start=(0.3, 0.3, 0.0), goal=(0.8, 0.4), obstacles=bodies,
                 field_size=(3.0, 3.0))
    k, r = both(s)
    assert_same(k, r)
    assert k.min_clearance > 1.0


def test_no_obstacles_means_no_clearance():
    s = Scenario(start=(0.3, 0.3, 0.0), goal=(1.2, 1.0))
    k, r = both(s)
    assert_same(k, r)
    assert k.min_clearance is None and k.reached


@pytest.mark.parametrize("size", [1 << 15, 64])
def test_a_path_longer_than_the_first_buffer_runs_again_in_full(size, monkeypatch):
    # With size = 64 the 100-pose first track is a new array, not the thread's buffer.
    monkeypatch.setattr(scratch, "SCRATCH_POSES", size)
    p = problem.pack_scenario(pfnav.load_scenario("paper-1"))
    first = scratch.scratch_track(100)
    assert first.shape == (4, 100) and first.flags.c_contiguous
    steps, code = descent.core_plain(*p.arguments, first)[:2]
    assert code == layout.OVERFLOW and steps == 99  # the track is full: run again
    short = descent.run_problem(p, capacity=100)
    full = descent.run_problem(p)
    assert len(short[0]) == len(full[0]) == 2116
    np.testing.assert_array_equal(short[0], full[0])


SCENES_TO_PACK = [pfnav.load_scenario("paper-1"), CASES[13][1], CASES[20][1], CASES[30][1],
                  Scenario(start=(0.3, 0.3, 0.0), goal=(1.2, 1.0), walls=WallParams())]


@pytest.mark.parametrize("scenario", SCENES_TO_PACK)
def test_packing_a_scenario_equals_packing_its_field(scenario):
    fast = problem.pack_scenario(scenario)
    slow = problem.pack_field(scenario.potential(), scenario.start, scenario.goal,
                             delta=scenario.params.delta, tolerance=scenario.tolerance,
                             max_steps=scenario.max_steps, world=scenario.world(),
                             detector=DEFAULT_DETECTOR)
    for a, b in zip(fast.arguments, slow.arguments):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-15)


def test_a_modified_field_runs_on_the_kernel_when_it_can():
    s = pfnav.load_scenario("paper-2")
    field = s.potential() + Attractive((0.5, 0.5), 0.3)  # a second attraction
    k = descend_scenario(s, field=field, engine="kernel")
    r = descend_scenario(s, field=field, engine="reference")
    np.testing.assert_allclose(k.path, r.path, rtol=0, atol=1e-9)
    assert k.outcome is r.outcome


class Bowl(Field):
    """A term the kernel does not know."""

    def value(self, q):
        return 0.05 * np.sum(np.asarray(q, dtype=float) ** 2, axis=-1)

    def gradient(self, q):
        return 0.1 * np.asarray(q, dtype=float)


def test_an_unknown_term_falls_back_to_the_reference():
    s = pfnav.load_scenario("paper-1")
    field = s.potential() + Bowl()
    auto = descend_scenario(s, field=field)
    expected = descend(field, s.start, s.goal, delta=s.params.delta, tolerance=s.tolerance,
                       max_steps=s.max_steps, world=s.world())
    np.testing.assert_array_equal(auto.path, expected.path)
    assert auto.clearance is None  # measured by result_from, as the reference's are
    with pytest.raises(ValueError, match="Bowl"):
        descend_scenario(s, field=field, engine="kernel")


def test_a_subclass_of_a_known_term_is_not_taken_for_it():
    class Steeper(Attractive):
        def gradient(self, q):
            return 2.0 * super().gradient(q)

    s = pfnav.load_scenario("paper-1")
    assert problem.pack_field(Steeper(s.goal), s.start, s.goal, delta=s.params.delta,
                             tolerance=s.tolerance, max_steps=10, world=s.world(),
                             detector=DEFAULT_DETECTOR) is None


def test_goal_and_start_overrides_reach_the_kernel():
    s = pfnav.load_scenario("paper-1")
    k = descend_scenario(s, goal=(0.3, 1.0), start=(1.0, 0.2, 0.0), engine="kernel")
    r = descend_scenario(s, goal=(0.3, 1.0), start=(1.0, 0.2, 0.0), engine="reference")
    np.testing.assert_allclose(k.path, r.path, rtol=0, atol=1e-9)
    assert math.dist(k.path[-1][:2], (0.3, 1.0)) <= s.params.delta


def test_unknown_engine_is_refused():
    with pytest.raises(ValueError, match="allowed: auto, kernel, reference"):
        pfnav.plan("paper-1", engine="fast")


def test_planning_imports_no_scipy_or_matplotlib_of_its_own():
    # numba imports the top-level scipy package itself (a version check) and, for its
    # linear algebra, scipy.linalg; pfnav's planner adds nothing to that.
    code = (
        "import sys, numba\n"
        "import numba.np.arraymath\n"
        "before = {m for m in sys.modules if m.startswith(('scipy', 'matplotlib'))}\n"
        "import pfnav\n"
        "pfnav.plan('paper-1'); pfnav.plan_many(['paper-2', 'paper-3'])\n"
        "after = {m for m in sys.modules if m.startswith(('scipy', 'matplotlib'))}\n"
        "print(sorted(after - before))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"


def test_packing_one_scenario_equals_packing_it_among_many():
    scenes = [s for s in SCENES_TO_PACK]
    offsets, arrays = problem.pack_scenarios(scenes)
    for k, s in enumerate(scenes):
        one = problem.pack_scenario(s)
        t0, t1, f0, f1, w0, w1 = offsets[k]
        expected = (arrays[0][t0:t1], arrays[1][t0:t1], arrays[2][f0:f1], arrays[3][w0:w1],
                    arrays[4][k])
        for a, b in zip(one.arguments, expected):
            np.testing.assert_array_equal(a, b)


def _wander(rng, n, delta):
    """A path of n poses, δ apart in drifting directions, with its chords (4, n) track."""
    turn = np.cumsum(rng.normal(0.0, 0.3, n))
    steps = delta * np.column_stack([np.cos(turn), np.sin(turn)])
    xy = np.cumsum(steps, axis=0) + rng.uniform(0.3, 0.7, 2)
    heading = turn + rng.normal(0.0, 0.5, n)
    return np.vstack([xy.T, np.cos(heading), np.sin(heading)]) * [[1], [1], [2.0], [2.0]]


@pytest.mark.parametrize("seed", range(6))
def test_path_clearance_equals_every_gap_measured(seed):
    # The pass after the loop skips poses by a bound and measures runs in a vectorised
    # loop; it must give the smallest of all the pose-to-body gaps, overlaps included.
    from pfnav.geometry import ObstacleArrays, footprint_gaps

    rng = np.random.default_rng(seed)
    delta = 0.004
    track = _wander(rng, 700, delta)
    bodies = []
    for _ in range(int(rng.integers(1, 9))):
        shape = ["point", "disc", "square"][int(rng.integers(0, 3))]
        bodies.append(Obstacle(tuple(rng.uniform(0.0, 1.0, 2)), shape,
                               float(rng.uniform(0.02, 0.1)), float(rng.uniform(-3, 3))))
    arrays = ObstacleArrays.from_obstacles(bodies)
    rows = layout.array_rows(arrays, -1)
    rh = 0.0375
    theta = np.arctan2(track[3], track[2])
    gaps = footprint_gaps(np.column_stack([track[0], track[1], theta]), rh, arrays)
    stride = delta * (1 + 1e-6)
    every = np.arange(len(bodies))
    got = clearance.path_clearance(track, track.shape[1], rows, rh, stride, every, len(every))
    assert got == pytest.approx(gaps.min(), abs=1e-12)
    some = rng.permutation(len(bodies))[: max(1, len(bodies) // 2)]  # the grid's candidates
    got = clearance.path_clearance(track, track.shape[1], rows, rh, stride, some, len(some))
    assert got == pytest.approx(gaps[:, some].min(), abs=1e-12)


@pytest.mark.parametrize("name,scenario", CASES, ids=[c[0] for c in CASES])
def test_neighbour_lists_equal_the_plain_loop(name, scenario):
    # The grid's lists (gathered again every few dozen steps) against every obstacle
    # looked at each step: the same path to the bit, the same ending and clearance.
    p = problem.pack_scenario(scenario)
    plain = descent.run_problem(p, grid=False)
    grid = descent.run_problem(p, grid=True)
    np.testing.assert_array_equal(grid[0], plain[0])
    assert grid[1:4] == plain[1:4]
    assert grid[4] == pytest.approx(plain[4], abs=1e-12)
    assert grid[5] == pytest.approx(plain[5], abs=1e-12)


def _odd_scene(rng):
    """A scene off the soccer field's beaten track: field sizes from 0.5 to 40 m, steps
    from 0.8 mm to 20 cm, robots from 2 to 30 cm, 3 to 80 bodies (so the grid too),
    gains from weak to harsh, walls or none, either distance."""
    length = float(rng.choice([0.5, 1.5, 5.0, 40.0]))
    width = float(length * rng.uniform(0.5, 1.0))
    bodies = tuple(
        Obstacle((float(rng.uniform(0, length)), float(rng.uniform(0, width))),
                 ["point", "disc", "square"][int(rng.integers(0, 3))],
                 float(rng.uniform(0.01, 0.2)), float(rng.uniform(-4, 4)))
        for _ in range(int(rng.choice([3, 10, 33, 80]))))
    return Scenario(
        start=(float(rng.uniform(0.1, 0.9) * length), float(rng.uniform(0.1, 0.9) * width),
               float(rng.uniform(-3, 3))),
        goal=(float(rng.uniform(0, length)), float(rng.uniform(0, width))), obstacles=bodies,
        params=Params(xi=float(rng.choice([0.1, 1.0, 50.0])),
                      eta=float(rng.choice([0.0, 2.82, 300.0])),
                      d0=float(rng.choice([0.05, 0.14, 1.0])),
                      delta=float(rng.choice([0.0008, 0.005, 0.03, 0.2]))),
        field_size=(length, width), walls=WallParams() if rng.random() < 0.4 else None,
        distance="body" if rng.random() < 0.5 else "center",
        robot_size=float(rng.choice([0.02, 0.075, 0.3])), max_steps=int(rng.choice([150, 400])))


@pytest.mark.parametrize("seed", range(16))
def test_kernel_equals_the_reference_on_odd_scenes(seed):
    k, r = both(_odd_scene(np.random.default_rng(1000 + seed)))
    assert_same(k, r)


def _shapes(rng, n):
    """n bodies in the unit square, points, discs and turned squares in turn."""
    from pfnav.geometry import ObstacleArrays

    return ObstacleArrays.from_obstacles(
        Obstacle(tuple(rng.uniform(0.0, 1.0, 2)), ["point", "disc", "square"][k % 3],
                 float(rng.uniform(0.02, 0.12)), float(rng.uniform(-3, 3))) for k in range(n))


@pytest.mark.parametrize("block", [7, 50_000, 10**8])
def test_compiled_pose_gaps_equal_the_reference_geometry(block, monkeypatch):
    # What the chained methods judge their paths with (collisions and clearance): each
    # pose's smallest gap and first body overlapped, without a poses x bodies matrix.
    import pfnav.geometry as reference

    monkeypatch.setattr(reference, "GAP_BLOCK", block)  # blocks of 1 pose, and all at once
    rng = np.random.default_rng(11)
    arrays = _shapes(rng, 12)
    poses = np.column_stack([rng.uniform(0.0, 1.0, (3000, 2)), rng.uniform(-4, 4, 3000)])
    every = reference.footprint_gaps(poses, 0.0375, arrays)
    assert (every < 0).any() and (every > 0).any()  # overlaps and gaps both
    first = np.where((every < 0).any(axis=1), (every < 0).argmax(axis=1), -1)
    smallest, hit = reference.pose_gaps(poses, 0.0375, arrays)
    np.testing.assert_array_equal(smallest, every.min(axis=1))
    np.testing.assert_array_equal(hit, first)
    got_smallest, got_hit = geometry.pose_gaps(poses, 0.0375, arrays)
    np.testing.assert_allclose(got_smallest, smallest, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(got_hit, hit)


def test_compiled_grid_distances_are_the_reference_geometrys_bits():
    from pfnav.geometry import body_distance

    arrays = _shapes(np.random.default_rng(12), 9)
    x, y = np.arange(101) * 0.01, np.arange(87) * 0.0115
    xy = np.stack(np.meshgrid(x, y, indexing="ij"), axis=-1)
    np.testing.assert_array_equal(geometry.grid_body_distances(arrays, x, y),
                                  body_distance(arrays, xy)[0])


@pytest.mark.parametrize("name", ["navfn", "harmonic"])
def test_grid_methods_plan_the_same_with_either_engine(name):
    # Their occupancy grid (compiled distances) and their descent (the compiled grid-field
    # loop) run compiled unless engine="reference": the same grid, the same path (θ from
    # NumPy's atan2 against the math module's, an ulp apart at most).
    s = pfnav.load_scenario("paper-3")
    a = pfnav.plan(s, method=name)
    b = pfnav.plan(s, method=name, engine="reference")
    assert a.outcome is b.outcome and a.reached and a.steps == b.steps
    np.testing.assert_array_equal(a.path[:, :2], b.path[:, :2])
    np.testing.assert_allclose(a.path[:, 2], b.path[:, 2], rtol=0, atol=1e-12)


@pytest.mark.parametrize("seed", range(6))  # seeds 0 and 5 reach the goal, 1-4 get stuck
def test_compiled_grid_field_descent_is_the_reference_loop(seed):
    # A bumpy sampled potential (a bowl plus random dents: some runs get stuck), with the
    # goal cone, descended from starts inside and outside the grid.
    from pfnav.planners.navfn import GridField, descend_grid

    rng = np.random.default_rng(seed)
    h = 0.01
    xy = np.stack(np.meshgrid(np.arange(121) * h, np.arange(101) * h, indexing="ij"), -1)
    goal = tuple(rng.uniform(0.2, 1.0, 2))
    values = np.hypot(xy[..., 0] - goal[0], xy[..., 1] - goal[1])
    for _ in range(6):
        c = rng.uniform(0.0, 1.2, 2)
        values -= 0.2 * np.exp(-((xy - c) ** 2).sum(-1) / 0.004)
    field = GridField(values, h, goal, 3 * h, 1.0)
    start = (*rng.uniform(-0.05, 1.25, 2), float(rng.uniform(-3, 3)))
    ref = descend_grid(field, start, goal, delta=0.002, tolerance=0.002, max_steps=1500)
    got = gridfield.descend_grid(field, start, goal, delta=0.002, tolerance=0.002,
                                 max_steps=1500)
    path, minimum = got.path, got.minimum
    assert got.outcome is ref.outcome and len(path) == len(ref.path)
    np.testing.assert_array_equal(path[:, :2], ref.path[:, :2])
    np.testing.assert_allclose(path[:, 2], ref.path[:, 2], rtol=0, atol=1e-12)
    assert (minimum is None) == (ref.minimum is None)
    if minimum is not None:
        np.testing.assert_allclose(minimum, ref.minimum, rtol=0, atol=1e-12)


def test_a_scenarios_settings_fill_the_named_slots():
    from pfnav.planners.compiled.problem import _scalars

    s = pfnav.load_scenario("paper-2").replace(goal_tolerance=0.002, max_steps=777)
    named = layout.scalars(field_length=1.5, field_width=1.3, robot_half=0.0375, shared=True,
                           start=s.start, goal=s.goal, delta=0.0008, tolerance=0.002,
                           max_steps=777, window=200, ratio=0.05)
    assert _scalars(s, s.start, s.goal, DEFAULT_DETECTOR) == named
    packed = problem.pack_scenario(s).scalars
    assert packed[layout.DELTA] == 0.0008 and packed[layout.MAX_STEPS] == 777
    assert packed[layout.TOLERANCE] == 0.002 and packed[layout.START_THETA] == s.start[2]


def _same_bits(a, b):
    """Two floats (or tuples of them, or None) equal to the bit, the sign of zero too."""
    if a is None or b is None:
        return a is b
    if isinstance(a, tuple):
        return len(a) == len(b) and all(_same_bits(u, v) for u, v in zip(a, b))
    return (a == b or (math.isnan(a) and math.isnan(b))) and \
        math.copysign(1.0, a) == math.copysign(1.0, b)


def test_the_compiled_step_is_the_step_apis_own_to_the_bit():
    # One source: compiled/step.py compiles planners/step.step itself.
    from pfnav.planners.compiled import step as compiled_step
    from pfnav.planners.step import step

    assert compiled_step.step.py_func is step
    rng = np.random.default_rng(11)
    forces = [*rng.normal(size=(500, 2)) * rng.choice([1e-300, 1e-3, 1.0, 1e300], (500, 1)),
              (0.0, 0.0), (-0.0, 0.0), (math.inf, 1.0), (math.nan, 0.0), (1e-320, 0.0)]
    for fx, fy in forces:
        x, y = (float(v) for v in rng.uniform(-1.0, 2.0, 2))
        args = (x, y, float(fx), float(fy), 0.0008)
        assert _same_bits(compiled_step.step(*args), step(*args)), args


def test_the_compiled_grid_gradient_is_the_fields_own_to_the_bit():
    # One source: compiled/gridfield.py compiles navfn.grid_gradient itself, which
    # GridField calls as it is.
    from pfnav.planners.navfn import GridField, grid_gradient

    assert gridfield.gradient.py_func is grid_gradient
    rng = np.random.default_rng(12)
    values = rng.normal(size=(40, 30)).cumsum(axis=0)
    goal = (0.2, 0.15)
    for cone in (0.0, 0.03):
        field = GridField(values, 0.01, goal, cone, 1.3)
        points = [*rng.uniform(-0.1, 0.5, (400, 2)), goal, (goal[0] + 1e-9, goal[1])]
        for x, y in points:
            args = (values, 0.01, goal[0], goal[1], cone, 1.3, float(x), float(y))
            got = gridfield.gradient(*args)
            assert _same_bits(got, grid_gradient(*args)), args
            assert _same_bits(got, tuple(float(v) for v in field.gradient((x, y))))


@pytest.mark.parametrize("kinds, expected", [
    ([layout.ATTRACTIVE, layout.REPULSIVE, layout.WALLS], (True, 0, 1, 2)),
    ([layout.ATTRACTIVE, layout.REPULSIVE], (True, 0, 1, -1)),
    ([layout.ATTRACTIVE, layout.WALLS], (True, 0, -1, 1)),
    ([layout.REPULSIVE], (True, -1, 0, -1)),
    ([], (True, -1, -1, -1)),
    ([layout.REPULSIVE, layout.ATTRACTIVE], (False, -1, -1, -1)),
    ([layout.ATTRACTIVE, layout.REPULSIVE, layout.ATTRACTIVE], (False, -1, -1, -1)),
    ([layout.ATTRACTIVE, layout.REPULSIVE, layout.REPULSIVE], (False, -1, -1, -1)),
])
def test_a_canonical_field_is_told_from_the_others(kinds, expected):
    # The canonical loop reads one term of each kind, in that order: any other field
    # must take the loop over its terms, or a term would be dropped or summed out of order.
    assert fields.canonical_terms(np.array(kinds, dtype=np.int64)) == expected


def test_a_field_out_of_the_canonical_order_runs_on_the_kernel_as_the_reference():
    s = pfnav.load_scenario("paper-1")
    terms = list(s.potential().terms())
    field = terms[1] + terms[0]  # repulsive, then attractive: the loop over the terms
    k = descend_scenario(s, field=field, engine="kernel")
    r = descend_scenario(s, field=field, engine="reference")
    assert fields.canonical_terms(problem.pack_field(
        field, s.start, s.goal, delta=s.params.delta, tolerance=s.tolerance,
        max_steps=s.max_steps, world=s.world(), detector=DEFAULT_DETECTOR).term_kind)[0] is False
    np.testing.assert_allclose(k.path, r.path, rtol=0, atol=1e-9)
    assert k.outcome is r.outcome and len(k.path) == len(r.path)


def test_a_problems_cached_readings_are_its_arrays():
    # Read once per Problem (a Scenario's packing is reused plan after plan): each must be
    # what its arrays hold, for a scenario of its own and for a field packed with others.
    s = pfnav.load_scenario("paper-2")
    other = Scenario(start=(0.1, 0.2, 0.7), goal=(1.2, 1.0), obstacles=s.obstacles[:2],
                     params=s.params, max_steps=321, name="other")
    packed = problem.pack_field(other.potential(), other.start, other.goal,
                                delta=other.params.delta, tolerance=other.tolerance,
                                max_steps=other.max_steps, world=pfnav.load_scenario(
                                    "paper-1").world(), detector=DEFAULT_DETECTOR)
    for p, steps, theta in ((problem.pack_scenario(s), s.max_steps, s.start[2]),
                            (packed, 321, 0.7)):
        assert p.max_steps == steps and p.start_theta == theta
        assert p.obstacles == max(len(p.field_obstacles), len(p.world_obstacles))
        assert len(p.arguments) == 5
        assert all(a is b for a, b in zip(p.arguments, (p.term_kind, p.terms, p.field_obstacles,
                                                         p.world_obstacles, p.scalars)))
    assert packed.obstacles == 5  # the world's five, not the field's two
