"""tools/render_benchmarks.py: the committed benchmark pages and the README's headline block
are what the stored records render now; the tables are the benchmark's own render's cells
(the terminal's, a missing value as "–"); the edges (no rows, one row, NaN and None, all and
none of the scenes reached) render; a stale page or block is named and exits 1; a bad record
is one line, exit 2."""

import importlib
import io
import json
import math
import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[2]
TOOLS = ROOT / "tools"


def _tool(name="render_benchmarks"):
    if str(TOOLS) not in sys.path:
        sys.path.insert(0, str(TOOLS))
    return importlib.import_module(name)


def _method(name, reached, scenes, *, length=1.05, clearance=0.03):
    """A quality summary's row for a method that reached ``reached`` of ``scenes``."""
    from pfnav.bench.metrics import wilson

    low, high = wilson(reached, scenes)
    none = reached == 0
    return {"name": name, "description": name, "scenes": scenes, "reached": reached,
            "success_rate": reached / scenes if scenes else math.nan,
            "wilson_low": low, "wilson_high": high,
            "outcomes": {"reached": reached, "local_minimum": scenes - reached,
                         "collision": 0, "step_limit": 0, "no_path": 0},
            "unsolvable_reached": 0,
            "length_ratio_mean": None if none else length,
            "length_ratio_p95": math.nan if none else length + 0.1,
            "min_clearance_m": None if none else clearance,
            "median_clearance_m": None if none else clearance,
            "smoothness_rad_per_m": None if none else 3.0,
            "time_median_s": 0.0001, "time_p95_s": 0.0002}


def _quality(methods, scenes=10):
    return {"benchmark": "quality", "n": scenes, "seed": 0, "family": "soccer",
            "scenes": scenes, "solvable": scenes, "unsolvable": 0, "robot_model": "disc",
            "methods": methods}


def _record(bench, data, command=None):
    return {"format": _tool().FORMAT, "bench": bench, "version": "0.1.0",
            "date": "2026-01-01T00:00:00Z", "command": command or f"pfnav bench {bench}",
            "machine": {"cores": 2, "cpu": "test", "python": "3.11",
                        "load_start": [0.5, 0.4, 0.3], "load_end": [0.6, 0.5, 0.4]},
            "wall_s": 1.0, "data": data}


