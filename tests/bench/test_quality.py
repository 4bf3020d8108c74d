"""The quality benchmark: its statistics, its determinism and its command."""

import csv
import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

from pfnav.bench.metrics import heading_change, smoothness, wilson
from pfnav.bench.quality import COLUMNS, run_quality, summarise
from pfnav.bench.quality import cells as quality_cells
from pfnav.cli import app

runner = CliRunner()
FAST = ["paper", "subgoals"]


def test_wilson_interval_known_values():
    # Hand-computed: k = 5 of n = 10 → 0.5 ± 0.2634; k = 0 of 10 → [0, 0.2775].
    low, high = wilson(5, 10)
    assert low == pytest.approx(0.2366, abs=1e-4) and high == pytest.approx(0.7634, abs=1e-4)
    low, high = wilson(0, 10)
    assert low == 0.0 and high == pytest.approx(0.2775, abs=1e-4)
    low, high = wilson(10, 10)
    assert high == 1.0 and low == pytest.approx(0.7225, abs=1e-4)
    assert all(math.isnan(v) for v in wilson(0, 0))


@pytest.mark.parametrize("n", [1, 2, 3, 7, 10, 99, 1000, 6000])
@pytest.mark.parametrize("at", ["none", "all", "one", "all but one"])
def test_wilson_bounds_hold_the_rate_at_the_extremes(n, at):
    # At 100 % the upper bound used to come out ~1e-14 below the rate: a negative error bar.
    k = {"none": 0, "all": n, "one": min(1, n), "all but one": max(n - 1, 0)}[at]
    low, high = wilson(k, n)
    assert 0.0 <= low <= k / n <= high <= 1.0
    assert (low == 0.0) == (k == 0)
    if k == n:
        assert high == 1.0


def test_smoothness_is_heading_change_per_metre():
    t = np.linspace(0, 1, 11)
    straight = np.column_stack([t, 0 * t, np.zeros_like(t)])
    assert smoothness(straight) == 0.0
    r = 0.2
    a = np.linspace(0, math.pi / 2, 2001)
    arc = np.column_stack([r * np.cos(a), r * np.sin(a), a + math.pi / 2])
    assert smoothness(arc) == pytest.approx(1 / r, rel=1e-3)
    # The turn onto the path from the start's heading is not the path's.
    turned = straight.copy()
    turned[0, 2] = 2.0
    assert smoothness(turned) == 0.0
    # A turn across ±π counts as the small turn it is.
    wrapped = np.array([[0, 0, math.pi - 0.1], [1, 0, -math.pi + 0.1]])
    assert heading_change(wrapped) == pytest.approx(0.2)


@pytest.fixture(scope="module")
def rows():
    return run_quality(3, 5, FAST)


@pytest.mark.slow
def test_same_seed_same_rows(rows):
    again = run_quality(3, 5, FAST)
    strip = lambda rs: [{k: v for k, v in r.items() if k != "time_s"} for r in rs]  # noqa: E731
    assert strip(rows) == strip(again)
    other = run_quality(3, 6, FAST)
    assert strip(rows) != strip(other)


@pytest.mark.slow
def test_worker_processes_give_the_same_rows(rows):
    strip = lambda rs: [{k: v for k, v in r.items() if k != "time_s"} for r in rs]  # noqa: E731
    assert strip(run_quality(3, 5, FAST, jobs=2)) == strip(rows)


@pytest.mark.slow
def test_rows_and_summary_are_consistent(rows):
    assert len(rows) == 3 * len(FAST) and set(rows[0]) == set(COLUMNS)
    summary = summarise(rows, FAST, n=3, seed=5)
    for m in summary["methods"]:
        mine = [r for r in rows if r["method"] == m["name"] and r["solvable"]]
        assert m["scenes"] == len(mine)
        assert m["reached"] == sum(r["reached"] for r in mine)
        assert sum(m["outcomes"].values()) == len(mine)
        assert m["wilson_low"] <= m["success_rate"] <= m["wilson_high"]
        for r in mine:
            if r["reached"]:
                assert r["length_ratio"] == pytest.approx(r["length_m"] / r["shortest_m"])
                # No method beats the disc's shortest path by more than the bracket's slack
                # plus what the square can gain over its enclosing disc.
                assert r["length_ratio"] > 0.9


