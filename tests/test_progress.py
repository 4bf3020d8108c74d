"""Progress of long jobs: rich's bar on standard error where it is a terminal, nothing where
it is not (issue 27, item 20); the library's callbacks count what they did."""

import io
import json
import subprocess
import sys

import numpy as np
import pytest
from rich.console import Console
from typer.testing import CliRunner

import pfnav
from pfnav import progress as progress_module
from pfnav.cli import app
from pfnav.progress import QUIET, Bar, progress


@pytest.fixture
def terminal(monkeypatch):
    """Standard error as a terminal: what the bar draws lands in the returned StringIO."""
    screen = io.StringIO()
    monkeypatch.setattr(progress_module, "_console",
                        lambda: Console(file=screen, force_terminal=True, width=100))
    return screen


def test_on_a_terminal_the_helper_draws_a_bar_of_the_units_done(terminal):
    with progress(5, "frames") as bar:
        assert isinstance(bar, Bar)
        for _ in range(5):
            bar.advance()
        bar.more(3)
        bar.advance(3)
        assert bar._bar.tasks[0].completed == 8 and bar._bar.tasks[0].total == 8
    shown = terminal.getvalue()
    assert "frames" in shown and "━" in shown and "8/8" in shown


def test_where_stderr_is_not_a_terminal_the_helper_does_nothing(monkeypatch, capsys):
    monkeypatch.setattr(sys, "stderr", io.StringIO())
    with progress(5, "frames") as bar:
        assert bar is QUIET
        bar.advance()
        bar.more(2)
    assert sys.stderr.getvalue() == ""
    assert capsys.readouterr().out == ""


def test_the_helper_imports_rich_only_for_a_terminal():
    code = ("import sys\nfrom pfnav.progress import progress\n"
            "with progress(3, 'x') as bar:\n    bar.advance(3)\n"
            "print('rich' in ' '.join(sys.modules))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120, check=True)
    assert done.stdout.strip() == "False" and done.stderr == ""


def test_animate_calls_back_once_a_frame(tmp_path):
    from pfnav.viz.animate import animate, frame_count

    s = pfnav.load_scenario("paper-3")
    r = pfnav.plan(s)
    seen: list[int] = []
    movie = animate(s, r, tmp_path / "a.gif", seconds=2, fps=3, progress=seen.append)
    assert movie.frames == 6 and seen == [1] * 6
    assert frame_count(r, tmp_path / "a.gif", seconds=2, fps=3) == 6


def test_a_run_and_a_match_gif_call_back_once_a_frame(tmp_path):
    from pfnav.soccer.record import Recording
    from pfnav.viz.match import animate_match, match_frames
    from pfnav.viz.run import animate_run, run_frames

    s = pfnav.load_scenario({"start": [0.2, 0.65, 0], "goal": [0.6, 0.65]})
    run = pfnav.simulate(s, seconds=0.4)
    seen: list[int] = []
    animate_run(s, run, tmp_path / "run.gif", progress=seen.append)
    assert len(seen) == len(run_frames(run)) > 2
    n = 90
    poses = np.tile(np.array([[0.3 + 0.15 * k, 0.65, 0.0] for k in range(6)]), (n, 1, 1))
    rec = Recording({"blue": "a", "yellow": "b"}, np.arange(1, n + 1) / 60.0, poses,
                    np.full((n, 2), 0.75), np.zeros((n, 6, 2)), np.zeros((n, 2)), {})
    seen.clear()
    animate_match(rec, tmp_path / "m.gif", progress=seen.append)
    assert len(seen) == len(match_frames(rec)) == 15


def test_animate_shows_a_bar_on_a_terminal_and_nothing_more_elsewhere(tmp_path, monkeypatch):
    out = tmp_path / "a.gif"
    args = ["animate", "paper-3", "--out", str(out), "--seconds", "1", "--fps", "4"]
    r = CliRunner().invoke(app, args)
    assert r.exit_code == 0, r.output
    assert r.stderr.strip().splitlines() == [f"wrote {out}: 4 frames at 4 fps, "
                                             f"{out.stat().st_size / 1e6:.2f} MB"]
    screen = io.StringIO()
    monkeypatch.setattr(progress_module, "_console",
                        lambda: Console(file=screen, force_terminal=True, width=100))
    r = CliRunner().invoke(app, args)
    assert r.exit_code == 0, r.output
    assert "frames" in screen.getvalue() and "4/4" in screen.getvalue()
    assert "━" not in r.stdout + r.stderr  # the bar is on the terminal, never in stdout


@pytest.mark.parametrize("args,count", [
    (["bench", "match", "--n", "2", "--seconds", "1", "--json"], "2/2"),
    (["bench", "restarts", "--n", "1", "--seconds", "0.5", "--json"], "8/8"),
    (["bench", "motion", "--n", "1", "--json"], "1/1"),
    (["bench", "quality", "--n", "3", "--methods", "paper", "--json"], "3/3"),
    (["tune", "--trials", "2", "--n", "2", "--json"], "tune"),
    # bars of unknown length: elapsed time only
    (["bench", "navigator", "--n", "1", "--calls", "10", "--json"], ""),
    (["bench", "envs", "--episodes", "1", "--vector-steps", "2", "--json"], ""),
    (["bench", "vss", "--seconds", "0.2", "--json"], ""),
])
def test_bench_and_tune_print_nothing_extra_off_a_terminal_and_a_bar_on_one(args, count,
                                                                            monkeypatch):
    if args[:2] == ["bench", "envs"]:
        pytest.importorskip("gymnasium")
    if args[:2] == ["bench", "vss"]:
        pytest.importorskip("google.protobuf")
    r = CliRunner().invoke(app, args)
    assert r.exit_code == 0, r.output
    assert r.stderr == ""
    json.loads(r.stdout)
    screen = io.StringIO()
    monkeypatch.setattr(progress_module, "_console",
                        lambda: Console(file=screen, force_terminal=True, width=100))
    r = CliRunner().invoke(app, args)
    assert r.exit_code == 0, r.output
    json.loads(r.stdout)  # the JSON alone on standard output
    shown = screen.getvalue()
    assert "━" in shown and "━" not in r.stdout
    assert count in shown


def test_bench_speed_counts_its_steps_and_says_nothing_off_a_terminal(monkeypatch, capsys):
    from pfnav.bench import speed

    timed = {"python_s": 2.0, "reference_s": 1.0, "kernel_s": 0.1}
    lane = {"kernel_per_step_s": 1e-6}
    monkeypatch.setattr(speed, "time_scenario", lambda *a, **k: timed)
    monkeypatch.setattr(speed, "time_lane", lambda *a, **k: lane)
    monkeypatch.setattr(speed, "_summary", lambda rows: {"rows": len(rows)})
    monkeypatch.setattr(speed, "plan_many", lambda scenes: [])
    seen: list[int] = []
    data = speed.run(n=3, batch=2, progress=seen.append)
    assert data["random"] == {"rows": 3} and seen == [1] * speed.units(3)
    speed.main(n=3, seed=0, batch=2, as_json=True)
    assert capsys.readouterr().err == ""