def _nan(value):
    """A record's nulls as the NaN the command had in memory before its JSON said null."""
    if value is None:
        return math.nan
    if isinstance(value, dict):
        return {k: _nan(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_nan(v) for v in value]
    return value


def _terminal_rows(bench, data):
    """The rows of the tables the benchmark's render prints on a terminal, as cells; a
    cell without a number ("-", "nan s", "-°") as the page shows it, "–"."""
    from rich.console import Console

    console = Console(file=io.StringIO(), width=400, color_system=None, record=True)
    importlib.import_module(f"pfnav.bench.{bench}").render(_nan(data), console)
    rows = []
    for text in console.export_text().splitlines():
        text = text.replace("┃", "│")  # the header row's rule is heavy
        if "│" in text:
            cells = [c.strip() for c in text.strip().strip("│").split("│")]
            rows.append([_tool().DASH if re.fullmatch(r"(?:-|nan|[\s%°,\[\]]|µs|mm|s)+", c)
                         else c for c in cells])
    return rows


def test_the_committed_pages_and_readme_block_are_current():
    """`--check` on the repository: every page, the index and the README's block are what
    the records in docs/benchmarks/data/ render now (python tools/render_benchmarks.py
    writes them)."""
    records = sorted((ROOT / "docs" / "benchmarks" / "data").glob("*.json"))
    assert {p.stem for p in records} == set(_tool().BENCHES), "a bench without a record"
    assert _tool().main(["--check"]) == 0


def test_every_table_row_is_a_row_the_terminal_printed():
    """The pages' tables are the benchmark's own render: each Markdown row's cells are a
    row the terminal shows for the same record, in the same order."""
    tool = _tool()
    for path in sorted(tool.DATA.glob("*.json")):
        rec = tool.read_record(path)
        terminal = _terminal_rows(rec["bench"], rec["data"])
        tables = tool.render_blocks(rec["bench"], rec["data"]).tables()
        for table in tables:
            assert table.headers in terminal, (path.name, table.headers)
            for row in table.rows:
                assert row in terminal, (path.name, row)


def test_quality_edges_all_none_one_and_nan():
    """All reached, none reached (no length, no clearance: "–"), no solvable scene (NaN
    success: "–") and a single method: rows as the terminal prints them, the missing as
    "–", never "nan" or "None"."""
    tool = _tool()
    data = _quality([_method("paper", 10, 10), _method("navfn", 0, 10),
                     _method("subgoals", 0, 0)])
    table, = tool.render_blocks("quality", data).tables()
    rows = {r[0]: r for r in table.rows}
    assert rows["paper"][1] == "100.0% [72.2, 100.0]"
    assert rows["paper"][2] == "10/0/0/0/0"
    assert rows["navfn"][1].startswith("0.0% [0.0, ")
    assert rows["navfn"][3:7] == ["–"] * 4
    assert rows["subgoals"][1] == "–"
    text = tool.page(_record("quality", data), tool.render_blocks("quality", data))
    assert "nan" not in text.lower().replace("navfn", "") and "None" not in text
    for row in table.rows:
        assert row in _terminal_rows("quality", data)
    one, = tool.render_blocks("quality", _quality([_method("paper", 3, 4)])).tables()
    assert len(one.rows) == 1 and one.headers[0] == "method"


def test_an_empty_result_list_renders_its_headers():
    """No methods, no episodes' rows, no restart kinds: a table of its headers alone."""
    tool = _tool()
    table, = tool.render_blocks("quality", _quality([], scenes=0)).tables()
    assert table.rows == [] and "| method |" in table.markdown()
    table, = tool.render_blocks("envs", {"episodes": 1, "seed": 0, "rows": []}).tables()
    assert table.rows == [] and table.headers[0] == "environment"
    table, = tool.render_blocks("restarts", {"n": 0, "seed": 0, "seconds": 10.0, "a": "x",
                                             "b": "y", "noise_m": 0.0, "delay_ticks": 0,
                                             "kinds": []}).tables()
    assert table.rows == []


def test_none_and_nan_are_a_dash_in_every_renderer_that_formats_them():
    """A null (JSON's NaN) where a number is formatted is "–" (the match's interval of one
    match, the navigator's clearance with no reached run), and the row still renders."""
    tool = _tool()
    match = {"n": 1, "seed": 0, "seconds": 60.0, "a": "pfnav", "b": "chaser",
             "noise_m": 0.0, "delay_ticks": 0, "wins": 1, "draws": 0, "losses": 0,
             "a_goals": 1, "b_goals": 0, "goal_difference_mean": 1.0,
             "goal_difference_low": None, "goal_difference_high": float("nan"),
             "a_contacts_per_min": None, "b_contacts_per_min": 2.0,
             "real_time_factor_median": 60.0, "real_time_factor_min": 60.0}
    table, = tool.render_blocks("match", match).tables()
    row, = table.rows
    assert row[4] == "+1.00 [–, –]" and row[5] == "–" and row[6] == "2.00"
    assert row[7] == row[8] == "–"  # a summary from before the fouls were counted
    md = table.markdown()
    assert "nan" not in md and "None" not in md


def test_markdown_cells_escape_the_table_syntax():
    """A '|' or '*' in a cell cannot break the table or start emphasis."""
    tool = _tool()
    block = tool.TableBlock("a | b", ["x|y"], ["right"], [["*1*"]])
    assert block.markdown().splitlines() == ["**a \\| b**", "", "| x\\|y |", "| ---: |",
                                             "| \\*1\\* |"]


def _tree(tmp_path, records, readme="# r\n\n<!-- headline:start -->\nold\n"
          "<!-- headline:end -->\n\ntail\n"):
    data, out = tmp_path / "data", tmp_path / "out"
    data.mkdir()
    out.mkdir()
    for rec in records:
        (data / f"{rec['bench']}.json").write_text(json.dumps(rec), encoding="utf-8")
    (tmp_path / "README.md").write_text(readme, encoding="utf-8")
    return ["--data", str(data), "--out", str(out), "--readme", str(tmp_path / "README.md")]


def test_write_then_check_and_a_stale_page_is_named(tmp_path, capsys):
    """Rendering writes a page per record, the index and the README block; --check is then
    0; an edited page, or a block edited by hand, makes --check 1 and names the file."""
    tool = _tool()
    args = _tree(tmp_path, [_record("quality", _quality([_method("paper", 9, 10)]),
                                    "pfnav bench quality --n 10 --seed 0")])
    assert tool.main(["--check", *args]) == 1
    assert tool.main(args) == 0
    page = (tmp_path / "out" / "quality.md").read_text(encoding="utf-8")
    assert "$ pfnav bench quality --n 10 --seed 0" in page
    assert "$ python tools/run_benchmarks.py quality --n 10 --seed 0" in page
    assert "| paper | 90.0% [59.6, 98.2] |" in page
    assert "pfnav bench quality --n 1000 --seed 0 --jobs 2" in " ".join(page.split())
    assert "load before" in page and "0.50, 0.40, 0.30" in page
    readme = (tmp_path / "README.md").read_text(encoding="utf-8")
    assert "old" not in readme and readme.endswith("<!-- headline:end -->\n\ntail\n")
    assert "[Planning quality](docs/benchmarks/quality.md)" in readme
    assert "**90.0% [59.6, 98.2]**" in readme
    index = (tmp_path / "out" / "index.md").read_text(encoding="utf-8")
    assert "[Planning quality](quality.md)" in index and "`pfnav bench speed`" in index
    capsys.readouterr()
    assert tool.main(["--check", *args]) == 0
    (tmp_path / "out" / "quality.md").write_text(page.replace("90.0%", "99.0%"))
    assert tool.main(["--check", *args]) == 1
    assert "quality.md: not what the data renders now" in capsys.readouterr().err
    tool.main(args)
    (tmp_path / "README.md").write_text(readme.replace("90.0%", "91.0%"))
    assert tool.main(["--check", *args]) == 1
    assert "README.md: not what the data renders now" in capsys.readouterr().err


def test_a_readme_without_markers_is_left_alone(tmp_path, capsys):
    """No markers: the README is not written, --check does not fail on it, and it says so."""
    tool = _tool()
    args = _tree(tmp_path, [], readme="# r\n")
    assert tool.main(args) == 0
    assert (tmp_path / "README.md").read_text() == "# r\n"
    assert "no <!-- headline:start -->" in capsys.readouterr().err
    assert tool.main(["--check", *args]) == 0


@pytest.mark.parametrize("text, says", [
    ("{", "not a readable JSON record"),
    ('{"format": "other"}', "expected a record of format"),
    ('{"format": "pfnav-bench-record/1", "bench": "quality"}', "the record lacks"),
    (json.dumps({"format": "pfnav-bench-record/1", "bench": "speed", "version": "0",
                 "date": "d", "command": "c", "machine": {}, "data": {}}),
     "does not match the file's name"),
])
def test_a_bad_record_is_one_line_exit_2(tmp_path, capsys, text, says):
    """A record that is not JSON, not of this format or incomplete: one line naming the
    file, exit 2, nothing written."""
    tool = _tool()
    args = _tree(tmp_path, [])
    (tmp_path / "data" / "quality.json").write_text(text)
    with pytest.raises(SystemExit) as exc:
        tool.main(args)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "quality.json" in err and says in err
    assert list((tmp_path / "out").iterdir()) == []


def test_a_record_its_render_cannot_draw_is_one_line(tmp_path, capsys):
    """Data without the fields its render reads: one line naming the file, exit 2."""
    tool = _tool()
    args = _tree(tmp_path, [_record("envs", {"rows": []})])
    with pytest.raises(SystemExit) as exc:
        tool.main(args)
    assert exc.value.code == 2
    assert "envs.json: pfnav.bench.envs.render cannot draw" in capsys.readouterr().err


def test_run_benchmarks_wraps_the_json_with_the_run(tmp_path):
    """tools/run_benchmarks.py: the bench's JSON under "data", with the version, the date,
    the command as typed, the cores and the load before and after; a failing bench writes
    nothing and gives its exit code."""
    import subprocess

    run = _tool("run_benchmarks")

    def fake(argv, **_):
        assert argv[3:] == ["bench", "envs", "--episodes", "2", "--json"]
        return subprocess.CompletedProcess(argv, 0, stdout='{"episodes": 2, "rows": []}\n',
                                           stderr="")

    rec, code, _ = run.record("envs", ["--episodes", "2"], run=fake)
    assert code == 0 and rec["data"] == {"episodes": 2, "rows": []}
    assert rec["command"] == "pfnav bench envs --episodes 2"
    assert rec["format"] == _tool().FORMAT and rec["bench"] == "envs"
    assert rec["machine"]["cores"] >= 1 and len(rec["machine"]["load_start"]) == 3
    assert rec["version"] and rec["date"].endswith("Z")

    def failing(argv, **_):
        return subprocess.CompletedProcess(argv, 2, stdout="", stderr="pfnav: error: x\n")

    assert run.record("envs", [], run=failing) == (None, 2, "pfnav: error: x\n")
    with pytest.raises(SystemExit) as exc:
        run.main(["--data", str(tmp_path), "nope"])
    assert exc.value.code == 2
    assert list(tmp_path.iterdir()) == []


def test_a_run_differing_in_jobs_alone_is_the_same_run():
    """The page says the README's run was the same one when only --jobs differs, and a
    smaller one otherwise."""
    tool = _tool()
    assert tool.same_run("pfnav bench motion --n 500 --seed 0",
                         "pfnav bench motion --n 500 --seed 0 --jobs 2")
    assert not tool.same_run("pfnav bench motion --n 50 --seed 0",
                             "pfnav bench motion --n 500 --seed 0 --jobs 2")


def test_every_bench_command_has_a_page():
    """Each `pfnav bench` command is a page of the renderer (a new one fails here until it
    has its words, its headline and a record)."""
    from pfnav.benchcli import bench_app

    assert set(_tool().BENCHES) == {c.name for c in bench_app.registered_commands}
    assert set(_tool("run_benchmarks").benches()) == set(_tool().BENCHES)


def test_a_missing_folder_is_one_line_exit_2(tmp_path, capsys):
    """--data or --out that is not a folder: one line naming the option, exit 2."""
    with pytest.raises(SystemExit) as exc:
        _tool().main(["--data", str(tmp_path / "none"), "--out", str(tmp_path)])
    assert exc.value.code == 2
    assert "--data:" in capsys.readouterr().err
