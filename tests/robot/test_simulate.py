"""The closed loop's limits and record (``pfnav simulate``), and its drawings."""

import json
import os
import tracemalloc
import warnings

import numpy as np
import pytest
from typer.testing import CliRunner

import pfnav
from pfnav.cli import app
from pfnav.errors import PfnavError
from pfnav.robot import simulate
from pfnav.scenarios import limits

runner = CliRunner()
FAR = {"start": [0.1, 0.1, 0], "goal": [999, 999], "field": {"size": [1000, 1000]}}


def write(tmp_path, data, name="s.json"):
    path = tmp_path / name
    path.write_text(json.dumps(data))
    return str(path)


def test_a_run_of_too_many_robot_ticks_is_refused_in_one_line_naming_the_keys(tmp_path):
    # The fuzz report's file: 36 M ticks, each key inside its own limit.
    path = write(tmp_path, {**FAR, "sim": {"rate_hz": 10000, "time_limit_s": 3600}})
    r = runner.invoke(app, ["simulate", path])
    assert r.exit_code == 2 and r.stdout == "" and r.stderr.count("\n") == 1
    assert "sim.rate_hz × sim.time_limit_s × (1 + obstacles)" in r.stderr
    assert "36,000,000 robot-ticks; a run may have at most 2,000,000" in r.stderr
    # Options that set the rate and time are named in their place.
    r = runner.invoke(app, ["simulate", "paper-1", "--rate", "10000", "--seconds", "3600"])
    assert r.exit_code == 2 and "--rate × --seconds × (1 + obstacles)" in r.stderr


def test_100000_still_obstacles_are_refused_at_the_default_time_limit(tmp_path):
    path = write(tmp_path, {"start": [0.2, 0.2, 0], "goal": [1.2, 1.0],
                            "obstacles": [[0.5, 0.6]] * 100_000})
    r = runner.invoke(app, ["simulate", path])
    assert r.exit_code == 2 and r.stderr.count("\n") == 1
    assert "1,200 ticks × 100,001 robots (ours and 100,000 obstacles)" in r.stderr


def test_the_run_size_limit_counts_ticks_times_robots():
    limits.check_run_size(2_000_000, 0, "a", "b", None)
    limits.check_run_size(200_000, 9, "a", "b", None)  # exactly at the limit
    with pytest.raises(PfnavError, match="2,000,010 robot-ticks") as info:
        limits.check_run_size(200_001, 9, "a", "b", "x.json")
    assert info.value.key == "a × b × (1 + obstacles)" and info.value.source == "x.json"
    s = pfnav.load_scenario("paper-1")  # 5 robots: an hour at 60 Hz is allowed
    with pytest.raises(PfnavError, match="1,296,006"):
        limits.check_run_size(216_001 * 6, 5, "a", "b", None)
    assert len(s.obstacles) == 5 and 216_000 * 6 <= limits.MAX_SIM_ROBOT_TICKS


@pytest.mark.parametrize("args,data", [
    (["--rate", "1e-300"], {}), (["--rate", "0.5"], {}),
    ([], {"sim": {"rate_hz": 1e-300}}), ([], {"sim": {"rate_hz": 0.99}}),
])
def test_a_rate_under_one_frame_a_second_is_refused(tmp_path, args, data):
    path = write(tmp_path, {"start": [0.2, 0.2, 0], "goal": [1.2, 1.0], **data})
    r = runner.invoke(app, ["simulate", path, *args])
    assert r.exit_code == 2 and r.stdout == "" and r.stderr.count("\n") == 1
    key = "--rate" if args else "sim.rate_hz"
    assert f"{key}: input should be greater than or equal to 1 (got" in r.stderr
    assert len(r.stderr) < 200  # never a 300-digit number of seconds


def test_a_run_at_one_frame_a_second_is_allowed():
    run = simulate(pfnav.load_scenario("paper-1"), rate_hz=1.0, seconds=3.0)
    assert run.rate_hz == 1.0 and run.ticks <= 3


def test_still_obstacles_cost_no_memory_a_tick_and_the_rest_a_few_dozen_bytes(tmp_path):
    s = pfnav.load_scenario("paper-1")  # five still robots
    run = simulate(s)
    n = len(run.times)
    assert run.obstacles.shape == (n, 5, 2) and run.obstacles.strides[0] == 0
    np.testing.assert_array_equal(run.obstacles[-1], [o.center for o in s.obstacles])
    per_tick = sum(a.nbytes for a in (run.times, run.poses, run.wheels, run.balls)) / n
    assert per_tick == 64  # time, pose, wheels and ball as float64: no object a tick
    assert all(a.dtype == np.float64 for a in (run.times, run.poses, run.wheels, run.balls))
    moving = pfnav.load_scenario({"start": [0.2, 0.65, 0], "goal": [1.2, 0.65], "obstacles": [
        {"center": [0.7, 1.0], "velocity": [0.0, -0.5]}, [0.3, 1.1]]})
    run = simulate(moving)
    assert run.obstacles.strides[0] == 2 * 2 * 8 and run.obstacles.base is not None
    assert run.obstacles[0, 0, 1] == 1.0 and run.obstacles[-1, 0, 1] < 1.0