def test_cli_json_csv_plot(tmp_path):
    out, png = tmp_path / "runs.csv", tmp_path / "q.png"
    r = runner.invoke(app, ["bench", "quality", "--n", "2", "--seed", "1", "--methods",
                            "paper,subgoals", "--json", "--csv", str(out), "--plot", str(png)])
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)  # only JSON on standard output
    assert [m["name"] for m in data["methods"]] == ["paper", "subgoals"]
    assert all(0.0 <= m["success_rate"] <= 1.0 for m in data["methods"])
    runs = list(csv.DictReader(out.open()))
    assert len(runs) == 4 and set(runs[0]) == set(COLUMNS)
    assert png.stat().st_size > 1000


def test_trap_families_run_through_the_same_bench():
    rows = run_quality(1, 0, ["subgoals"], family="gap-wall")
    assert rows[0]["scene"].startswith("gap-wall") and rows[0]["method"] == "subgoals"


def test_cli_table_names_every_method():
    r = runner.invoke(app, ["bench", "quality", "--n", "1", "--methods", "paper,subgoals"])
    assert r.exit_code == 0, r.output
    assert "paper" in r.stdout and "subgoals" in r.stdout and "Wilson" in r.stdout


@pytest.mark.parametrize("args,needle", [
    (["--methods", "paper,nope"], "nope"),
    (["--methods", ","], "no method"),
    (["--csv", "/nonexistent-folder/x.csv"], "does not exist"),
    (["--plot", "x.txt"], "allowed: .png"),
    (["--scenes", "maze"], "allowed: soccer"),
])
def test_cli_bad_input_is_one_line_and_exit_2(args, needle):
    r = runner.invoke(app, ["bench", "quality", "--n", "1", *args])
    assert r.exit_code == 2
    assert needle in r.stderr and "Traceback" not in r.output
    assert len(r.stderr.strip().splitlines()) == 1


def _row(index, method, solvable, reached, ratio=None):
    return {"scene": f"s{index}", "index": index, "method": method, "solvable": solvable,
            "outcome": "reached" if reached else "local_minimum", "reached": reached,
            "shortest_m": 1.0 if solvable else None, "length_m": 1.0, "length_ratio": ratio,
            "min_clearance_m": 0.05, "smoothness_rad_per_m": 0.1, "steps": 10,
            "time_s": 0.001}


EDGES = {
    "all reach": [_row(i, m, True, True, 1.1) for i in range(3) for m in FAST],
    "none reach": [_row(i, m, True, False) for i in range(3) for m in FAST],
    "one scene": [_row(0, "paper", True, False), _row(0, "subgoals", True, True, 1.0)],
    "nothing solvable": [_row(i, m, False, False) for i in range(2) for m in FAST],
    "no rows": [],
}


@pytest.mark.parametrize("case", list(EDGES))
def test_summary_table_json_csv_and_plot_at_every_edge(case, tmp_path):
    from pfnav import report
    from pfnav.viz.quality import plot_quality

    rows = EDGES[case]
    summary = summarise(rows, FAST, n=3, seed=0)
    cells = quality_cells(summary)
    assert [c[0] for c in cells] == FAST
    json.dumps(report.finite(summary), allow_nan=False)  # no NaN may reach the JSON
    report.write_csv(tmp_path / "runs.csv", COLUMNS, report.dict_rows(rows, COLUMNS))
    assert len(list(csv.reader(open(tmp_path / "runs.csv")))) == len(rows) + 1
    plot_quality(summary, rows, tmp_path / "q.png")
    assert (tmp_path / "q.png").read_bytes()[:4] == b"\x89PNG"
    for m in summary["methods"]:
        if m["scenes"]:
            assert m["wilson_low"] <= m["success_rate"] <= m["wilson_high"]


@pytest.mark.parametrize("bench,option,name", [("quality", "--csv", "x.csv"),
                                               ("quality", "--plot", "x.png"),
                                               ("motion", "--csv", "x.csv"),
                                               ("motion", "--plot", "x.svg")])
def test_an_output_in_a_folder_that_takes_no_file_is_refused_before_the_work(
        bench, option, name, monkeypatch):
    from pfnav.bench import motion, quality

    def no_work(*args, **kwargs):
        raise AssertionError("the benchmark ran")

    monkeypatch.setattr(quality, "run_quality", no_work)
    monkeypatch.setattr(motion, "run_motion", no_work)
    r = CliRunner().invoke(app, ["bench", bench, "--n", "2", option, f"/proc/{name}"])
    assert r.exit_code == 2, r.output
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and option in lines[0] and "cannot write" in lines[0]
    assert r.stdout == ""
