"""The speed benchmark's plain C loop: the kernel's descent, step for step, or a note
where no compiler can build it."""

import numpy as np
import pytest
from rich.console import Console

import pfnav
from pfnav.bench import creference, speed

needs_cc = pytest.mark.skipif(creference.compiler() is None, reason="no C compiler")


@pytest.fixture(scope="module")
def c_loop():
    reference, how = creference.build()
    assert reference is not None, how
    return reference


@needs_cc
@pytest.mark.parametrize("name", ["paper-1", "paper-2", "paper-3"])
def test_the_c_loop_takes_the_kernels_steps_to_its_end_point(c_loop, name):
    scenario = pfnav.load_scenario(name)
    kernel = pfnav.plan(scenario, engine="kernel")
    run = c_loop.run(scenario, repeats=3)
    assert (run.steps, run.outcome) == (kernel.steps, kernel.outcome.value)
    assert run.final == tuple(kernel.path[-1, :2])  # the same arithmetic: the same bits
    assert run.length == pytest.approx(kernel.length, abs=1e-12)
    assert len(run.times) == 3 and (run.times > 0).all()
    with_heading = c_loop.run(scenario, heading=True)
    assert with_heading.steps == kernel.steps and with_heading.final == run.final
    assert np.abs(with_heading.theta - kernel.path[:, 2]).max() <= speed.C_THETA_TOLERANCE


@needs_cc
def test_the_c_loop_stops_at_the_step_limit_as_the_kernel_does(c_loop):
    scenario = pfnav.load_scenario("paper-1").replace(max_steps=300)
    kernel = pfnav.plan(scenario)
    run = c_loop.run(scenario)
    assert run.outcome == kernel.outcome.value == "step_limit"
    assert run.steps == kernel.steps == 300
    assert np.array_equal(run.final, kernel.path[-1, :2])


@needs_cc
def test_the_bench_prints_the_c_column_on_a_tiny_count():
    data = speed.against_c(names=("paper-1",), rounds=1, calls=3)
    row = data["rows"][0]
    assert data["compiler"] and row["c_agrees"] and row["c_steps"] == row["steps"] == 2115
    assert row["c_s"] > 0 and row["plan_vs_c"] > 0 and row["by_name_vs_scenario"] > 0
    assert row["c_heading_s"] > 0 and row["c_theta_gap_rad"] <= speed.C_THETA_TOLERANCE
    console = Console(width=200, record=True)
    speed._render_c(data, console)
    text = console.export_text()
    assert "C loop" in text and "2,115" in text and "plan ÷ C" in text


def test_without_a_compiler_the_c_column_is_skipped_with_a_note(monkeypatch):
    monkeypatch.setattr(creference.shutil, "which", lambda name: None)
    assert creference.build() == (None, "no C compiler (cc or gcc) on the PATH")
    data = speed.against_c(names=("paper-3",), rounds=1, calls=2)
    assert data["compiler"] is None and "c_s" not in data["rows"][0]
    console = Console(width=200, record=True)
    speed._render_c(data, console)
    text = console.export_text()
    assert "C column skipped: no C compiler" in text and "plan ÷ C" not in text


@needs_cc
def test_a_compiler_that_fails_is_one_line_and_no_column(monkeypatch):
    monkeypatch.setattr(creference, "C_SOURCE", "this is not C\n")
    reference, how = creference.build()
    assert reference is None and "failed" in how and "\n" not in how


def test_the_c_loop_runs_only_what_it_covers():
    scenario = pfnav.load_scenario("paper-1")
    assert creference.covers(scenario)
    assert not creference.covers(scenario.replace(distance="body"))
    assert not creference.covers(scenario.replace(barrier="goal-near-1"))
