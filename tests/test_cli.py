import csv
import json
import os
import subprocess
import sys

import pytest
from typer.testing import CliRunner

import pfnav
from pfnav.cli import app

runner = CliRunner()


def run(*args):
    return runner.invoke(app, list(args))


def test_plan_reached_exits_0_and_prints_a_summary():
    r = run("plan", "paper-1")
    assert r.exit_code == 0, r.output
    assert "paper-1: reached after 2115 steps" in r.stdout


def test_plan_not_reached_exits_1():
    r = run("plan", "paper-3")
    assert r.exit_code == 1
    assert "local minimum" in r.stdout and "trapped at" in r.stdout


def test_json_is_one_object_and_nothing_else(tmp_path):
    out = tmp_path / "p.csv"
    r = run("plan", "paper-2", "--json", "--csv", str(out))
    assert r.exit_code == 0
    data = json.loads(r.stdout)
    for key in ("scenario", "outcome", "steps", "length_m", "min_clearance_m", "final", "path"):
        assert key in data
    assert data["scenario"] == "paper-2" and data["outcome"] == "reached"
    assert len(data["path"]) == data["steps"] + 1 and len(data["final"]) == 3
    rows = list(csv.reader(out.open()))
    assert rows[0] == ["step", "x_m", "y_m", "theta_deg"]
    assert len(rows) == data["steps"] + 2
    assert float(rows[-1][1]) == pytest.approx(data["final"][0])


def test_plot_writes_a_png(tmp_path):
    out = tmp_path / "p.png"
    r = run("plan", "paper-3", "--plot", str(out))
    assert r.exit_code == 1
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_scenarios_and_methods_list_a_line_each():
    r = run("scenarios")
    assert r.exit_code == 0
    assert [line.split()[0] for line in r.stdout.splitlines()] == ["paper-1", "paper-2", "paper-3"]
    m = run("methods")
    assert m.exit_code == 0 and m.stdout.splitlines()[0].split()[0] == "paper"


