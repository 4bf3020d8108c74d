"""What the command line writes: the same text however a long path is streamed."""

import io
import json

import pytest

import pfnav
from pfnav import report


@pytest.mark.parametrize("chunk", [1, 7, 10_000])
@pytest.mark.parametrize("name", ["paper-1", "paper-3"])
def test_the_streamed_json_is_json_dumps_of_the_result(name, chunk, monkeypatch):
    monkeypatch.setattr(report, "JSON_CHUNK", chunk)
    r = pfnav.plan(name)
    out = io.StringIO()
    report.write_plan_json(r, out)
    assert out.getvalue() == json.dumps(r.to_dict()) + "\n"


def test_a_plan_of_one_pose_streams_too():
    r = pfnav.plan({"start": [0.5, 0.5, 0], "goal": [0.5, 0.5]})
    assert r.steps == 0
    out = io.StringIO()
    report.write_plan_json(r, out)
    assert json.loads(out.getvalue())["path"] == [[0.5, 0.5, 0.0]]


def test_csv_rows_are_produced_one_at_a_time(tmp_path):
    r = pfnav.plan("paper-3")
    rows = report.path_rows(r)
    assert iter(rows) is rows  # a generator: a long path is never held as text
    report.write_csv(tmp_path / "p.csv", report.PATH_COLUMNS, rows)
    lines = (tmp_path / "p.csv").read_text().splitlines()
    assert lines[0] == "step,x_m,y_m,theta_deg" and len(lines) == r.steps + 2
