"""The Navigator in the closed loop: it reaches the ball, respects the limits, avoids the
robots, and is deterministic."""

import math
from pathlib import Path

import numpy as np
import pytest

import pfnav
from pfnav.robot import DiffDrive, Navigator, RunOutcome, simulate
from pfnav.robot.drive import arc
from pfnav.robot.settings import Approach, Control, Escape, Potential, Prediction, Safety
from pfnav.scenarios.random import random_soccer_scenes
from pfnav.units import wrap


@pytest.mark.parametrize("name", ["paper-1", "paper-2"])
def test_the_paper_scenes_are_driven_to_the_ball_without_a_collision(name):
    run = simulate(pfnav.load_scenario(name))
    assert run.outcome is RunOutcome.REACHED and run.collisions == 0
    assert run.min_clearance > 0.0 and run.time < 5.0


def test_the_papers_trap_holds_the_field_and_the_higher_layer_gets_it_out():
    s = pfnav.load_scenario("paper-3")
    held = simulate(s, Navigator(escape=False))
    assert held.outcome is RunOutcome.LOCAL_MINIMUM and held.collisions == 0
    nav = Navigator()
    out = simulate(s, nav)
    assert out.outcome is RunOutcome.REACHED and out.collisions == 0
    assert nav.escapes == 1 and out.time > held.time - 1.0


def test_no_escape_is_planned_among_moving_robots():
    s = pfnav.load_scenario("paper-3")
    nav = Navigator()
    run = simulate(s, nav, obstacle_velocities=[(0.0, 0.01)] * 5)  # nearly still: planned
    assert nav.escapes == 1 and run.outcome is RunOutcome.REACHED
    nav = Navigator()
    moving = [(0.3, 0.0), (-0.3, 0.0), (0.0, 0.3), (0.0, -0.3), (0.2, 0.2)]
    simulate(s, nav, obstacle_velocities=moving, seconds=4)
    assert nav.escapes == 0


def test_the_limits_hold_at_every_tick():
    s = pfnav.load_scenario("paper-2")
    run = simulate(s)
    robot = DiffDrive()
    w = run.wheels[:-1]
    assert np.abs(w).max() <= robot.max_speed + 1e-12
    change = np.abs(np.diff(np.vstack([[0.0, 0.0], w]), axis=0))
    assert change.max() <= robot.max_accel / run.rate_hz + 1e-12
    # Each pose is the exact arc of the command given at the tick before it.
    for k in range(len(w)):
        assert run.poses[k + 1] == pytest.approx(
            arc(*run.poses[k], w[k, 0], w[k, 1], robot.track, 1 / run.rate_hz), abs=1e-12)


def test_the_same_inputs_give_the_same_commands():
    a = simulate(pfnav.load_scenario("paper-1"))
    b = simulate(pfnav.load_scenario("paper-1"))
    np.testing.assert_array_equal(a.poses, b.poses)
    np.testing.assert_array_equal(a.wheels, b.wheels)
    nav = Navigator()
    first = [nav.step((0.2, 0.2, 0.3), (1.0, 1.0), [(0.6, 0.6)]) for _ in range(5)]
    nav.reset()
    again = [nav.step((0.2, 0.2, 0.3), (1.0, 1.0), [(0.6, 0.6)]) for _ in range(5)]
    assert first == again


def test_random_soccer_scenes_are_reached_without_collisions():
    runs = [simulate(s) for s in random_soccer_scenes(40, seed=3)]
    outcomes = [r.outcome for r in runs]
    assert outcomes == [RunOutcome.REACHED] * 40  # 200 of 200 with seed 3


def test_it_drives_backwards_when_that_is_the_shorter_turn():
    nav = Navigator()
    cmds = [nav.step((0.75, 0.65, 0.0), (0.35, 0.65), []) for _ in range(30)]
    assert all(c.left < 0 and c.right < 0 for c in cmds[5:])  # the ball is behind it
    assert not nav.forward