@pytest.mark.parametrize("content,expected", [
    ("start: [0.2, 0.2, 0]\ngoal: [1, 1]\nparams: {d0: -0.1}\n", "params.d0: input should be greater than 0"),
    ("start: [0.2, 0.2, 0]\ngoal: [1, 1]\nobstalces: []\n", "did you mean 'obstacles'"),
    ("start: [0.2, 0.2, 0]\ngoal: [1, 1]\nparams: {xi: .nan}\n", "params.xi: input should be a finite number"),
    ("start: [0.2, 0.2, 0]\ngoal: [1, 1]\nparams: {eta: -2}\n", "params.eta"),
    ("start: [0.2, 0.2, 0]\ngoal: [3, 1]\n", "goal: (3, 1) is outside the field"),
    ("start: [0.2, 0.2, 0]\ngoal: [1, 1]\nobstacles: [[1, 1]]\n", "goal: (1, 1) is inside obstacle 0"),
    ("start: [0.2, 0.2, 0]\ngoal: [1, 1\n", "malformed YAML"),
    ("start: [0.2, 0.2, 0]\ngoal: [1, 1]\nmax_steps: '10'\n", "max_steps: input should be a valid integer"),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path, content, expected):
    f = tmp_path / "s.yaml"
    f.write_text(content)
    r = run("plan", str(f))
    assert r.exit_code == 2
    assert r.stdout == ""
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert lines[0].startswith(f"pfnav: error: {f}: ")
    assert expected in lines[0]


def test_missing_file_and_bad_outputs_exit_2_and_write_nothing(tmp_path):
    r = run("plan", str(tmp_path / "nope.yaml"))
    assert r.exit_code == 2 and "no such file, and not a built-in scenario" in r.stderr
    r = run("plan", "paper-1", "--csv", str(tmp_path / "missing" / "p.csv"))
    assert r.exit_code == 2 and "does not exist" in r.stderr
    keep = tmp_path / "keep.csv"
    keep.write_text("precious")
    r = run("plan", "paper-1", "--csv", str(keep), "--plot", str(tmp_path / "p.jpg"))
    assert r.exit_code == 2 and "allowed: .png, .svg" in r.stderr
    assert keep.read_text() == "precious"
    r = run("plan", "paper-1", "--method", "magic")
    assert r.exit_code == 2 and "unknown method 'magic'" in r.stderr


@pytest.mark.slow
def test_the_installed_command_prints_no_traceback_and_skips_matplotlib(tmp_path):
    f = tmp_path / "s.json"
    f.write_text('{"start": [0.2, 0.2, 0], "goal": [1, 1], "params": {"delta": 0}}')
    code = ("import sys; from pfnav.cli import app; sys.argv=['pfnav', 'plan', sys.argv[1]];\n"
            "try:\n    app()\nfinally:\n    print('MPL' if 'matplotlib' in sys.modules else 'NOMPL',"
            " file=sys.stderr)")
    p = subprocess.run([sys.executable, "-c", code, str(f)], capture_output=True, text=True)
    assert p.returncode == 2
    assert "Traceback" not in p.stderr
    assert "params.delta: input should be greater than or equal to 0.000001" in p.stderr
    p = subprocess.run([sys.executable, "-c", code, "paper-1"], capture_output=True, text=True)
    assert p.returncode == 0 and "NOMPL" in p.stderr


def test_show_prints_a_scenario_that_loads_back(tmp_path):
    r = run("show", "paper-2")
    assert r.exit_code == 0
    f = tmp_path / "p2.yaml"
    f.write_text(r.stdout)
    again = run("plan", str(f), "--json")
    assert json.loads(again.stdout)["steps"] == json.loads(run("plan", "paper-2", "--json").stdout)["steps"]
    assert json.loads(run("show", "paper-1", "--json").stdout)["params"]["d0"] == 0.14
    assert run("show", "nope").exit_code == 2


def test_version():
    r = run("--version")
    assert r.exit_code == 0 and r.stdout.strip() == f"pfnav {pfnav.__version__}"


def _main(monkeypatch, capsys, *argv):
    from pfnav import cli

    monkeypatch.setattr("sys.argv", ["pfnav", *argv])
    with pytest.raises(SystemExit) as info:
        cli.main()
    return info.value.code, capsys.readouterr()


def test_an_internal_error_is_one_line_and_exit_3(monkeypatch, capsys):
    from pfnav.planners import api

    def broken(*args, **kwargs):
        raise RuntimeError("something inside broke\nand a second line")

    monkeypatch.setattr(api, "plan", broken)
    code, out = _main(monkeypatch, capsys, "plan", "paper-1")
    assert code == 3 and out.out == ""
    assert out.err.strip().splitlines() == [
        "pfnav: internal error: RuntimeError: something inside broke (run pfnav --debug "
        "plan paper-1 for the traceback)"]
    with pytest.raises(RuntimeError, match="something inside broke"):
        _main(monkeypatch, capsys, "--debug", "plan", "paper-1")


def test_running_out_of_memory_is_exit_3(monkeypatch, capsys):
    from pfnav.planners import api

    def hungry(*args, **kwargs):
        raise MemoryError

    monkeypatch.setattr(api, "plan", hungry)
    code, out = _main(monkeypatch, capsys, "plan", "paper-1")
    assert code == 3 and "out of memory" in out.err and "Traceback" not in out.err
    code, out = _main(monkeypatch, capsys, "plan", "paper-1", "--set", "goal=[0.5, 0.3]")
    assert out.err.endswith("(run pfnav --debug plan paper-1 --set 'goal=[0.5, 0.3]' for the "
                            "traceback)\n")


def test_bad_input_through_main_is_still_exit_2(monkeypatch, capsys):
    code, out = _main(monkeypatch, capsys, "plan", "paper-1", "--set", "d0=-1")
    assert code == 2 and out.err.startswith("pfnav: error: paper-1: params.d0: ")


@pytest.mark.parametrize("argv, line", [
    (("plan", "paper-1", "--bogus"),
     "pfnav: error: plan: No such option: --bogus (see pfnav plan --help)"),
    (("plan",), "pfnav: error: plan: Missing argument 'scenario'. (see pfnav plan --help)"),
    (("bench", "match", "--n", "0"),
     "pfnav: error: bench match: Invalid value for '-n' / '--count' / '--n': "),
    (("nosuch",), "pfnav: error: No such command 'nosuch'. (see pfnav --help)"),
])
def test_a_usage_error_is_one_line_and_exit_2(monkeypatch, capsys, argv, line):
    # typer's own checks (an unknown option, a missing argument, a value out of its
    # range) printed the usage and a boxed panel; through main they are one line.
    code, out = _main(monkeypatch, capsys, *argv)
    assert code == 2 and out.out == ""
    lines = out.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(line), lines


def test_no_command_shows_the_help_and_help_is_exit_0(monkeypatch, capsys):
    code, out = _main(monkeypatch, capsys)
    assert code == 2 and "Usage" in out.out and "plan" in out.out and out.err == ""
    code, out = _main(monkeypatch, capsys, "--help")
    assert code == 0 and "Usage" in out.out
    code, out = _main(monkeypatch, capsys, "plan", "paper-3")  # an outcome's exit code
    assert code == 1 and "paper-3" in out.out


def test_set_and_engine_change_one_run():
    r = run("plan", "paper-1", "--set", "max_steps=300", "--json")
    assert r.exit_code == 1 and json.loads(r.stdout)["outcome"] == "step_limit"
    assert json.loads(r.stdout)["steps"] == 300
    a = json.loads(run("plan", "paper-3", "--set", "d0=0.1", "--json").stdout)
    b = json.loads(run("plan", "paper-3", "--set", "d0=0.1", "--engine", "reference",
                       "--json").stdout)
    assert a["steps"] == b["steps"] == pfnav.plan("paper-3", d0=0.1).steps
    r = run("plan", "paper-1", "--set", "goal=[0.5, 0.3]", "--json")
    assert r.exit_code == 0 and json.loads(r.stdout)["final"][:2] == pytest.approx(
        [0.5, 0.3], abs=1e-3)


@pytest.mark.parametrize("args,words", [
    (["--set", "d0"], "--set: expected KEY=VALUE"),
    (["--set", "=1"], "--set: expected KEY=VALUE"),
    (["--set", "dd0=1"], "did you mean 'd0'"),
    (["--set", "d0=[1"], "cannot read the value"),
    (["--engine", "fast"], "unknown engine 'fast'"),
    (["--method", ""], "method: input should be a method's name"),
])
def test_bad_options_are_one_line_and_exit_2(args, words):
    r = run("plan", "paper-1", *args)
    assert r.exit_code == 2 and words in r.stderr and r.stdout == ""
    assert len(r.stderr.strip().splitlines()) == 1


def test_an_output_that_cannot_be_written_is_exit_2(tmp_path):
    r = run("figures", "--out", "/proc/pfnav-figures")
    assert r.exit_code == 2 and "cannot write" in r.stderr
    r = run("plan", "paper-1", "--csv", "/proc/pfnav-path.csv")  # named as given, not the temp
    assert r.exit_code == 2 and r.stderr.startswith("pfnav: error: /proc/pfnav-path.csv: --csv:")
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        r = run("plan", "paper-1", "--csv", str(locked / "p.csv"))
        if r.exit_code != 0:  # root may write there anyway
            assert r.exit_code == 2 and "cannot write" in r.stderr
    finally:
        locked.chmod(0o700)


def test_subpackages_are_reachable_from_the_top():
    assert callable(pfnav.viz.plot_plan) and callable(pfnav.paper.write_figures)
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        pfnav.nope  # noqa: B018


@pytest.mark.parametrize("args", [["--help"], ["bench", "--help"]])
def test_each_command_is_summed_up_in_one_line_of_the_list(args):
    # Typer's rich help kept the docstring's line breaks: "check it on" ended a line
    # with room to spare, and "held-out scenes." began the next.
    result = runner.invoke(app, args, env={"COLUMNS": "200"}, terminal_width=200)
    assert result.exit_code == 0
    rows = [line for line in result.output.splitlines() if line.startswith("│ ")]
    names = [r.split()[1] for r in rows if len(r) > 3 and r[2] != " "]
    continued = [r for r in rows if len(r) > 3 and r[2] == " " and r.strip("│ ")]
    assert len(names) >= 8 and not continued, continued


@pytest.mark.parametrize("args", [[], ["bench"], ["plan"], ["bench", "match"], ["match"]])
def test_help_is_shown_as_a_flag(args):
    # Newer Typer shows a flag's type, "--help <bool>", as if it took a value.
    result = runner.invoke(app, [*args, "--help"], env={"COLUMNS": "200"})
    assert result.exit_code == 0
    line = next(x for x in result.output.splitlines() if "--help " in x)
    assert "Show this message" in line and "<" not in line, line


def test_a_missing_extra_is_the_pip_install_line_and_exit_2():
    # Each extra's module made unimportable (None in sys.modules), in a fresh process
    # where none was imported yet: the commands said "internal error", exit 3.
    code = """if True:
        import sys
        from pfnav import cli
        cases = [("optuna", ["tune", "--trials", "1", "--n", "2"]),
                 ("google", ["vss", "--seconds", "0.1"]),
                 ("google", ["fake-sim", "--seconds", "0.1"]),
                 ("distributed", ["bench", "scale", "--n", "2"]),
                 ("distributed", ["--debug", "bench", "scale", "--n", "2"])]
        for module, argv in cases:
            sys.modules[module] = None
            sys.argv = ["pfnav", *argv]
            try:
                cli.main()
            except SystemExit as exc:
                print(exc.code, file=sys.stderr)
    """
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=300)
    assert p.returncode == 0 and p.stdout == "", p.stderr
    assert p.stderr.splitlines() == [
        "pfnav: error: tune needs the tune extra (optuna is not installed): "
        'pip install ".[tune]"', "2",
        "pfnav: error: vss needs the vss extra (google.protobuf is not installed): "
        'pip install ".[vss]"', "2",
        "pfnav: error: fake-sim needs the vss extra (google.protobuf is not installed): "
        'pip install ".[vss]"', "2",
        "pfnav: error: bench scale needs the tune extra (distributed is not installed): "
        'pip install ".[tune]"', "2",
        "pfnav: error: bench scale needs the tune extra (distributed is not installed): "
        'pip install ".[tune]"', "2"]