@pytest.mark.slow
def test_a_long_run_keeps_a_few_dozen_bytes_a_tick():
    s = pfnav.load_scenario({**FAR, "sim": {"rate_hz": 1000, "time_limit_s": 6}})
    simulate(s, seconds=0.05)  # the kernels compiled and warm before measuring
    peaks = []
    for seconds in (2, 6):
        tracemalloc.start()
        try:
            run = simulate(s, seconds=seconds)
            peaks.append(tracemalloc.get_traced_memory()[1])
        finally:
            tracemalloc.stop()
        assert run.ticks == 1000 * seconds
    # The memory a tick adds: 64 bytes of arrays (today's lists kept about 560).
    assert (peaks[1] - peaks[0]) / 4000 < 120, peaks


def test_the_json_is_written_a_tick_at_a_time_and_is_the_runs_dict(tmp_path):
    r = runner.invoke(app, ["simulate", "paper-1", "--json"])
    assert r.exit_code == 0, r.output
    run = simulate(pfnav.load_scenario("paper-1"))
    assert r.stdout == json.dumps(run.to_dict()) + "\n"
    assert len(json.loads(r.stdout)["per_tick"]) == run.ticks + 1


def test_the_same_run_as_before_tick_for_tick():
    s = pfnav.load_scenario({"start": [0.2, 0.65, 0], "goal": [1.2, 0.65],
                             "goal_velocity": [0.0, 0.1], "seed": 3,
                             "sim": {"noise_m": 0.002, "delay_ticks": 2},
                             "obstacles": [{"center": [0.7, 1.0], "velocity": [0.0, -0.5]}]})
    a, b = simulate(s), simulate(s)
    for key in ("times", "poses", "wheels", "obstacles", "balls"):
        np.testing.assert_array_equal(getattr(a, key), getattr(b, key))
    np.testing.assert_array_equal(a.times, np.arange(len(a.times)) * (1.0 / 60.0))  # k dt
    np.testing.assert_array_equal(a.wheels[-1], a.wheels[-2])  # the last command, held


# The drawings (item 22).


def _moving():
    return pfnav.load_scenario({"start": [0.2, 0.65, 0], "goal": [1.2, 0.65],
                                "goal_velocity": [0.0, 0.2], "obstacles": [
                                    {"center": [0.7, 1.0], "velocity": [0.0, -0.5]},
                                    {"center": [0.5, 0.3], "shape": "disc", "size": 0.05}]})


def test_the_plot_of_a_run_has_a_legend_of_what_it_draws():
    from pfnav.viz.run import draw_run

    s = _moving()
    drawn = draw_run(s, simulate(s))
    labels = [t.get_text() for t in drawn["axes"].get_legend().get_texts()]
    assert labels == ["other robots at the start", "ball at the start", "robot's track",
                      "other robots' tracks", "ball's track", "robot at the end",
                      "other robots at the end", "ball at the end"]
    still = pfnav.load_scenario("paper-1")
    drawn = draw_run(still, simulate(still))
    labels = [t.get_text() for t in drawn["axes"].get_legend().get_texts()]
    assert labels == ["other robots", "ball", "robot's track", "robot at the end"]
    assert drawn["obstacles_end"] == [] and drawn["ball_end"] is None  # drawn once


def test_the_gif_draws_each_robot_once_where_it_is_and_the_outcome_only_at_the_end():
    from matplotlib.patches import Circle

    from pfnav.viz.plots import BALL_RADIUS, new_axes
    from pfnav.viz.run import run_movie

    s = _moving()
    run = simulate(s)
    ax = new_axes(5.5, dpi=40)
    frames, update = run_movie(s, run, ax)
    patches = len(ax.patches)
    assert patches == 1 + 2 + 1 + 1  # the field, two other robots, the ball, the robot
    assert [t.get_text() for t in ax.get_legend().get_texts()] == [
        "other robots", "ball", "robot", "robot's track"]
    for k in range(len(frames)):
        update(k)
        i = frames[k]
        assert len(ax.patches) == patches
        balls = [p for p in ax.patches if isinstance(p, Circle) and p.radius == BALL_RADIUS]
        assert len(balls) == 1 and balls[0].center == pytest.approx(run.balls[i])
        square = ax.patches[1].get_xy()[:4].mean(axis=0)  # the moving robot, not its start
        assert square == pytest.approx(run.obstacles[i, 0], abs=1e-9)
        assert ax.patches[2].center == pytest.approx(run.obstacles[i, 1])
        title = ax.get_title()
        if k < len(frames) - 1:
            assert "reached" not in title and f"t = {run.times[i]:.2f} s" in title
        else:
            assert title == f"{run.scenario}: reached after {run.time:.2f} s"


@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="needs Linux's /proc")
def test_a_gif_that_cannot_be_written_is_one_line_and_no_warning():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        r = runner.invoke(app, ["simulate", "paper-1", "--gif", "/proc/a.gif"])
    assert r.exit_code == 2
    assert r.stderr == "pfnav: error: /proc/a.gif: --gif: cannot write: No such file or " \
                       "directory\n"
    assert [str(w.message) for w in caught] == []