@pytest.mark.parametrize("x0,y0,speed", [(0.6, 1.15, 0.8), (0.7, 1.25, 0.8),
                                         (0.6, 1.25, 1.0)])
def test_a_robot_crossing_its_way_is_avoided_with_prediction(x0, y0, speed):
    # A robot comes down across the straight line to the ball: taken where it is now it
    # runs into ours; taken at its closest approach, it is let pass.
    s = pfnav.load_scenario({"start": [0.2, 0.65, 0], "goal": [1.3, 0.65],
                             "obstacles": [[x0, y0]]})
    crossing = [(0.0, -speed)]
    blind = simulate(s, Navigator(prediction=Prediction(horizon=0.0), escape=Escape(dodge=False),
                                   safety=False),
                     obstacle_velocities=crossing)
    seeing = simulate(s, Navigator(prediction=Prediction(horizon=1.0), escape=Escape(dodge=False),
                                    safety=False),
                      obstacle_velocities=crossing)
    assert blind.outcome is RunOutcome.COLLISION
    assert seeing.outcome is RunOutcome.REACHED and seeing.collisions == 0


def test_a_rolling_ball_is_met_where_it_will_be():
    nav = Navigator()
    # A ball rolling up the field: aim ahead of it, not at it.
    fx, fy, _ = nav.direction((0.3, 0.3, 0.0), (1.0, 0.3), [], goal_velocity=(0.0, 0.5))
    assert fy > 0.0 and math.atan2(fy, fx) > math.radians(10)
    fx, fy, _ = nav.direction((0.3, 0.3, 0.0), (1.0, 0.3), [])
    assert abs(fy) < 1e-12


@pytest.mark.parametrize("make,kwargs,key", [
    (Navigator, {"rate_hz": 0}, "rate_hz"), (Navigator, {"rate_hz": math.nan}, "rate_hz"),
    (Potential, {"d0": -1}, "params.d0"), (Potential, {"eta": -2}, "params.eta"),
    (Potential, {"xi": 0}, "params.xi"), (Prediction, {"horizon": -1}, "horizon"),
    (Control, {"cruise": 1.5}, "cruise"), (Navigator, {"method": "navfn"}, "method"),
    (Navigator, {"robot": "vss"}, "robot"), (Navigator, {"field_size": (0, 1)}, "field.size.0"),
    (Potential, {"lookahead_step": 0}, "lookahead_step"),
    (Approach, {"retry": -0.1}, "approach_retry"), (Approach, {"retry": math.nan}, "approach_retry"),
    (Approach, {"run_up": -1}, "approach_run_up"), (Navigator, {"approach": "spiral"}, "approach_method"),
    (Navigator, {"potential": Control()}, "potential"), (Navigator, {"approach": 1.0}, "approach"),
])
def test_bad_navigator_settings_are_refused_at_construction(make, kwargs, key):
    with pytest.raises(pfnav.ScenarioError) as info:
        make(**kwargs)
    assert info.value.key == key


def test_velocities_must_match_the_obstacles():
    with pytest.raises(pfnav.ScenarioError, match="1 velocities for 2 obstacles"):
        Navigator().step((0.2, 0.2, 0), (1, 1), [(0.5, 0.5), (0.7, 0.7)],
                         obstacle_velocities=[(0.1, 0.0)])


def test_the_simulate_command(tmp_path):
    import json

    from typer.testing import CliRunner

    from pfnav.cli import app

    runner = CliRunner()
    r = runner.invoke(app, ["simulate", "paper-2", "--json"])
    assert r.exit_code == 0
    data = json.loads(r.stdout)
    assert data["outcome"] == "reached" and data["collisions"] == 0
    assert data["arrival_heading_error_deg"] is None
    ticks = data["per_tick"]
    assert len(ticks) == data["ticks"] + 1 and set(ticks[0]) == {"t", "robot", "wheels",
                                                                 "obstacles", "ball"}
    assert ticks[-1]["t"] == pytest.approx(data["time_s"])
    r = runner.invoke(app, ["simulate", "paper-3", "--seconds", "0.5"])
    assert r.exit_code == 1 and "timeout after 0.50 s" in r.stdout
    for bad in (["--rate", "0"], ["--seconds", "-1"], ["--rate", "nan"]):
        r = runner.invoke(app, ["simulate", "paper-1", *bad])
        assert r.exit_code == 2 and len(r.stderr.strip().splitlines()) == 1