def test_the_extras_modules_are_pyprojects_extras():
    import re
    from pathlib import Path

    from pfnav.clihelpers import EXTRAS
    from pfnav.scenarios.io import tomllib  # tomli before Python 3.11

    imported_as = {"protobuf": "google"}  # a distribution's name, where its module differs
    extras = tomllib.loads((Path(__file__).parents[1] / "pyproject.toml").read_text())[
        "project"]["optional-dependencies"]
    for extra, requirements in extras.items():
        if extra in ("test", "lint", "docs"):  # for developing: nothing in pfnav imports them
            continue
        for requirement in requirements:
            name = re.match(r"[A-Za-z0-9_.-]+", requirement).group(0).lower()
            assert EXTRAS[imported_as.get(name, name)] == extra, requirement
    assert set(EXTRAS.values()) <= set(extras)


def test_an_unrelated_missing_module_is_still_an_internal_error(monkeypatch, capsys):
    from pfnav.planners import api

    def broken(*args, **kwargs):
        import pfnav_no_such_module  # noqa: F401

    monkeypatch.setattr(api, "plan", broken)
    code, out = _main(monkeypatch, capsys, "plan", "paper-1")
    assert code == 3 and "internal error: ModuleNotFoundError" in out.err


def test_the_kernel_compiling_is_said_once_and_not_from_a_cache(tmp_path, monkeypatch):
    # numba's compile events: a function compiled into an empty cache logs the notice,
    # once; the same function loaded from that cache (a fresh import) logs nothing.
    import importlib
    import logging

    from numba.core import config, event

    from pfnav.planners import compiled

    (tmp_path / "ux_kernel.py").write_text(
        "import numba\n\n@numba.njit(cache=True)\ndef f(x):\n    return x + 1\n\n"
        "@numba.njit(cache=True)\ndef g(x):\n    return x * 2\n")
    monkeypatch.setattr(config, "CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.syspath_prepend(str(tmp_path))
    said: list[str] = []
    handler = logging.Handler(logging.INFO)
    handler.emit = lambda record: said.append(record.getMessage())  # type: ignore[method-assign]
    monkeypatch.setattr(compiled.LOG, "level", logging.INFO)
    compiled.LOG.addHandler(handler)

    def calls(*names):
        listener = compiled.CompileNotice(package="ux_kernel")
        event.register("numba:compile", listener)
        try:
            module = importlib.import_module("ux_kernel")
            for name in names:
                getattr(module, name)(1)
        finally:
            event.unregister("numba:compile", listener)
            sys.modules.pop("ux_kernel", None)
        out = said[:]
        said.clear()
        return out

    try:
        assert calls("f", "g") == [compiled.NOTICE]
        assert list((tmp_path / "cache").rglob("*.nbi"))
        assert calls("f", "g") == []
    finally:
        compiled.LOG.removeHandler(handler)
    assert compiled.LISTENER in event._registered["numba:compile"]
    assert compiled.LISTENER.package == "pfnav."


def test_the_command_prints_the_kernel_notice_and_the_library_does_not(monkeypatch, capsys):
    from pfnav.planners import api

    def compiling(*args, **kwargs):
        from pfnav.planners import compiled

        compiled.LOG.info(compiled.NOTICE)
        raise RuntimeError("stop here")

    monkeypatch.setattr(api, "plan", compiling)
    code, out = _main(monkeypatch, capsys, "plan", "paper-1")
    assert out.err.splitlines()[0] == "pfnav: compiling the kernel, once, about 10 s"
    code = ("import pfnav.planners.compiled as c; c.LOG.info(c.NOTICE); "
            "c.LOG.warning('warnings do show')")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert p.returncode == 0 and p.stderr == "warnings do show\n"


@pytest.mark.slow
def test_the_first_run_says_the_kernel_compiles_and_the_second_is_quiet(tmp_path):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    argv = [sys.executable, "-c", "from pfnav.cli import main; main()", "plan", "paper-1"]
    first = subprocess.run(argv, capture_output=True, text=True, env=env, timeout=600)
    assert first.returncode == 0
    assert first.stderr == "pfnav: compiling the kernel, once, about 10 s\n"
    second = subprocess.run(argv, capture_output=True, text=True, env=env, timeout=600)
    assert second.returncode == 0 and second.stderr == ""
    assert first.stdout == second.stdout


@pytest.mark.parametrize("argv", [["scenarios"], ["methods"],
                                  ["bench", "restarts", "--n", "1", "--seconds", "0.5"]])
def test_tables_fit_the_columns_given(argv):
    # COLUMNS was not honoured: a pipe got 200 columns, the methods' list 153.
    for columns in (80, 60):
        r = runner.invoke(app, argv, env={"COLUMNS": str(columns)})
        assert r.exit_code == 0, r.output
        widths = [len(line) for line in r.stdout.splitlines()]
        assert widths and max(widths) <= columns, (columns, r.stdout)


def test_the_console_is_as_wide_as_columns_the_terminal_or_whole_tables(monkeypatch):
    from pfnav.cliutil import WHOLE_WIDTH, wide_console

    monkeypatch.setenv("COLUMNS", "73")
    assert wide_console().width == 73
    monkeypatch.delenv("COLUMNS")
    assert wide_console().width == WHOLE_WIDTH  # captured: no terminal anywhere


def test_show_prints_every_key_and_moving_obstacles_round_trip(tmp_path):
    from pfnav.scenarios.schema import ObstacleModel, ScenarioModel

    f = tmp_path / "moving.yaml"
    f.write_text(
        "start: [0.2, 0.2, 30]\ngoal: [1.2, 1.0]\nobstacles:\n"
        "  - {center: [0.5, 0.5], shape: square, angle_deg: 30}\n"
        "  - {center: [0.8, 0.4], shape: disc, size: 0.06, velocity: [0.1, -0.05]}\n"
        "  - {center: [0.6, 0.9], waypoints: [[0.9, 0.9], [0.9, 1.1]], speed: 0.2}\n"
        "  - [1.0, 0.6]\n")
    r = run("show", str(f))
    assert r.exit_code == 0, r.output
    import yaml

    shown = yaml.safe_load(r.stdout)
    assert sorted(shown) == sorted(ScenarioModel.model_fields)
    for o in shown["obstacles"]:
        assert list(o) == ["center", "shape", "size", "angle_deg", "velocity", "waypoints",
                           "speed"]
    assert shown["obstacles"][0]["angle_deg"] == pytest.approx(30)
    assert shown["obstacles"][1]["velocity"] == [0.1, -0.05]
    assert shown["obstacles"][2]["waypoints"] == [[0.9, 0.9], [0.9, 1.1]]
    assert shown["obstacles"][2]["speed"] == 0.2
    again = tmp_path / "again.yaml"
    again.write_text(r.stdout)
    a, b = pfnav.load_scenario(f), pfnav.load_scenario(again)
    assert a.replace(source="x") == b.replace(source="x")
    assert run("show", str(again)).stdout == r.stdout
    assert run("plan", str(again), "--json").stdout == run("plan", str(f), "--json").stdout
    plain = yaml.safe_load(run("show", "paper-1").stdout)  # none moves: nulls, as read
    assert plain["obstacles"][0]["velocity"] is None and plain["obstacles"][0]["speed"] is None
    assert len(ObstacleModel.model_fields) == 7


def test_under_a_pipe_the_tables_fit_the_terminal_that_standard_error_is_on():
    # `pfnav methods | less` on a 70-column terminal: standard output is a pipe, so its
    # width is the terminal's that standard error (the user's screen) is on.
    import fcntl
    import pty
    import struct
    import termios

    main_fd, screen = pty.openpty()
    try:
        fcntl.ioctl(screen, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 70, 0, 0))
        env = {k: v for k, v in os.environ.items() if k not in ("COLUMNS", "LINES")}
        p = subprocess.run([sys.executable, "-c", "from pfnav.cli import main; main()",
                            "methods"], stdout=subprocess.PIPE, stderr=screen, text=True,
                           env=env, timeout=120)
    finally:
        os.close(screen)
        os.close(main_fd)
    assert p.returncode == 0
    widths = [len(line) for line in p.stdout.splitlines()]
    assert max(widths) <= 70 and len(widths) > 10, p.stdout


