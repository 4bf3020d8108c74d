"""The dynamic window (``robot/safety.py``) and its compiled twin; the approach's fit to
the walls and the staged approach."""

import math

import numpy as np
import pytest

from pfnav.errors import ScenarioError
from pfnav.robot import DiffDrive, Navigator, RunOutcome, simulate
from pfnav.robot.safety import HARD, NONE, SOFT, Window, rollout, safe_wheels
from pfnav.robot.univector import feasible_approach

ROBOT = DiffDrive()


def _window(**kw):
    return Window(ROBOT, (1.5, 1.3), **kw)


def test_a_robot_head_on_is_a_contact_and_one_moving_away_is_not():
    w = _window()
    ball = (1.4, 0.65, 0.0, 0.0, 0.059, True)
    # Ours at 1 m/s toward +x; another 0.4 m ahead coming at us at 0.8 m/s: they meet
    # within the horizon (the closing speed is 1.8 m/s, contact at 0.116 m).
    t, kind, near, _, _ = rollout(0.3, 0.65, 0.0, 1.0, 1.0, 1.0, 1.0, [0.7, 0.65],
                                  [-0.8, 0.0], w.params, ball)
    assert kind == HARD and 0.1 < t < 0.2 and near < 0.116 + 0.02
    t, kind, _, _, _ = rollout(0.3, 0.65, 0.0, 1.0, 1.0, 1.0, 1.0, [0.7, 0.65],
                               [1.2, 0.0], w.params, ball)
    assert kind == NONE and math.isinf(t)


def test_the_walls_soon_are_a_contact_and_later_only_soft():
    w = _window()
    far = (0.1, 0.1, 0.0, 0.0, 0.059, True)
    # 0.1 m from the right wall at 1 m/s: out of the field within 0.2 s.
    _, kind, _, _, _ = rollout(1.37, 0.65, 0.0, 1.0, 1.0, 1.0, 1.0, [], [], w.params, far)
    assert kind == HARD
    # 0.4 m away: out only after 0.2 s, which a turn may still avoid.
    _, kind, _, _, _ = rollout(1.05, 0.65, 0.0, 1.0, 1.0, 1.0, 1.0, [], [], w.params, far)
    assert kind == SOFT


def test_the_ball_ends_a_rollout_when_it_may_be_met_and_is_a_body_when_not():
    w = _window()
    meet = (0.6, 0.65, 0.0, 0.0, 0.059, True)
    keep_clear = (0.6, 0.65, 0.0, 0.0, 0.085, False)
    args = (0.4, 0.65, 0.0, 1.0, 1.0, 1.0, 1.0, [], [], w.params)
    assert rollout(*args, meet)[1] == NONE
    assert rollout(*args, keep_clear)[1] == HARD


def test_a_safe_command_is_kept_and_an_unsafe_one_replaced_by_a_safe_one():
    w = _window()
    ball = (1.4, 0.65, 0.0, 0.0, 0.059, True)
    # Nothing near: the wanted wheels stand.
    assert safe_wheels(0.3, 0.65, 0.0, 0.5, 0.5, 1.0, 1.0, 1.0, 0.0, [1.2, 1.1], [0.0, 0.0],
                       w.params, ball) == (0, 1.0, 1.0)
    # A robot crossing our way from the left at 0.8 m/s: the wanted full speed ahead
    # meets it; what the window gives instead is safe over the horizon.
    others, speeds = [0.55, 0.95], [0.0, -0.8]
    changed, left, right = safe_wheels(0.3, 0.65, 0.0, 1.0, 1.0, 1.2, 1.2, 1.0, 0.0, others,
                                       speeds, w.params, ball)
    assert changed == 1
    assert rollout(0.3, 0.65, 0.0, 1.0, 1.0, left, right, others, speeds, w.params,
                   ball)[1] != HARD