@pytest.mark.slow
def test_the_navigator_benchmark_reports_every_measurement():
    import json

    from typer.testing import CliRunner

    from pfnav.cli import app

    r = CliRunner().invoke(app, ["bench", "navigator", "--n", "5", "--calls", "200", "--json"])
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    assert [s["calls"] for s in data["steps"]] == [200, 200, 200]
    assert all(s["median_us"] > 0 for s in data["steps"])
    assert sum(data["scenes"]["outcomes"].values()) == 5


def test_the_docs_control_loop_runs_and_reaches_the_ball():
    import re
    from pathlib import Path

    # The loop of docs/navigator.md, found by its anchor (the comment above its block).
    page = (Path(__file__).parents[2] / "docs" / "navigator.md").read_text(encoding="utf-8")
    found = re.findall(r"<!-- example: navigator-loop -->\n```python\n(.*?)\n```", page, re.S)
    assert len(found) == 1
    code = found[0]
    assert len(code.strip().splitlines()) <= 16
    space: dict = {}
    exec(compile(code, "docs/navigator.md", "exec"), space)  # noqa: S102 - our own docs
    assert space["frame"] < 599  # it broke out of the loop: the ball was reached
    assert math.hypot(space["x"] - 0.1, space["y"] - 1.2) < 0.06


def test_a_scenario_with_moving_robots_and_a_rolling_ball_is_run_as_written(tmp_path):
    s = pfnav.load_scenario(Path(__file__).parents[2] / "examples" / "moving-robots.yaml")
    run = simulate(s)
    assert run.outcome is RunOutcome.REACHED and run.collisions == 0
    assert run.rate_hz == 60.0
    # The robots and the ball moved as the file says (the first robot down at 0.8 m/s).
    assert run.obstacles[1, 0, 1] == pytest.approx(1.15 - 0.8 / 60)
    slower = 1.0 - 0.3 / 60 / math.hypot(0.1, 0.5)  # one frame of rolling friction
    assert run.balls[1] == pytest.approx((1.0 + 0.1 * slower / 60, 0.4 + 0.5 * slower / 60))
    # The camera's noise is seeded: the same run again; another seed, another run.
    again = simulate(s)
    np.testing.assert_array_equal(run.poses, again.poses)
    other = simulate(s.replace(seed=1))
    assert not np.array_equal(run.poses, other.poses)


def test_a_late_camera_changes_the_run():
    s = pfnav.load_scenario("paper-1")
    prompt = simulate(s)
    late = simulate(s.replace(sim=type(s.sim)(delay_ticks=6)))
    # The first six frames see the start: the same commands; then the two runs part.
    np.testing.assert_array_equal(late.wheels[:1], prompt.wheels[:1])
    n = min(len(late.poses), len(prompt.poses))
    assert not np.array_equal(prompt.poses[:n], late.poses[:n])


@pytest.mark.parametrize("approach", [0.0, 1.0, -2.5, math.pi])
def test_the_univector_field_arrives_along_the_approach(approach):
    nav = Navigator()
    c, s = math.cos(approach), math.sin(approach)
    ball = (0.75, 0.65)
    back = nav.robot.half + 0.0215
    target = (ball[0] - back * c, ball[1] - back * s)
    # On the approach line behind the ball: straight along the approach.
    for dist in (0.02, 0.1, 0.4):
        p = (target[0] - dist * c, target[1] - dist * s, 0.0)
        ux, uy, _ = nav.approach_direction(p, ball, approach)
        assert abs(wrap(math.atan2(uy, ux) - approach)) < 1e-9
    # Beside the line, either side: turned toward it, mirror images of each other.
    n = (-s, c)
    for side in (1.0, -1.0):
        p = (target[0] - 0.1 * c + side * 0.1 * n[0], target[1] - 0.1 * s + side * 0.1 * n[1])
        ux, uy, _ = nav.approach_direction((*p, 0.0), ball, approach)
        lateral = ux * n[0] + uy * n[1]
        assert lateral * side < 0.0  # back toward the line