# --- the shared options (issue 28 item 8) -----------------------------------------------

SHARED = ("--json", "--seed", "--n", "--jobs", "--scheduler", "--csv", "--plot", "--gif")


def test_the_shared_options_are_declared_once_in_options():
    # --json was written out 16 times, --seed 11 times, with drifting help and bounds.
    import ast
    from pathlib import Path

    src = Path(pfnav.__file__).parent
    where: dict[str, list[str]] = {name: [] for name in SHARED}
    for path in sorted(src.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
                    and node.func.attr == "Option"):
                for arg in node.args:
                    if isinstance(arg, ast.Constant) and arg.value in where:
                        where[arg.value].append(path.name)
    assert where == {name: ["options.py"] for name in SHARED}


@pytest.mark.parametrize("argv, option", [
    (("bench", "match", "--seed", "-1"), "--seed"),
    (("match", "--seed", "-1"), "--seed"),
    (("tune", "--seed", str(2**31 + 1)), "--seed"),
    (("bench", "quality", "--jobs", "0"), "--jobs"),
    (("tune", "--jobs", "257"), "--jobs"),
    (("bench", "motion", "--jobs", "257"), "--jobs"),  # no upper bound before
    (("bench", "speed", "--n", "0"), "--n"),
    (("tune", "--n", "100001"), "--n"),
    (("bench", "navigator", "--n", "many"), "--n"),
    # --seconds is one option: each command's own range is checked by the command
    (("animate", "paper-1", "-o", "a.gif", "--seconds", "0.5"), "--seconds"),
    (("bench", "vss", "--seconds", "601"), "--seconds"),
    (("bench", "vss", "--seconds", "nan"), "--seconds"),
])
def test_a_shared_option_out_of_its_range_is_one_line_naming_it(monkeypatch, capsys, argv,
                                                                 option):
    code, out = _main(monkeypatch, capsys, *argv)
    assert code == 2 and out.out == ""
    lines = out.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("pfnav: error: ") and option in lines[0]


