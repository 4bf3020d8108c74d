"""Typed modes and values, checked in code as in a file: the same one-line message."""

import math

import numpy as np
import pytest
from typer.testing import CliRunner

import pfnav
from pfnav.cli import app
from pfnav.fields import Repulsive
from pfnav.geometry import Obstacle, ObstacleArrays
from pfnav.scenarios.model import Params, Scenario, WallParams
from pfnav.scenarios.random import random_soccer
from pfnav.scenarios.traps import trap_scenes

BASE = {"start": [0.2, 0.2, 0], "goal": [1.2, 1.0]}


def test_the_typod_distance_is_refused_from_python_and_from_a_file(tmp_path):
    # Before: the kernel reached the ball in 1,797 steps and the reference ended in a
    # local minimum at 1,938: the two engines disagreed on a mode neither checked.
    with pytest.raises(pfnav.ScenarioError) as info:
        pfnav.load_scenario("paper-2").replace(distance="centre")
    assert str(info.value) == ("paper-2: distance: input should be 'center' or 'body' "
                               "(got 'centre')")
    f = tmp_path / "paper-2.yaml"
    f.write_text("start: [1.15, 0.25, 90]\ngoal: [0.15, 0.95]\ndistance: centre\n")
    with pytest.raises(pfnav.ScenarioError) as from_file:
        pfnav.load_scenario(f)
    assert str(from_file.value) == f"{f}: " + str(info.value).split(": ", 1)[1]
    r = CliRunner().invoke(app, ["plan", str(f)])
    assert r.exit_code == 2 and r.stdout == ""


# (what Python builds, the same value in a file's mapping, the key both name)
SAME = [
    (lambda: Scenario(start=(0.2, math.nan, 0.0), goal=(1.2, 1.0)),
     {**BASE, "start": [0.2, math.nan, 0]}, "start.1"),
    (lambda: Scenario(start=(0.2, 0.2, 0.0), goal=(1.2, math.inf)),
     {**BASE, "goal": [1.2, math.inf]}, "goal.1"),
    (lambda: Scenario(start=(0.2, 0.2, 0.0), goal=(2e4, 1.0)),
     {**BASE, "goal": [2e4, 1.0]}, "goal.0"),
    (lambda: Params(d0=-0.1), {**BASE, "params": {"d0": -0.1}}, "params.d0"),
    (lambda: Params(d0=0.0), {**BASE, "params": {"d0": 0.0}}, "params.d0"),
    (lambda: Params(xi=0.0), {**BASE, "params": {"xi": 0.0}}, "params.xi"),
    (lambda: Params(eta=-1.0), {**BASE, "params": {"eta": -1.0}}, "params.eta"),
    (lambda: Params(eta=2e6), {**BASE, "params": {"eta": 2e6}}, "params.eta"),
    (lambda: Params(delta=1e-9), {**BASE, "params": {"delta": 1e-9}}, "params.delta"),
    (lambda: Params(delta=math.nan), {**BASE, "params": {"delta": math.nan}}, "params.delta"),
    (lambda: WallParams(eta=-1.0), {**BASE, "field": {"walls": {"eta": -1.0}}},
     "field.walls.eta"),
    (lambda: WallParams(d0=0.0), {**BASE, "field": {"walls": {"d0": 0.0}}}, "field.walls.d0"),
    (lambda: Scenario(start=(0.2, 0.2, 0.0), goal=(1.2, 1.0), field_size=(0.0, 1.3)),
     {**BASE, "field": {"size": [0.0, 1.3]}}, "field.size.0"),
    (lambda: Scenario(start=(0.2, 0.2, 0.0), goal=(1.2, 1.0), robot_size=-0.075),
     {**BASE, "robot": {"size": -0.075}}, "robot.size"),
    (lambda: Scenario(start=(0.2, 0.2, 0.0), goal=(1.2, 1.0), max_steps=0),
     {**BASE, "max_steps": 0}, "max_steps"),
    (lambda: Scenario(start=(0.2, 0.2, 0.0), goal=(1.2, 1.0), max_steps=10_000_001),
     {**BASE, "max_steps": 10_000_001}, "max_steps"),
    (lambda: Scenario(start=(0.2, 0.2, 0.0), goal=(1.2, 1.0), goal_tolerance=0.0),
     {**BASE, "goal_tolerance": 0.0}, "goal_tolerance"),
    (lambda: Scenario(start=(0.2, 0.2, 0.0), goal=(1.2, 1.0), seed=-1),
     {**BASE, "seed": -1}, "seed"),
    (lambda: Scenario(start=(0.2, 0.2, 0.0), goal=(1.2, 1.0), distance="edge"),
     {**BASE, "distance": "edge"}, "distance"),
    (lambda: Scenario(start=(0.2, 0.2, 0.0), goal=(1.2, 1.0), barrier="gnron"),
     {**BASE, "barrier": "gnron"}, "barrier"),
]