def test_a_run_with_an_approach_arrives_along_it():
    s = pfnav.load_scenario({"start": [0.3, 0.3, 0], "goal": [1.0, 0.8], "approach_deg": -90})
    run = simulate(s)
    assert run.outcome is RunOutcome.REACHED
    assert run.arrival_heading_error is not None and run.arrival_heading_error < 10.0
    plain = simulate(s.replace(approach=None))
    assert plain.arrival_heading_error is None


@pytest.mark.slow
def test_the_motion_benchmark_compares_every_navigator(tmp_path):
    import json

    from typer.testing import CliRunner

    from pfnav.cli import app

    r = CliRunner().invoke(app, ["bench", "motion", "--n", "4", "--json", "--csv",
                                 str(tmp_path / "m.csv"), "--plot", str(tmp_path / "m.png")])
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    assert [s["name"] for s in data["navigators"]] == ["paper", "prediction",
                                                       "relative-velocity", "dodge", "window",
                                                       "univector", "ditch", "stage"]
    assert all(s["runs"] == 4 for s in data["navigators"])
    for s in data["navigators"][:5]:
        assert s["heading_error_median_deg"] is None  # no approach asked of them
        assert s["approach_allowed_runs"] == 0
    assert len((tmp_path / "m.csv").read_text().splitlines()) == 1 + 4 * 8
    assert (tmp_path / "m.png").read_bytes()[:4] == b"\x89PNG"
    from pfnav.bench.motion import START_GAP, scene

    assert scene(3, 0) == scene(3, 0) and scene(3, 0) != scene(4, 0)
    # No scene starts with the ball at the robot (seed 1's scene 35 was drawn so once).
    assert all(math.dist(s.start[:2], s.goal) >= START_GAP
               for s in (scene(i, seed) for i in range(60) for seed in (0, 1)))


def test_the_relative_velocity_barrier_is_felt_earlier_only_while_closing():
    # A robot 20 cm ahead, out of d0's reach: felt only when the two are closing.
    plain = Navigator()
    rv = Navigator(prediction=Prediction(relative_velocity=True))
    for nav in (plain, rv):
        nav.last = type(nav.last)(1.0, 1.0)  # driving forward at 1 m/s along +x
    pose, ball, other = (0.3, 0.65, 0.0), (1.3, 0.65), [(0.5, 0.66)]
    fx_plain, fy_plain, _ = plain.direction(pose, ball, other, obstacle_velocities=[(-0.5, 0)])
    fx_rv, fy_rv, _ = rv.direction(pose, ball, other, obstacle_velocities=[(-0.5, 0.0)])
    assert abs(math.atan2(fy_rv, fx_rv)) > abs(math.atan2(fy_plain, fx_plain)) + 0.05
    runs_away = rv.field.predicted(0.3, 0.65, 0.0, [0.5, 0.66], [1.5, 0.0], 1.0)[2]
    comes = rv.field.predicted(0.3, 0.65, 0.0, [0.5, 0.66], [-0.5, 0.0], 1.0)[2]
    assert runs_away == [0.0] and comes[0] == pytest.approx(1.5 ** 2 / (2 * rv.brake),
                                                             rel=1e-2)