def _every_command():
    import typer

    def walk(command, path):
        yield path
        for name, sub in sorted(getattr(command, "commands", {}).items()):
            yield from walk(sub, [*path, name])

    return list(walk(typer.main.get_command(app), []))


@pytest.mark.parametrize("path", _every_command(), ids=lambda p: " ".join(p) or "pfnav")
def test_every_command_takes_h_beside_help(path):
    short, long = run(*path, "-h"), run(*path, "--help")
    assert short.exit_code == 0 and long.exit_code == 0, short.output
    assert "Usage" in short.stdout and short.stdout == long.stdout
    assert "--help" in short.stdout and "-h" in short.stdout


def test_every_command_is_tested_for_h():
    # the walk finds the nested ones: bench's commands and the soccer ones
    names = {" ".join(p) for p in _every_command()}
    assert {"", "plan", "bench", "bench match", "bench vss", "match", "tune"} <= names


def test_a_count_is_n_or_count_and_the_old_n_still_works():
    base = ["bench", "restarts", "--seconds", "0.5", "--json"]
    outs = [run(*base, *names) for names in (["--n", "2", "--seed", "1"],
                                             ["--count", "2", "-s", "1"],
                                             ["-n", "2", "-s", "1"])]
    assert all(r.exit_code == 0 for r in outs), [r.output for r in outs]
    assert outs[0].stdout == outs[1].stdout == outs[2].stdout
    data = json.loads(outs[0].stdout)
    assert data["n"] == 2 and data["seed"] == 1


