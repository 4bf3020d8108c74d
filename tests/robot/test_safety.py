"""The dynamic window (``robot/safety.py``) and its compiled twin; the approach's fit to
the walls and the staged approach."""

import math

import numpy as np
import pytest

from pfnav.errors import ScenarioError
from pfnav.robot import DiffDrive, Navigator, RunOutcome, simulate
from pfnav.robot.safety import HARD, LEVELS, NONE, SOFT, Window
from pfnav.robot.safety import rollout as _rollout
from pfnav.robot.safety import safe_wheels as _safe_wheels
from pfnav.robot.settings import FLAT, Approach, Escape, Potential, Prediction, Safety
from pfnav.robot.univector import feasible_approach

ROBOT = DiffDrive()


def _rows(flat):
    return np.array(flat, dtype=float).reshape(-1, 2)


def rollout(x, y, theta, left, right, goal_left, goal_right, others, speeds, params, ball):
    """``safety.rollout`` (the Python) on flat lists of the others' centres and speeds."""
    return _rollout(x, y, theta, left, right, goal_left, goal_right, _rows(others),
                    _rows(speeds), len(others) // 2, np.array(params), np.array(ball, float))


def safe_wheels(x, y, theta, left, right, want_left, want_right, dx, dy, centres,
                velocities, params, ball):
    """``safety.safe_wheels`` (the Python) on flat lists."""
    return _safe_wheels(x, y, theta, left, right, want_left, want_right, dx, dy,
                        _rows(centres), _rows(velocities), np.array(params),
                        np.array(ball, float), np.array(LEVELS))


def _window(**kw):
    return Window(ROBOT, (1.5, 1.3), **kw)


def test_in_a_goal_only_going_further_out_is_a_contact():
    w = _window()
    ball = (1.0, 0.65, 0.0, 0.0, 0.059, True)
    # Inside the left goal's pocket (x < 0, its back 0.1 m behind the line), facing +x:
    # out into the field is free, deeper in is the wall.
    for x in (-0.06, 0.0, 0.02):
        assert rollout(x, 0.65, 0.0, 0.0, 0.0, 1.0, 1.0, [], [], w.params, ball)[1] == NONE
        assert rollout(x, 0.65, 0.0, 0.0, 0.0, -1.0, -1.0, [], [], w.params, ball)[1] == HARD
    # And so the window does not pin it against the back of the goal.
    nav = Navigator()
    for _ in range(30):
        cmd = nav.step((-0.06, 0.6, 0.0), (0.04, 0.5), [(1.0, 1.0)], [(0.0, 0.0)])
    assert 0.5 * (cmd.left + cmd.right) > 0.3


@pytest.mark.parametrize("engine", ["auto", "reference"])
def test_a_robot_held_against_a_wall_drives_off_it_the_way_the_field_leads(engine):
    # At the back of the left goal, wheels last at full reverse (held there, not moving):
    # every pair's rollout goes further in at its first step. The field leads out, +x:
    # frame by frame the window takes the pairs that go furthest out, so the wheels,
    # held to their acceleration, come round to forward; the full reverse, which every
    # pair ties with on the latest contact, would pin it there.
    from pfnav.robot.drive import limit

    w = _window(engine=engine)
    ball = (1.0, 0.65, 0.0, 0.0, 0.085, False)
    left, right = -1.2, -1.2
    for _ in range(30):
        want = w.wheels(-0.062, 0.6, 0.0, left, right, 1.2, 1.2, 1.0, 0.0, [], [], ball)
        left, right = limit(*want, left, right, ROBOT, 1 / 60)
    assert left > 0.5 and right > 0.5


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


def test_the_compiled_window_is_the_python_one_to_the_bit():
    # One source: the compiled functions are the Python ones compiled, and give its bits.
    from pfnav.planners import window_core
    from pfnav.planners.engine import compiled

    window = compiled("window")
    assert window.rollout.py_func is window_core.rollout is _rollout
    assert window.safe_wheels.py_func is window_core.safe_wheels is _safe_wheels
    rng = np.random.default_rng(3)
    w = _window()
    params, levels = np.array(w.params), np.array(LEVELS)
    changed = 0
    for i in range(200):
        x, y = float(rng.uniform(0.1, 1.4)), float(rng.uniform(0.1, 1.2))
        if i % 5 == 0:  # in a goal's pocket, beyond the field's rectangle
            x = float(rng.choice([-1.0, 1.0]) * rng.uniform(0.0, 0.06)) % 1.5
        pose = (x, y, float(rng.uniform(-math.pi, math.pi)))
        wheels = tuple(float(v) for v in rng.uniform(-1.2, 1.2, 4))
        lead = tuple(float(v) for v in rng.normal(size=2))
        centres = rng.uniform(0.0, 1.5, (5, 2)) * [1.0, 0.87]
        speeds = rng.uniform(-0.8, 0.8, (5, 2))
        ball = np.array([rng.uniform(0.1, 1.4), rng.uniform(0.1, 1.2), 0.3, -0.2, 0.059,
                         float(rng.integers(2))])
        n = int(rng.integers(0, 6))
        args = (*pose, *wheels, centres, speeds, n, params, ball)
        assert window.rollout(*args) == window.rollout.py_func(*args)
        args = (*pose, *wheels, *lead, centres, speeds, params, ball, levels)
        a, b = window.safe_wheels(*args), window.safe_wheels.py_func(*args)
        assert a == b and all(type(v) is type(u) or float(v) == u for v, u in zip(a, b))
        changed += a[0]
    assert changed > 20  # the comparison covers the window's choice, not only the pass


def test_the_compiled_window_equals_the_reference():
    rng = np.random.default_rng(7)
    kernel, reference = _window(), _window(engine="reference")
    changed = 0
    for i in range(300):
        x, y = rng.uniform(0.1, 1.4), rng.uniform(0.1, 1.2)
        if i % 5 == 0:  # in a goal's pocket, beyond the field's rectangle
            x = float(rng.choice([-1.0, 1.0]) * rng.uniform(0.0, 0.06)) % 1.5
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
        assert a == b  # to the bit
        changed += a != (want[0], want[1])
    assert changed > 30  # the comparison covers the window's choice, not only the pass


@pytest.mark.parametrize("key,value", [("safety_s", 0.0), ("safety_steps", 0),
                                       ("safety_margin", -0.1), ("safety_walls_s", -1.0),
                                       ("engine", "fast")])
def test_bad_window_settings_are_one_line_errors(key, value):
    for safety in (True, False):  # checked even where the window is off
        with pytest.raises(ScenarioError) as e:
            if key == "engine":
                Navigator(safety=safety, engine=value)
            else:
                Navigator(safety=Safety(enabled=safety, **{FLAT[key][1]: value}))
        assert "\n" not in str(e.value) and e.value.key == key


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
    run = simulate(s, Navigator(approach="stage"), seconds=10)
    assert run.outcome is RunOutcome.REACHED
    assert run.arrival_heading_error is not None and run.arrival_heading_error < 15.0


@pytest.mark.parametrize("settings", [
    {}, {"potential": Potential(walls=True)}, {"potential": Potential(barrier="goal-near-1")},
    {"potential": Potential(barrier="goal-near-2", walls=True)},
    {"prediction": Prediction(relative_velocity=True)}])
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
        # and with the paper's ditch, now a term of the same loop (compiled too)
        approach = float(rng.uniform(-3.1, 3.1))
        a = kernel.direction(pose, goal, others, obstacle_velocities=speeds, approach=approach)
        b = reference.direction(pose, goal, others, obstacle_velocities=speeds,
                                approach=approach)
        assert a == b


def test_the_look_ahead_is_one_function_compiled_or_run_as_its_own_python():
    from pfnav.planners.compiled import lookahead

    # The kernel engine's one call runs the compiled look-ahead (and the prediction);
    # the reference runs the look-ahead's own Python.
    for engine, runs in (("kernel", lookahead.direction),
                         ("reference", lookahead.lookahead.py_func)):
        for method in ("stage", "ditch"):
            nav = Navigator(engine=engine, approach=method)
            nav.step((0.2, 0.3, 0.0), (1.0, 0.9), [(0.6, 0.6)], approach=0.4)
            nav.step((0.2, 0.3, 0.0), (1.0, 0.9), [(0.6, 0.6)])
            assert nav.field._kernel is runs, (engine, method)


def _lined(depth: float, lateral: float):
    """The staged approach's direction for a robot lined up behind a ball at (0.75, 0.65)
    to be met along +x, ``depth`` behind where its face meets it, ``lateral`` off the
    line."""
    from pfnav.robot import approach as approaches

    nav = Navigator()
    nav.lined_up = True
    back = ROBOT.half + approaches.BALL_RADIUS + depth
    fx, fy, _ = nav.arrival.direction(0.75 - back, 0.65 + lateral, 0.0, 0.75, 0.65, 0.0,
                                      [], None, 0.0)
    return math.degrees(math.atan2(fy, fx))


def test_on_the_line_the_pull_back_onto_it_fades_at_the_ball():
    from pfnav.robot.approach import LINE_FADE

    # Far back, 2 cm off the line: turned onto it, atan(2 / 4 cm) = 26.6°.
    assert _lined(0.2, 0.02) == pytest.approx(-math.degrees(math.atan(0.5)), abs=0.01)
    # Half the fade away: half the pull; at the ball: none, so that it meets the ball
    # heading along the approach, off centre but on its face.
    assert _lined(0.5 * LINE_FADE, 0.02) == pytest.approx(-math.degrees(math.atan(0.25)),
                                                          abs=0.01)
    assert _lined(0.0, 0.02) == pytest.approx(0.0, abs=1e-9)
    assert _lined(0.2, 0.0) == pytest.approx(0.0, abs=1e-9)


def test_the_staged_approach_goes_round_the_ball_by_the_side_inside_the_field():
    nav = Navigator()
    # The ball 9 cm off the bottom wall, to be met along +x; the robot in front of it and
    # below the line. Its own side's detour (10 cm below the ball) is inside the wall:
    # it goes round by the top instead.
    fx, fy, _ = nav.arrival.direction(0.9, 0.06, math.pi, 0.75, 0.09, 0.0, [], None, 0.0)
    assert fy > 0.0
    # Mid-field the same place goes round by its own side, below.
    fx, fy, _ = nav.arrival.direction(0.9, 0.6, math.pi, 0.75, 0.65, 0.0, [], None, 0.0)
    assert fy < 0.0


def test_the_point_behind_the_ball_is_no_further_back_than_the_wall():
    nav = Navigator()
    # The ball 10 cm from the left wall, to be met along +x, the robot behind it: the
    # point 12 cm behind its contact point is in the wall; the one it drives to is
    # inside, so the way leads along −x only as far as the field goes.
    x, y = 0.09, 0.5
    fx, fy, _ = nav.arrival.direction(x, y, 0.0, 0.1, 0.65, 0.0, [], None, 0.0)
    # Driven there by the field in a few steps: it ends inside the field.
    for _ in range(200):
        fx, fy, _ = nav.arrival.direction(x, y, 0.0, 0.1, 0.65, 0.0, [], None, 0.0)
        n = math.hypot(fx, fy)
        if n < 1e-9 or nav.lined_up:
            break
        x, y = x + 0.005 * fx / n, y + 0.005 * fy / n
    assert x >= ROBOT.half - 1e-9


def test_held_on_an_approach_the_walls_barely_allow_it_retries_with_a_longer_run_up():
    # The ball 13 cm off the bottom wall, to be met moving up (from below, 10° off): the
    # square fits behind it with no run-up, not with 20 cm of one. The robot is held (it
    # is fed the same pose): after stuck_s it retries with the turned approach, not
    # trapped; held again, it is trapped. Without a retry it is trapped at once.
    ball, approach = (0.75, 0.13), math.radians(80.0)
    assert feasible_approach(*ball, approach, 0.059, 0.0, ROBOT.reach, 1.5, 1.3) == approach
    assert feasible_approach(*ball, approach, 0.059, 0.2, ROBOT.reach, 1.5, 1.3) != approach
    for retry, trapped_after in ((0.2, 2), (None, 1)):
        nav = Navigator(approach=Approach(retry=retry), escape=Escape(stuck_s=0.5))
        stalls = 0
        for _ in range(200):
            nav.step((0.75, 0.4, 0.0), ball, [], approach=approach)
            if nav.trapped:
                break
            stalls = 1 if nav.retried else 0
        assert nav.trapped and stalls + 1 == trapped_after
        assert nav.retried == (retry is not None)
    # A retry that turns nothing (mid-field) is no second chance: trapped at once.
    nav = Navigator(escape=Escape(stuck_s=0.5))
    for _ in range(200):
        nav.step((0.3, 0.4, 0.0), (0.75, 0.65), [], approach=0.0)
        if nav.trapped:
            break
    assert nav.trapped and not nav.retried


def test_the_windows_defaults_are_the_safety_groups():
    """The window's defaults exist once: a Window made alone is the Navigator's default one."""
    w, s = _window(), Safety()
    assert (w.horizon, w.steps, w.margin, w.walls) == (s.rollout_s, s.steps, s.margin,
                                                       s.walls_s)
    nav = Navigator().window
    assert (nav.horizon, nav.steps, nav.margin, nav.walls) == (w.horizon, w.steps, w.margin,
                                                               w.walls)