def test_a_routed_robot_drives_its_loop_and_the_navigator_knows_its_velocity():
    s = pfnav.load_scenario({"start": [0.2, 0.2, 0], "goal": [1.3, 1.1],
                             "obstacles": [{"center": [0.7, 0.9], "speed": 0.6,
                                            "waypoints": [[0.7, 0.4], [0.9, 0.4]]}]})
    run = simulate(s, seconds=3)
    # 0.6 m/s down from (0.7, 0.9): 0.2 m in 20 frames, the corner at 0.5 m, then along x.
    np.testing.assert_allclose(run.obstacles[20, 0], (0.7, 0.7), atol=1e-9)
    if len(run.obstacles) > 60:
        np.testing.assert_allclose(run.obstacles[60, 0], (0.8, 0.4), atol=1e-9)
    seen = []

    class Spy(Navigator):
        def step(self, *args, **kwargs):
            seen.append(kwargs.get("obstacle_velocities"))
            return super().step(*args, **kwargs)

    simulate(s, Spy(), seconds=0.2)
    np.testing.assert_allclose(seen[0][0], (0.0, -0.6))


@pytest.mark.parametrize("i", [10, 23, 31])
def test_a_robot_about_to_run_into_ours_is_dodged(i):
    # Motion-benchmark scenes (seed 0) where a robot runs into ours unless it gets out of
    # the way.
    from pfnav.bench.motion import scene

    s = scene(i, 0).replace(approach=None)
    assert simulate(s, Navigator(escape=Escape(dodge=False), safety=False), seconds=10).outcome \
        is RunOutcome.COLLISION
    run = simulate(s, Navigator(safety=False), seconds=10)
    assert run.outcome is RunOutcome.REACHED and run.collisions == 0


def test_nothing_is_dodged_when_no_robot_comes_close():
    nav = Navigator()
    assert nav._threat(0.3, 0.3, 0.0, [1.0, 1.0], [0.5, 0.0]) is None  # passes far
    assert nav._threat(0.3, 0.3, 0.0, [0.8, 0.3], [0.5, 0.0]) is None  # moves away
    way = nav._threat(0.3, 0.3, 0.0, [0.8, 0.3], [-0.8, 0.0])  # head on, 0.6 s away
    assert way is not None and abs(way[0]) < 1e-12 and way[1] != 0.0  # across its path


#: One frame's good inputs; each bad case below replaces one of them.
FRAME = {"pose": (0.2, 0.3, 0.5), "goal": (1.0, 0.9), "obstacles": [(0.6, 0.6), (0.4, 0.9)],
         "obstacle_velocities": [(0.1, 0.0), (0.0, -0.2)], "goal_velocity": (0.1, 0.1),
         "approach": 0.4}
#: The Navigator's ways to arrive: the paper's field alone (no approach) and each method.
MODES = [None, "stage", "univector", "ditch"]
BAD_FRAMES = [
    ("pose", (0.2, 0.3)), ("pose", (0.2, 0.3, 0.5, 0.1)), ("pose", "abc"), ("pose", None),
    ("pose", {"x": 0.2, "y": 0.3, "theta": 0.5}), ("pose", 0.2), ("pose", [[0.2], [0.3], [0.5]]),
    ("goal", (1.0,)), ("goal", (1.0, 0.9, 0.0)), ("goal", "b1"), ("goal", None), ("goal", {}),
    ("obstacles", np.zeros((2, 1))), ("obstacles", np.zeros((2, 3))),
    ("obstacles", np.zeros((2, 2, 2))), ("obstacles", [0.6, 0.6]),
    ("obstacles", [(0.6, 0.6), (0.4,)]), ("obstacles", [(0.6, 0.6, 0.1)]),
    ("obstacles", [[0.6, 0.6], [0.4, 0.9, 1.0]]), ("obstacles", "ab"), ("obstacles", None),
    ("obstacles", {"a": (0.6, 0.6)}), ("obstacles", [("a", "b")]),
    ("obstacles", np.array([[0.6 + 1j, 0.6]])),
    ("obstacle_velocities", [(0.1, 0.0), (0.0,)]), ("obstacle_velocities", np.zeros((2, 3))),
    ("obstacle_velocities", "fast"), ("goal_velocity", (0.1,)), ("goal_velocity", "up"),
    ("approach", "left"), ("approach", (0.4,)), ("approach", True),
]
NOT_FINITE = [(key, value) for value in (math.nan, math.inf, -math.inf) for key, value in (
    ("pose", (value, 0.3, 0.5)), ("pose", (0.2, 0.3, value)), ("goal", (1.0, value)),
    ("obstacles", [(0.6, 0.6), (value, 0.9)]), ("obstacles", np.array([[0.6, value]])),
    ("obstacle_velocities", [(0.1, 0.0), (0.0, value)]), ("goal_velocity", (value, 0.1)),
    ("approach", value))]