def test_the_old_n_is_left_out_of_the_help_and_the_short_names_are_shown():
    import re

    text = run("bench", "quality", "-h").stdout
    assert "--count" in text and not re.search(r"--n\b", text)
    for short, long in (("-n", "--count"), ("-s", "--seed"), ("-j", "--jobs")):
        assert re.search(rf"{long}\s+{short}\s", text), (short, text)
    assert re.search(r"--out\s+-o\s", run("plot", "-h").stdout)
    r = run("bench", "quality", "--n", "0")  # parsing still reads the alias
    assert r.exit_code == 2 and "--n" in r.output


def test_o_is_out(tmp_path):
    out = tmp_path / "p.svg"
    r = run("plot", "paper-1", "-o", str(out))
    assert r.exit_code == 0, r.output
    assert out.stat().st_size > 0


def test_one_json_emitter_nan_as_null(capsys):
    import ast
    from pathlib import Path

    from pfnav.cliutil import emit_json

    emit_json({"a": float("nan"), "b": [1.5, float("inf")], "c": (1, 2)})
    assert capsys.readouterr().out == '{"a": null, "b": [1.5, null], "c": [1, 2]}\n'
    # every --json goes through it: json.dumps is left only where no report is written
    # (show's indented scenario; simulate's ticks are streamed by report.write_run_json)
    src = Path(pfnav.__file__).parent
    calls = {name: sum(isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
                       and node.func.attr == "dumps"
                       for node in ast.walk(ast.parse((src / name).read_text())))
             for name in ("cli.py", "benchcli.py", "soccercli.py", "tunecli.py")}
    assert calls == {"cli.py": 1, "benchcli.py": 0, "soccercli.py": 0, "tunecli.py": 0}


