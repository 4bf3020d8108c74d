"""The speed benchmark runs and reports every measurement (its numbers are its own
business: they are checked by reading its table, not by timed tests)."""

import json

import pytest
from typer.testing import CliRunner

from pfnav.cli import app

runner = CliRunner()


@pytest.mark.slow
def test_bench_speed_json_has_the_expected_keys():
    r = runner.invoke(app, ["bench", "speed", "--n", "3", "--batch", "50", "--json"])
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    assert set(data) >= {"machine", "paper", "random", "batch", "obstacles", "ratios",
                         "targets"}
    assert [row["scenario"] for row in data["paper"]] == ["paper-1", "paper-2", "paper-3"]
    for row in data["paper"]:
        assert row["steps"] == row["python_steps"] > 0
        for key in ("python_s", "reference_s", "kernel_s", "kernel_loop_s"):
            assert row[key] > 0
    assert data["random"]["scenarios"] == 3 and data["batch"]["scenarios"] == 50
    assert [r["obstacles"] for r in data["obstacles"]] == [10, 10_000]
    assert all(r["outcome"] == "step_limit" and r["steps"] == 2000 for r in data["obstacles"])
    assert set(data["ratios"]) == {"paper1_speedup_vs_python", "paper1_speedup_vs_reference",
                                   "obstacles_10000_vs_10_per_step", "paper1_vs_c",
                                   "paper1_by_name_vs_scenario"}
    assert [r["scenario"] for r in data["versus_c"]["rows"]] == ["paper-1", "paper-2",
                                                                 "paper-3"]
    for row in data["versus_c"]["rows"]:
        assert row.get("c_agrees", True) and row["by_name_vs_scenario"] > 0