#: Beyond the frame's bound (±1e4, as a scenario's coordinates): refused, not overflowed.
HUGE = [("pose", (1e300, 0.3, 0.5)), ("pose", (0.2, -1e5, 0.5)), ("goal", (1.0, 2e4)),
        ("obstacles", [(0.6, 0.6), (1e300, 0.9)]), ("obstacles", np.array([[-1e300, 0.6]])),
        ("obstacle_velocities", [(0.1, 0.0), (0.0, 1e300)]), ("goal_velocity", (1e300, 0.1))]


def _frame(mode, **change):
    frame = dict(FRAME, approach=None if mode is None else FRAME["approach"])
    frame.update(change)
    return frame


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("key,value", BAD_FRAMES + NOT_FINITE + HUGE)
def test_a_bad_frame_is_a_value_error_naming_the_argument(mode, key, value):
    nav = Navigator(approach=mode or "stage")
    with pytest.raises(ValueError) as info:
        nav.step(**_frame(mode, **{key: value}))
    assert isinstance(info.value, pfnav.ScenarioError) and info.value.key == key
    assert str(info.value).startswith(f"Navigator.step: {key}: expected ")
    assert "\n" not in str(info.value)
    assert nav.last.left == 0.0 and nav.last.right == 0.0  # nothing was driven on it


def test_the_errors_say_what_is_wrong():
    nav = Navigator()
    cases = [({"obstacles": np.zeros((3, 1))}, "obstacles: expected an (N, 2) array of finite "
              "numbers (got shape (3, 1))"),
             ({"obstacles": [(0.6, 0.6), (0.4,)]}, "(got a ragged list)"),
             ({"pose": (0.2, math.nan, 0.5)}, "pose: expected (x, y, theta), 3 finite numbers "
              "(got nan at [1])"),
             ({"obstacles": [(0.6, 0.6), (1e300, 0.9)]}, "obstacles: expected values within "
              "±10000 m (got 1e+300 at [1, 0])"),
             ({"goal_velocity": (1e300, 0.1)}, "within ±10000 m/s"),
             ({"approach": math.inf}, "approach: expected an angle in radians, a finite "
              "number, or None (got inf)"),
             ({"goal": None}, "goal: expected (x, y), 2 finite numbers (got None)")]
    for change, text in cases:
        with pytest.raises(pfnav.ScenarioError) as info:
            nav.step(**_frame("stage", **change))
        assert text in str(info.value)