def _every_option():
    """(the command's path, the option) for every option of every command."""
    import typer

    def walk(command, path):
        for param in command.params:
            if param.param_type_name == "option":
                yield " ".join(path), param
        for name, sub in sorted(getattr(command, "commands", {}).items()):
            yield from walk(sub, [*path, name])

    return list(walk(typer.main.get_command(app), []))


def test_an_option_name_has_one_help_and_one_range_across_commands():
    # --seconds was "Duration." with 1 to 120 in animate, "Length of a match (s)." in
    # match, "Match time played through the sockets." with 0.1 to 600 in bench vss, ...
    seen: dict[str, dict] = {}
    for path, param in _every_option():
        what = (param.help, param.min, param.max, getattr(param, "min_open", False),
                getattr(param, "max_open", False))
        for name in param.opts + param.secondary_opts:
            if name.startswith("--"):
                seen.setdefault(name, {}).setdefault(what, []).append(path)
    clashes = {name: ways for name, ways in seen.items() if len(ways) > 1}
    assert not clashes, clashes
    assert len(seen["--seconds"][next(iter(seen["--seconds"]))]) >= 7  # the walk saw them


def test_an_option_two_commands_take_is_declared_in_options():
    import ast
    from pathlib import Path

    commands: dict[str, set[str]] = {}
    for path, param in _every_option():
        for name in param.opts:
            commands.setdefault(name, set()).add(path)
    shared = {name for name, where in commands.items() if len(where) > 1 and name != "--help"}
    src = Path(pfnav.__file__).parent
    written = {}
    for path in sorted(src.glob("*cli*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
                    and node.func.attr == "Option"):
                for arg in node.args:
                    if isinstance(arg, ast.Constant) and arg.value in shared:
                        written[arg.value] = path.name
    assert {"--seconds", "--out", "--blue", "--noise", "--rate", "--method"} <= shared
    assert not written, written


# --- one registration style, one bench runner (issue 28 item 8) ---------------------------

CLI_MODULES = ("cli.py", "benchcli.py", "soccercli.py", "tunecli.py")


def _cli_trees():
    import ast
    from pathlib import Path

    src = Path(pfnav.__file__).parent
    return {name: ast.parse((src / name).read_text()) for name in CLI_MODULES}


def _decorated_commands(tree):
    """(the Typer a function is decorated on, the command's name, the function)."""
    import ast

    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            for dec in node.decorator_list:
                if (isinstance(dec, ast.Call) and isinstance(dec.func, ast.Attribute)
                        and dec.func.attr == "command"):
                    yield dec.func.value.id, dec.args[0].value, node


def test_every_command_is_registered_one_way():
    # commands were decorated on sub-apps, registered as app.command("tune")(fn) by a
    # register(app) function, and added with add_typer
    import ast

    import typer

    decorated = set()
    for name, tree in _cli_trees().items():
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Call):
                inner = node.func.func
                assert not (isinstance(inner, ast.Attribute) and inner.attr == "command"), \
                    f"{name}: app.command(...)(fn) at line {node.lineno}"
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) \
                    and node.func.attr == "add_typer":
                assert name == "cli.py", f"{name} adds an app at line {node.lineno}"
        decorated |= {cmd for _, cmd, _ in _decorated_commands(tree)}
    group = typer.main.get_command(app)
    every = set(group.commands) - {"bench"} | set(group.commands["bench"].commands)
    assert decorated == every