@pytest.mark.parametrize("build,raw,key", SAME, ids=[s[2] for s in SAME])
def test_python_gets_the_message_a_file_gets(build, raw, key):
    with pytest.raises(pfnav.ScenarioError) as in_code:
        build()
    with pytest.raises(pfnav.ScenarioError) as in_file:
        pfnav.load_scenario(raw)
    assert in_code.value.key == in_file.value.key == key
    assert in_code.value.message == in_file.value.message
    assert "\n" not in str(in_code.value)


@pytest.mark.parametrize("build,key,words", [
    (lambda: Obstacle((0.5, 0.5), "circle"), "obstacle.shape",
     "input should be 'point', 'disc' or 'square' (got 'circle')"),
    (lambda: Obstacle((0.5, 0.5), "disc", -0.1), "obstacle.size", "greater than or equal to 0"),
    (lambda: Obstacle((0.5, math.nan)), "obstacle.center.1", "finite"),
    (lambda: Obstacle((0.5,)), "obstacle.center", "expected 2 numbers"),
    (lambda: Obstacle((0.5, 0.5), "square", 0.1, math.inf), "obstacle.angle", "finite"),
    (lambda: Repulsive(ObstacleArrays.from_obstacles([]), distance="centre"), "distance",
     "'center' or 'body'"),
    (lambda: Scenario(start=(0.2, 0.2, 0.0), goal=(1.2, 1.0), max_steps=1.5), "max_steps",
     "valid integer"),
    (lambda: Scenario(start=(0.2, 0.2, 0.0), goal=(1.2, 1.0), max_steps=True), "max_steps",
     "valid integer"),
    (lambda: Scenario(start=(0.2, 0.2, 0.0), goal=(1.2, 1.0), method=""), "method",
     "a method's name"),
    (lambda: Scenario(start=(0.2, 0.2), goal=(1.2, 1.0)), "start", "expected 3 numbers"),
    (lambda: Scenario(start=(0.2, 0.2, 0.0), goal=(1.2, 1.0), obstacles=((0.5, 0.5),)),
     "obstacles.0", "expected an Obstacle"),
    (lambda: Scenario(start=(0.2, 0.2, 0.0), goal=(1.2, 1.0), params={"d0": 0.1}), "params",
     "expected Params"),
])
def test_bad_values_in_code_are_one_line_naming_the_key(build, key, words):
    with pytest.raises(pfnav.ScenarioError) as info:
        build()
    assert info.value.key == key and words in info.value.message
    assert "\n" not in str(info.value)


def test_file_obstacle_errors_name_the_obstacles_index():
    raw = {**BASE, "obstacles": [[0.5, 0.5], {"center": [0.7, 0.7], "size": -1}]}
    with pytest.raises(pfnav.ScenarioError) as info:
        pfnav.load_scenario(raw)
    assert info.value.key == "obstacles.1.size"


def test_values_are_stored_as_plain_floats_and_tuples():
    s = Scenario(start=np.array([0.2, 0.2, 0.0]), goal=[1, 1],
                 obstacles=[Obstacle(np.array([0.5, 0.6]), "disc", np.float32(0.05))])
    assert s.start == (0.2, 0.2, 0.0) and type(s.start[0]) is float
    assert s.goal == (1.0, 1.0) and isinstance(s.obstacles, tuple)
    assert s.obstacles[0].center == (0.5, 0.6) and type(s.obstacles[0].size) is float
    # The same scene from a file plans the same path.
    again = pfnav.load_scenario(s.to_mapping())
    np.testing.assert_array_equal(pfnav.plan(s).path, pfnav.plan(again).path)


def test_replace_checks_again_and_the_engines_agree_on_what_is_allowed():
    s = pfnav.load_scenario("paper-2")
    body = s.replace(distance="body")
    a, b = pfnav.plan(body, engine="kernel"), pfnav.plan(body, engine="reference")
    assert a.outcome is b.outcome and a.steps == b.steps
    with pytest.raises(pfnav.ScenarioError, match="params.delta"):
        s.replace(params=Params(delta=0.0))


def test_the_generators_refuse_what_they_cannot_place_with_a_scenario_error():
    with pytest.raises(pfnav.ScenarioError, match="could not place 400 robots") as info:
        random_soccer(0, robots=400)
    assert info.value.key == "robots"
    with pytest.raises(pfnav.ScenarioError, match="did you mean 'u'"):
        trap_scenes("uu", 1)


def test_a_file_that_is_not_utf8_is_one_line_and_exit_2(tmp_path):
    f = tmp_path / "utf16.yaml"
    f.write_bytes("start: [0.2, 0.2, 0]\ngoal: [1, 1]\n".encode("utf-16"))
    with pytest.raises(pfnav.ScenarioError, match="not UTF-8 text"):
        pfnav.load_scenario(f)
    r = CliRunner().invoke(app, ["plan", str(f)])
    assert r.exit_code == 2 and "Traceback" not in r.output


