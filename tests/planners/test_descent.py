import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import pfnav
from pfnav import Outcome
from pfnav.geometry import Obstacle
from pfnav.scenarios import Params, Scenario
from pfnav.scenarios.random import random_soccer


@pytest.fixture(scope="module")
def paper():
    return {name: pfnav.plan(name) for name in ("paper-1", "paper-2", "paper-3")}


def test_paper_experiments_give_the_papers_outcomes(paper):
    assert paper["paper-1"].outcome is Outcome.REACHED
    assert paper["paper-2"].outcome is Outcome.REACHED
    assert paper["paper-3"].outcome is Outcome.LOCAL_MINIMUM
    # An independent continuous implementation: about 2,115 and 1,796 steps.
    assert abs(paper["paper-1"].steps - 2115) <= 5
    assert abs(paper["paper-2"].steps - 1796) <= 5
    assert paper["paper-1"].length == pytest.approx(1.69, abs=0.01)
    assert paper["paper-2"].length == pytest.approx(1.44, abs=0.01)


def test_reached_paths_end_within_one_step_of_the_ball(paper):
    for name in ("paper-1", "paper-2"):
        s = pfnav.load_scenario(name)
        r = paper[name]
        assert math.dist(r.final[:2], s.goal) <= s.params.delta
        np.testing.assert_allclose(r.path[0], s.start)


def test_paper_3_trap_is_where_two_d0_circles_meet(paper):
    r = paper["paper-3"]
    assert r.minimum == pytest.approx((0.767, 0.577), abs=0.003)
    # A true minimum: the robot dithers there, far from the ball.
    assert math.dist(r.final[:2], (0.40, 0.80)) > 0.3
    # Stable: a slightly different step finds the same trap.
    again = pfnav.plan("paper-3", delta=0.0006)
    assert math.dist(again.minimum, r.minimum) < 0.003


def test_step_reversals_on_a_successful_path_are_not_a_trap(paper):
    xy = paper["paper-1"].path[:, :2]
    steps = np.diff(xy, axis=0)
    reversals = int((np.einsum("ij,ij->i", steps[1:], steps[:-1]) < 0).sum())
    assert reversals > 50  # the chatter along the d0 boundaries is real
    assert paper["paper-1"].reached


def test_heading_is_tangent_and_does_not_flip_in_the_chatter(paper):
    for name in ("paper-1", "paper-2"):
        path = paper[name].path
        # Tangent: θ follows the path's direction over the last centimetre.
        ahead = path[20:, :2] - path[:-20, :2]
        off = np.angle(np.exp(1j * (np.arctan2(ahead[:, 1], ahead[:, 0]) - path[20:, 2])))
        assert np.median(np.abs(off)) < math.radians(2)
        # Smooth: after the first step (the start heading is the scenario's), no flips.
        turn = np.abs(np.angle(np.exp(1j * np.diff(path[1:, 2]))))
        assert turn.max() < math.radians(15)  # (the sharpest bend, at a d0 boundary)


def test_collision_is_reported_with_what_was_hit():
    # Repulsion off: the robot drives straight into the robot between it and the ball.
    r = pfnav.plan({"start": [0.3, 0.65, 0], "goal": [1.2, 0.65],
                    "obstacles": [{"center": [0.75, 0.65]}], "params": {"eta": 0.0}})
    assert r.outcome is Outcome.COLLISION and r.hit == 0
    wall = pfnav.plan({"start": [0.75, 0.65, 0], "goal": [1.49, 0.65]})
    assert wall.outcome is Outcome.COLLISION and wall.hit == -1


def test_step_limit_is_an_outcome():
    r = pfnav.plan("paper-1", max_steps=100)
    assert r.outcome is Outcome.STEP_LIMIT and r.steps == 100


def test_start_on_the_goal_is_reached_in_no_steps():
    r = pfnav.plan({"start": [0.5, 0.5, 0], "goal": [0.5, 0.5]})
    assert r.reached and r.steps == 0 and r.length == 0.0


