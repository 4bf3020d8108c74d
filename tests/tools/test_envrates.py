"""tools/envrates.py: pfnav's environments timed in a process of their own, the table of
medians and ratios to rSoccer's VSS-v0, and bad arguments refused in one line (rSoccer is
not installed here: its row is made up in the table's test, never measured)."""

import json

from toolkit import load
from toolkit import run as run_tool


def test_a_child_times_a_pfnav_environment_on_random_actions():
    tool = load("envrates")
    out = tool.child("pfnav/Reach-v0", 0.2, 0)
    assert out["env"] == "pfnav/Reach-v0" and out["steps"] >= tool.EVERY
    assert out["wall"] > 0 and out["cpu"] > 0


def test_the_table_gives_each_pfnav_row_its_ratio_and_target():
    tool = load("envrates")
    rows = [{"env": "pfnav/Reach-v0", "wall": 5000.0, "cpu": 6000.0, "x_wall": 25.0,
             "x_cpu": 19.0},
            {"env": "pfnav/Match-v0", "wall": 1500.0, "cpu": 1800.0, "x_wall": 4.8,
             "x_cpu": 4.3},
            {"env": "VSS-v0", "wall": 200.0, "cpu": 400.0}]
    text = tool.table({"seconds": 3.0, "rounds": 5, "load": [3.0, 4.5], "cores": 2,
                       "rows": rows})
    assert "3 s a run, median of 5 interleaved rounds, load 3.0–4.5 on 2 cores" in text
    assert "| pfnav/Reach-v0 | 5,000 | 6,000 | 25.0× | 19.0× | 20× |" in text
    assert "| pfnav/Match-v0 | 1,500 | 1,800 | 4.8× | 4.3× | 8× |" in text
    alone = tool.table({"seconds": 1, "rounds": 1, "load": [1.0], "cores": 2,
                        "rows": rows[:2]})
    assert "VSS-v0" not in alone and "| pfnav/Reach-v0 | 5,000 | 6,000 |" in alone


def test_one_round_without_rsoccer_times_pfnav_alone(tmp_path):
    out = tmp_path / "rates.json"
    run = run_tool("envrates.py", "--seconds", "0.5", "--rounds", "1", "--json", str(out),
                   timeout=300)
    assert run.returncode == 0, run.stderr
    data = json.loads(out.read_text())
    assert [r["env"] for r in data["rows"]] == ["pfnav/Reach-v0", "pfnav/Match-v0"]
    assert all(r["wall"] > 0 and "x_wall" not in r for r in data["rows"])


def test_bad_arguments_are_one_line_and_exit_2(tmp_path):
    for args, said in ((["--rsoccer-python", str(tmp_path / "none")], "--rsoccer-python"),
                       (["--seconds", "0.1"], "--seconds"), (["--rounds", "x"], "--rounds")):
        run = run_tool("envrates.py", *args)
        assert run.returncode == 2, run.stderr
        lines = run.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("envrates.py: error:")
        assert said in lines[0] and "Traceback" not in run.stderr