@pytest.mark.parametrize("mode", MODES)
def test_a_frame_as_tuples_lists_arrays_or_other_sequences_drives_the_same(mode):
    # The fast path (tuples, lists, float arrays) and the thorough one (anything else
    # array-like) read a frame alike.
    from collections import deque

    ways = [
        FRAME,
        {k: list(v) if isinstance(v, tuple) else v for k, v in FRAME.items()},
        {k: np.asarray(v, dtype=float) if k != "approach" else np.float64(v)
         for k, v in FRAME.items()},
        {k: deque(v) if k != "approach" else np.float64(v) for k, v in FRAME.items()},
        {**FRAME, "obstacles": np.array([[6, 6], [4, 9]]) / 10, "goal": np.array([1, 0.9])},
    ]
    commands = []
    for frame in ways:
        nav = Navigator(approach=mode or "stage")
        frame = dict(frame)
        if mode is None:
            frame["approach"] = None
        commands.append([nav.step(**frame) for _ in range(3)])
    assert all(c == commands[0] for c in commands)
    assert all(math.isfinite(c.left) and math.isfinite(c.right) for c in commands[0])
    # whole numbers, in an int array or a list, are the same as floats
    from decimal import Decimal
    from fractions import Fraction

    ints = [Navigator().step((0, 1, 0), (1, 1), o) for o in (
        np.array([[1, 0]]), [(1, 0)], [(1.0, 0.0)], ((1, 0.0),), [(Decimal(1), Fraction(0))],
        np.array([[Decimal(1), Fraction(0)]], dtype=object))]
    assert all(c == ints[0] for c in ints)


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("engine", ["kernel", "reference"])
def test_frames_at_the_bound_drive_finite_commands(mode, engine):
    # Within ±1e4 m everything a step squares stays finite, in every mode and both
    # engines; and many robots whose coordinates together exceed the fast path's screen
    # (their norm) are still taken.
    b = 1e4
    frames = [
        {"pose": (b, -b, 1e300), "goal": (-b, b), "obstacles": [(b, b), (-b, -b)],
         "obstacle_velocities": [(b, -b), (-b, b)], "goal_velocity": (b, b), "approach": 1e300},
        {"pose": (0.2, 0.3, 0.0), "goal": (1.0, 0.9), "obstacles": [(9e3, 9e3)] * 3,
         "obstacle_velocities": None, "goal_velocity": None, "approach": -1e300},
    ]
    for frame in frames:
        nav = Navigator(approach=mode or "stage", engine=engine)
        frame = dict(frame, approach=None if mode is None else frame["approach"])
        for _ in range(3):
            cmd = nav.step(**frame)
            assert math.isfinite(cmd.left) and math.isfinite(cmd.right)
    fx, fy, _ = Navigator().direction((0.2, 0.3, 0.0), (1.0, 0.9), [(9e3, 9e3)] * 3)
    assert math.isfinite(fx) and math.isfinite(fy)


def test_direction_and_approach_direction_check_their_inputs_too():
    nav = Navigator()
    with pytest.raises(pfnav.ScenarioError, match="obstacles: expected an"):
        nav.direction((0.2, 0.3, 0.5), (1.0, 0.9), np.zeros((2, 3)))
    with pytest.raises(pfnav.ScenarioError, match="approach: expected an angle"):
        nav.direction((0.2, 0.3, 0.5), (1.0, 0.9), approach=math.nan)
    with pytest.raises(pfnav.ScenarioError, match="pose: expected values within"):
        nav.approach_direction((1e300, 0.3, 0.5), (1.0, 0.9), 0.4, [(0.6, 0.6)])
    with pytest.raises(pfnav.ScenarioError, match="approach: expected an angle"):
        nav.approach_direction((0.2, 0.3, 0.5), (1.0, 0.9), math.inf)


@pytest.mark.parametrize("make,kwargs,key", [
    (Potential, {"walls": "yes"}, "walls"), (Potential, {"walls": 2}, "walls"),
    (Potential, {"walls": None}, "walls"), (Navigator, {"escape": "no"}, "escape"),
    (Escape, {"plan": "no"}, "escape"), (Escape, {"dodge": 0.5}, "dodge"),
    (Safety, {"enabled": None}, "safety"), (Navigator, {"safety": "off"}, "safety"),
    (Prediction, {"relative_velocity": []}, "relative_velocity"),
    (Approach, {"fit": "true"}, "approach_fit"), (Safety, {"steps": 1.5}, "safety_steps"),
    (Safety, {"steps": "24"}, "safety_steps"),
])
def test_flags_and_counts_are_refused_at_construction(make, kwargs, key):
    with pytest.raises(pfnav.ScenarioError) as info:
        make(**kwargs)
    assert info.value.key == key and "\n" not in str(info.value)


def test_flags_take_bools_numpys_and_zero_or_one():
    # The numbers 0 and 1 are what a strategy's NAME[key=number] settings give.
    assert Navigator(potential=Potential(walls=np.True_)).walls is True
    assert Navigator(potential=Potential(walls=1)).walls is True
    assert Navigator(escape=Escape(dodge=0.0)).dodge is False
    assert Navigator(safety=Safety(steps=24.0)).window.steps == 24
