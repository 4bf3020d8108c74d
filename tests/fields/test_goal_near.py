"""Ge & Cui's goal-near repulsion: its gradient, its zero at the goal, what it fixes."""

import numpy as np
import pytest

import pfnav
from pfnav.fields import Attractive, GoalNearRepulsive
from pfnav.geometry import Obstacle, ObstacleArrays
from pfnav.robot import Navigator, Potential

BODIES = ObstacleArrays.from_obstacles(
    [Obstacle((0.6, 0.6)), Obstacle((0.65, 0.52), "square", 0.075, 0.3),
     Obstacle((0.8, 0.7), "disc", 0.05)])


@pytest.mark.parametrize("n", [1, 2])
@pytest.mark.parametrize("distance", ["center", "body"])
def test_the_gradient_is_the_values_derivative(n, distance):
    f = GoalNearRepulsive(BODIES, (0.72, 0.66), 2.82, 0.14, n, distance, 0.03)
    rng = np.random.default_rng(n)
    q = rng.uniform(0.45, 0.95, (400, 2))
    # Not inside a body grown by the offset, where d is floored and U flat.
    from pfnav.geometry import body_distance, center_distance

    d = (center_distance(BODIES, q)[0] if distance == "center"
         else body_distance(BODIES, q)[0] - 0.03)
    q = q[d.min(axis=1) > 0.005]
    h = 1e-7
    numeric = np.stack([(f.value(q + [h, 0]) - f.value(q - [h, 0])) / (2 * h),
                        (f.value(q + [0, h]) - f.value(q - [0, h])) / (2 * h)], axis=-1)
    # Away from the kinks (d0's edge, a square's corners) the two agree closely.
    analytic = f.gradient(q)
    close = np.isclose(analytic, numeric, rtol=1e-4, atol=1e-3).all(axis=1)
    assert close.mean() > 0.95
    assert np.abs(analytic).max() > 1.0  # the barrier is felt somewhere


def test_it_vanishes_at_the_goal_so_the_goal_is_the_minimum():
    goal = (0.7, 0.6)  # 10 cm from the robot at (0.6, 0.6): inside its d0
    f = Attractive(goal, 1.0) + GoalNearRepulsive(BODIES, goal, 2.82, 0.14, 2)
    assert f.value(np.array(goal)) == 0.0
    np.testing.assert_allclose(f.gradient(np.array(goal)), 0.0, atol=1e-12)
    ring = np.array(goal) + 0.01 * np.stack([np.cos(np.arange(16)), np.sin(np.arange(16))], -1)
    assert (f.value(ring) > 0.0).all()


def test_bad_exponents_and_distances_are_refused():
    with pytest.raises(pfnav.ScenarioError, match="1 or 2"):
        GoalNearRepulsive(BODIES, (0.7, 0.6), n=3)
    with pytest.raises(pfnav.ScenarioError, match="'center' or 'body'"):
        GoalNearRepulsive(BODIES, (0.7, 0.6), distance="edge")


NEAR = {"start": [0.2, 0.2, 45], "goal": [1.0, 0.8], "obstacles": [[1.08, 0.85]]}
#: near-ball traps (seed 0) whose ball lies in a robot's d0 barrier: the paper's method
#: is held off, Ge & Cui's n = 2 reaches them (n = 1, with Table I's gains, does not).
FIXED = [0, 3, 4, 9]


@pytest.mark.slow
@pytest.mark.parametrize("k", FIXED)
def test_a_ball_inside_a_barrier_is_reached_with_the_goal_near_barrier(k):
    from pfnav.scenarios.traps import trap_scenes

    s = trap_scenes("near-ball", 20, 0)[k]
    paper = pfnav.plan(s)
    assert paper.outcome.value == "local_minimum" and "goal_in_barrier" in paper.diagnostics
    r = pfnav.plan(s.replace(barrier="goal-near-2"))
    assert r.reached and r.diagnostics == {} and r.min_clearance > 0.0
    same = pfnav.plan_many([s.replace(barrier="goal-near-2")] * 40)  # past the batch size
    assert all(m.steps == r.steps and m.reached for m in same)
    ref = pfnav.plan(s.replace(barrier="goal-near-2"), engine="reference")
    np.testing.assert_array_equal(ref.path, r.path)  # the reference, whatever the engine


def test_the_kernel_engine_says_it_cannot_run_it():
    with pytest.raises(pfnav.ScenarioError, match="engine 'kernel' cannot run"):
        pfnav.plan(NEAR, barrier="goal-near-2", engine="kernel")


@pytest.mark.parametrize("barrier", ["paper", "goal-near-1", "goal-near-2"])
def test_the_navigator_feels_the_fields_force(barrier):
    s = pfnav.load_scenario({**NEAR, "barrier": barrier})
    # One step of the look-ahead goes δ along the force the field's gradient gives.
    delta = 0.001
    nav = Navigator(potential=Potential(barrier=barrier, lookahead=delta, lookahead_step=delta))
    field = s.potential()
    centres = [c for o in s.obstacles for c in o.center]
    for q in [(0.9, 0.75), (1.0, 0.72), (0.5, 0.5), (1.05, 0.78)]:
        fx, fy, _ = nav.field.direction(*q, 0.0, *s.goal, None, centres, None, 0.0)
        force = -field.gradient(np.array(q))
        np.testing.assert_allclose((fx / delta, fy / delta), force / np.linalg.norm(force),
                                   rtol=1e-9, atol=1e-9)