def test_the_compiled_window_equals_the_reference():
    rng = np.random.default_rng(7)
    kernel, reference = _window(), _window(engine="reference")
    changed = 0
    for _ in range(300):
        x, y = rng.uniform(0.1, 1.4), rng.uniform(0.1, 1.2)
        theta = rng.uniform(-math.pi, math.pi)
        left, right = rng.uniform(-1.2, 1.2, 2)
        want = rng.uniform(-1.2, 1.2, 2)
        d = rng.normal(size=2)
        centres = [float(v) for v in rng.uniform(0.0, 1.5, 10) * ([1.0, 0.87] * 5)]
        velocities = [float(v) for v in rng.uniform(-0.8, 0.8, 10)]
        ball = (float(rng.uniform(0.1, 1.4)), float(rng.uniform(0.1, 1.2)), 0.3, -0.2,
                0.059, bool(rng.integers(2)))
        args = (x, y, theta, left, right, want[0], want[1], d[0], d[1], centres, velocities,
                ball)
        a, b = kernel.wheels(*args), reference.wheels(*args)
        assert a == pytest.approx(b, abs=1e-12)
        changed += a != (want[0], want[1])
    assert changed > 30  # the comparison covers the window's choice, not only the pass


@pytest.mark.parametrize("key,value", [("safety_s", 0.0), ("safety_steps", 0),
                                       ("safety_margin", -0.1), ("safety_walls_s", -1.0),
                                       ("engine", "fast")])
def test_bad_window_settings_are_one_line_errors(key, value):
    for safety in (True, False):  # checked even where the window is off
        with pytest.raises(ScenarioError) as e:
            Navigator(safety=safety, **{key: value})
        assert "\n" not in str(e.value)


@pytest.mark.parametrize("i", [1, 27, 52])
def test_motion_scenes_the_dodge_alone_loses_are_reached_with_the_window(i):
    # Motion-benchmark scenes (seed 0) where the field and the dodge (the last default)
    # run into a robot or a wall (3 of the first 60; 26 the window does not reach either,
    # though it does not collide); the window keeps clear.
    from pfnav.bench.motion import scene

    s = scene(i, 0).replace(approach=None)
    assert simulate(s, Navigator(safety=False), seconds=10).outcome is RunOutcome.COLLISION
    run = simulate(s, Navigator(), seconds=10)
    assert run.outcome is RunOutcome.REACHED and run.collisions == 0


def test_an_approach_the_walls_forbid_is_turned_to_the_nearest_they_allow():
    fit = lambda bx, by, a: feasible_approach(bx, by, a, 0.059, 0.1, 0.053, 1.5, 1.3)  # noqa: E731
    # Mid-field every direction is allowed.
    for a in (0.0, 1.0, -2.5, math.pi):
        assert fit(0.75, 0.65, a) == a
    # Against the right wall: to move +x at the ball (coming from the left) is allowed;
    # to move −x (coming from inside the wall) is not, and turns to run along the wall.
    assert fit(1.44, 0.65, 0.0) == 0.0
    turned = fit(1.44, 0.65, math.pi - 0.1)
    assert turned is not None and abs(abs(math.sin(turned)) - 1.0) < 0.15
    # Deep in a corner not even that fits.
    assert fit(1.49, 0.01, 0.0) is None or fit(1.49, 0.01, 0.0) != 0.0


def test_the_staged_approach_arrives_along_it_from_in_front_of_the_ball():
    import pfnav

    # The robot starts on the far side of the ball: it must go round, not through.
    s = pfnav.load_scenario({"start": [1.0, 0.65, math.pi], "goal": [0.7, 0.65],
                             "obstacles": [[0.3, 1.1]], "approach_deg": 0.0})
    run = simulate(s, Navigator(approach_method="stage"), seconds=10)
    assert run.outcome is RunOutcome.REACHED
    assert run.arrival_heading_error is not None and run.arrival_heading_error < 15.0


@pytest.mark.parametrize("settings", [{}, {"walls": True}, {"barrier": "goal-near-1"},
                                      {"barrier": "goal-near-2", "walls": True},
                                      {"relative_velocity": True}])
def test_the_compiled_look_ahead_equals_the_reference(settings):
    rng = np.random.default_rng(11)
    kernel = Navigator(**settings)
    reference = Navigator(engine="reference", **settings)
    for _ in range(200):
        pose = (float(rng.uniform(0.05, 1.45)), float(rng.uniform(0.05, 1.25)),
                float(rng.uniform(-3.1, 3.1)))
        goal = (float(rng.uniform(0.1, 1.4)), float(rng.uniform(0.1, 1.2)))
        others = rng.uniform(0.0, 1.3, (5, 2))
        speeds = rng.uniform(-0.8, 0.8, (5, 2)) if settings.get("relative_velocity") else None
        a = kernel.direction(pose, goal, others, obstacle_velocities=speeds)
        b = reference.direction(pose, goal, others, obstacle_velocities=speeds)
        assert a == b  # to the bit