MOVING = {"start": [0.15, 0.65, 0], "goal": [1.0, 0.4], "goal_velocity": [0.1, 0.5],
          "goal_deceleration": 0.3,
          "obstacles": [{"center": [0.6, 1.15], "velocity": [0.0, -0.8]}, [1.3, 1.1]],
          "robot": {"wheel_track": 0.08, "max_speed": 1.0, "max_accel": 5.0},
          "sim": {"rate_hz": 40, "time_limit_s": 5, "noise_m": 0.001, "delay_ticks": 1}}


def test_the_motion_keys_are_read_and_round_trip():
    s = pfnav.load_scenario(MOVING)
    assert s.obstacle_velocities == ((0.0, -0.8), (0.0, 0.0))
    assert s.goal_velocity == (0.1, 0.5) and s.goal_deceleration == 0.3
    assert (s.wheel_track, s.max_speed, s.max_accel) == (0.08, 1.0, 5.0)
    assert (s.sim.rate_hz, s.sim.time_limit_s, s.sim.noise_m, s.sim.delay_ticks) == (
        40.0, 5.0, 0.001, 1)
    again = pfnav.load_scenario(s.to_mapping())
    assert again == s.replace(source="<mapping>")
    still = pfnav.load_scenario({"start": [0.2, 0.2, 0], "goal": [1, 1]})
    assert still.obstacle_velocities == () and still.goal_velocity is None


@pytest.mark.parametrize("change,key", [
    ({"goal_velocity": [math.nan, 0]}, "goal_velocity.0"),
    ({"goal_velocity": [1e3, 0]}, "goal_velocity.0"),
    ({"goal_velocity": [1]}, "goal_velocity"),
    ({"goal_deceleration": -1}, "goal_deceleration"),
    ({"obstacles": [{"center": [0.6, 1.15], "velocity": [0, "x"]}]}, "obstacles.0.velocity.1"),
    ({"obstacles": [{"center": [0.6, 1.15], "velocity": [0, math.inf]}]},
     "obstacles.0.velocity.1"),
    ({"obstacles": [{"center": [0.6, 1.15], "velocity": [1, 2, 3]}]}, "obstacles.0.velocity"),
    ({"sim": {"rate_hz": -60}}, "sim.rate_hz"), ({"sim": {"rate_hz": 0}}, "sim.rate_hz"),
    ({"sim": {"time_limit_s": 0}}, "sim.time_limit_s"), ({"sim": {"noise_m": -0.1}}, "sim.noise_m"),
    ({"sim": {"delay_ticks": 1.5}}, "sim.delay_ticks"), ({"sim": {"delay_ticks": -1}},
                                                         "sim.delay_ticks"),
    ({"sim": {"rate": 60}}, "sim.rate"), ({"robot": {"max_speed": 0}}, "robot.max_speed"),
    ({"robot": {"wheel_track": math.nan}}, "robot.wheel_track"),
    ({"robot": {"max_accel": -1}}, "robot.max_accel"),
])
def test_bad_motion_values_are_one_line_naming_the_key(change, key):
    with pytest.raises(pfnav.ScenarioError) as info:
        pfnav.load_scenario({**MOVING, **change})
    assert info.value.key == key and "\n" not in str(info.value)


ROUTED = {"start": [0.2, 0.65, 0], "goal": [1.3, 0.65],
          "obstacles": [{"center": [0.7, 0.9], "waypoints": [[0.7, 0.4], [0.9, 0.4]],
                         "speed": 0.6}, [1.2, 1.1]]}


def test_routes_are_read_and_round_trip():
    s = pfnav.load_scenario(ROUTED)
    assert s.obstacle_routes == ((((0.7, 0.4), (0.9, 0.4)), 0.6), ((), 0.0))
    assert pfnav.load_scenario(s.to_mapping()) == s.replace(source="<mapping>")


@pytest.mark.parametrize("obstacle,key,words", [
    ({"center": [0.7, 0.9], "waypoints": [[0.7, 0.4]]}, "obstacles.0.speed",
     "waypoints and a speed"),
    ({"center": [0.7, 0.9], "speed": 0.5}, "obstacles.0.waypoints", "waypoints and a speed"),
    ({"center": [0.7, 0.9], "waypoints": [[0.7, 0.4]], "speed": 0}, "obstacles.0.speed",
     "above 0"),
    ({"center": [0.7, 0.9], "waypoints": [[0.7, math.nan]], "speed": 1},
     "obstacles.0.waypoints.0.1", "finite"),
    ({"center": [0.7, 0.9], "waypoints": [[0.7, 0.4]], "speed": 1, "velocity": [1, 0]},
     "obstacles.0", "not both"),
    ({"center": [0.7, 0.9], "waypoints": [[0.7, 0.4]] * 1001, "speed": 1},
     "obstacles.0.waypoints", "at most 1000"),
    ({"center": [0.7, 0.9], "waypoints": [[0.7, 0.4, 1]], "speed": 1},
     "obstacles.0.waypoints.0", "at most 2 items"),
])
def test_bad_routes_are_one_line_naming_the_key(obstacle, key, words):
    with pytest.raises(pfnav.ScenarioError) as info:
        pfnav.load_scenario({**ROUTED, "obstacles": [obstacle]})
    assert info.value.key == key and words in info.value.message