def test_the_command_list_keeps_its_order():
    import typer

    assert list(typer.main.get_command(app).commands) == [
        "match", "replay", "vss", "fake-sim", "tune", "plan", "figures", "plot", "animate",
        "scenarios", "show", "methods", "batch", "simulate", "serve", "bench"]


def test_every_bench_goes_through_the_runner_and_its_table_is_its_modules():
    # benchcli held each bench's table (rich Tables, typer.echo'd lines) beside its options
    import ast
    import importlib

    tree = _cli_trees()["benchcli.py"]
    source = ast.unparse(tree)
    assert "Table" not in source and "add_row" not in source
    commands = list(_decorated_commands(tree))
    assert len(commands) >= 9
    for _, name, fn in commands:
        called = {n.func.id for n in ast.walk(fn)
                  if isinstance(n, ast.Call) and isinstance(n.func, ast.Name)}
        assert called & {"run_bench", "_soccer_bench"}, name
        echoed = [n for n in ast.walk(fn) if isinstance(n, ast.Attribute) and n.attr == "echo"]
        assert not echoed, name
        module = importlib.import_module(f"pfnav.bench.{name}")
        assert callable(module.render), name


def test_typer_is_pinned_below_its_next_release_and_its_internals_are_used_in_one_place():
    # clihelpers subclasses typer.core's classes: a new typer may change them unannounced
    import ast
    import re
    from importlib.metadata import version
    from pathlib import Path

    from packaging.requirements import Requirement

    root = Path(__file__).parents[1]  # the checkout (pfnav may be installed elsewhere)
    text = (root / "pyproject.toml").read_text()
    spec = Requirement(re.search(r'"(typer[^"]*)"', text).group(1)).specifier
    assert any(s.operator == "<" for s in spec) and version("typer") in spec, spec
    users = set()
    for path in sorted(Path(pfnav.__file__).parent.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("typer."):
                users.add(path.name)
    assert users == {"clihelpers.py"}


def test_the_cli_modules_are_under_their_cap_and_no_function_is_long():
    # cli.py sat at 499 lines, at the 500-line cap; tune's command was 69 lines
    import ast
    from pathlib import Path

    src = Path(pfnav.__file__).parent
    names = [*CLI_MODULES, "cliutil.py", "clihelpers.py", "options.py"]
    assert len((src / "cli.py").read_text().splitlines()) <= 450
    for name in names:
        for node in ast.walk(ast.parse((src / name).read_text())):
            if isinstance(node, ast.FunctionDef):
                assert node.end_lineno - node.lineno < 60, (name, node.name)