def test_result_as_json_ready_data(paper):
    d = paper["paper-3"].to_dict()
    assert d["outcome"] == "local_minimum" and d["steps"] == paper["paper-3"].steps
    assert len(d["path"]) == d["steps"] + 1
    assert d["minimum"] == pytest.approx(list(paper["paper-3"].minimum))
    assert -180 < d["final"][2] <= 180


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**32 - 1),
       distance=st.sampled_from(["center", "body"]),
       walls=st.booleans(),
       d0=st.floats(0.05, 0.3), delta=st.floats(0.002, 0.01))
def test_random_scenes_never_nan_stay_in_field_and_reached_never_collides(
        seed, distance, walls, d0, delta):
    base = random_soccer(seed)
    s = base.replace(distance=distance, params=Params(1.0, 2.82, d0, delta),
                     walls=pfnav.scenarios.WallParams() if walls else None)
    r = pfnav.plan(s)
    assert np.all(np.isfinite(r.path))
    length, width = s.field_size
    assert np.all((r.path[:, 0] > 0) & (r.path[:, 0] < length))
    assert np.all((r.path[:, 1] > 0) & (r.path[:, 1] < width))
    assert r.steps <= s.max_steps
    if r.reached:
        assert r.min_clearance > 0
        assert all(s.world().collision(p) is None for p in r.path)
    if r.outcome is Outcome.COLLISION:
        assert s.world().collision(r.path[-1]) == r.hit


def test_a_scenario_can_be_built_in_code():
    s = Scenario(start=(0.2, 0.2, 0.0), goal=(1.2, 1.0),
                 obstacles=(Obstacle((0.7, 0.5), "disc", 0.1),))
    r = pfnav.plan(s)
    assert r.reached
    assert r.min_clearance > 0


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(xi=st.sampled_from([1e-9, 1.0, 1e6]), eta=st.sampled_from([0.0, 1e-9, 2.82, 1e6]),
       d0=st.sampled_from([1e-6, 0.14, 1000.0]), delta=st.sampled_from([1e-4, 0.0008, 0.3, 1000.0]),
       distance=st.sampled_from(["center", "body"]), walls=st.booleans(),
       obstacle=st.tuples(st.floats(0.05, 1.45), st.floats(0.05, 1.25)))
def test_extreme_but_allowed_parameters_never_give_nan(xi, eta, d0, delta, distance, walls,
                                                       obstacle, consistent):
    raw = {"start": [0.3, 0.3, 45], "goal": [1.2, 1.0], "obstacles": [list(obstacle)],
           "params": {"xi": xi, "eta": eta, "d0": d0, "delta": delta},
           "field": {"walls": walls}, "distance": distance, "max_steps": 3000}
    try:
        s = pfnav.load_scenario(raw)
    except pfnav.ScenarioError:
        return  # the obstacle landed on the start or the goal: refused, as it should be
    r = pfnav.plan(s)
    assert np.all(np.isfinite(r.path)) and r.steps <= 3000
    consistent(s, r)
    if r.outcome is Outcome.STEP_LIMIT:
        assert r.steps == 3000


@pytest.mark.parametrize("raw,inside", [
    ({"obstacles": [[1.21, 1.0]]}, 0),
    ({"obstacles": [[0.5, 0.5], [1.25, 1.05]], "distance": "body"}, 1),
    ({"goal": [1.2, 1.25], "field": {"walls": True}}, -1),
])
def test_a_ball_inside_a_barrier_is_named_when_it_is_not_reached(raw, inside):
    s = pfnav.load_scenario({"start": [0.2, 0.2, 0], "goal": [1.2, 1.0], **raw})
    r = pfnav.plan(s)
    assert not r.reached and r.diagnostics == {"goal_in_barrier": inside}
    what = "a wall" if inside < 0 else f"obstacle {inside}"
    assert f"the ball lies within d0 of {what}" in r.summary()
    # plan_many says the same as plan, on the batch kernel too.
    from pfnav.planners import batch

    many = pfnav.plan_many([s] * (batch.PARALLEL_FROM + 1))
    assert all(m.diagnostics == r.diagnostics for m in many)


def test_a_reached_ball_or_one_outside_every_barrier_gets_no_hint():
    assert pfnav.plan("paper-1").diagnostics == {}
    assert pfnav.plan("paper-3").diagnostics == {}  # trapped, but the ball is clear
