"""The ``pfnav`` command. Thin: parse, call the library, print or write, map to exit codes.

Exit codes: 0 the goal was reached; 1 planned but not reached (the outcome says why);
2 bad input (one line on standard error, no traceback); 3 an internal error. The shared
pieces are in ``cliutil.py``, the shared options in ``options.py``, the help's layout and
``main``'s helpers in ``clihelpers.py``.

How a command is registered, the one way: a function decorated with
``@<its module's Typer>.command("name")``, its options the ``Annotated`` types of
``options.py``. cli.py's own commands are on ``commands``, the match's on
``soccercli.soccer_app``, tune on ``tunecli.tune_app``, the benchmarks on
``benchcli.bench_app``; the ``pfnav`` app (only its callback is here) adds each with
``add_typer``: without a name its commands join pfnav's list, ``bench`` with one is a group.
Those modules import typer and options at the top and the library inside each command, so
a command loads only what it needs (tests/test_layout.py's LAZY_OK).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import typer

from pfnav import report
from pfnav.benchcli import bench_app
from pfnav.clihelpers import (
    every_key,
    guarded,
    listing,
    tidy_help,
)
from pfnav.cliutil import (
    EXIT_BAD_INPUT,
    EXIT_NOT_REACHED,
    EXIT_REACHED,
    bound_socket,
    check_writable,
    emit_json,
    fail,
    overrides_from,
    user_errors,
    wide_console,
    writing,
)
from pfnav.errors import suggest
from pfnav.options import (
    Csv,
    Engine,
    Gif,
    Json,
    MaybeRate,
    MaybeSeconds,
    Method,
    Out,
    Plot,
    Scenario,
    Seconds,
    Sets,
)
from pfnav.soccercli import soccer_app
from pfnav.tunecli import tune_app

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    context_settings={"help_option_names": ["-h", "--help"]},  # every command's, inherited
    help="Mobile robot navigation with artificial potential fields (Soares & Alsina).",
)

#: cli.py's own commands (the module docstring says how every command is registered).
commands = typer.Typer()
app.add_typer(soccer_app)
app.add_typer(tune_app)
app.add_typer(commands)
app.add_typer(bench_app, name="bench")


# (Flags are declared with metavar="": Typer would show them as taking a <bool> value.)
#: Set by ``--debug``: an internal error shows its traceback.
_DEBUG = {"on": False}


def _version(value: bool) -> None:
    if value:
        from pfnav.version import __version__

        typer.echo(f"pfnav {__version__}")
        raise typer.Exit(EXIT_REACHED)


@app.callback()
def options(
    version: bool = typer.Option(False, "--version", metavar="", callback=_version, is_eager=True,
                                 help="Print the version and exit."),
    debug: bool = typer.Option(False, "--debug", metavar="", help="Show the traceback of an internal "
                               "error (exit code 3) instead of one line."),
) -> None:
    """Mobile robot navigation with artificial potential fields (Soares & Alsina).

    Exit codes: 0 reached, 1 planned but not reached, 2 bad input, 3 an internal error.
    """
    _DEBUG["on"] = debug


@commands.command("plan")
def plan_command(
    scenario: Scenario,
    as_json: Json = False,
    csv_file: Csv = None,
    plot_file: Plot = None,
    method: Method = None,
    engine: Engine = "auto",
    sets: Sets = None,
):
    """Plan a path from the scenario's start to its goal."""
    if csv_file is not None:
        check_writable(csv_file, (".csv",), "--csv")
    if plot_file is not None:
        check_writable(plot_file, (".png", ".svg"), "--plot")
    overrides = overrides_from(sets or [])
    loaded, result = _plan(scenario, method, engine=engine, overrides=overrides)
    if as_json:
        report.write_plan_json(result, sys.stdout)
    else:
        typer.echo(result.summary())
    if csv_file is not None:
        with writing(csv_file, "--csv"):
            report.write_csv(csv_file, report.PATH_COLUMNS, report.path_rows(result))
    if plot_file is not None:
        from pfnav.viz import plot_plan, save_figure

        with writing(plot_file, "--plot"):
            save_figure(plot_plan(loaded, result), plot_file)
    if not as_json:
        for written in (csv_file, plot_file):
            if written is not None:
                typer.echo(f"wrote {written}", err=True)
    raise typer.Exit(EXIT_REACHED if result.reached else EXIT_NOT_REACHED)


@commands.command("figures")
def figures_command(
    out: Out = Path("figures"),
):
    """Write the paper's Figures 2–7 (surfaces and the three experiments) as PNG files.

    They go in the --out folder."""
    if out.exists() and not out.is_dir():
        raise fail(f"{out}: --out: is a file, not a folder")
    from pfnav.paper import write_figures

    with writing(out, "--out"):
        written = write_figures(out)
    for path in written:
        typer.echo(f"wrote {path}", err=True)


@commands.command("plot")
def plot_command(
    scenario: Scenario,
    out: Out,
    kind: str = typer.Option("path", "--kind", help="path, contour, quiver or surface."),
    method: Method = None,
):
    """Draw a scenario's plan: the path, the potential's contours, its forces or its surface.

    --out is the figure: .png or .svg."""
    from pfnav.viz.fields import KINDS

    if kind not in KINDS:
        raise fail(f"--kind: unknown kind '{kind}'; {suggest(kind, KINDS)}"
                   f"allowed: {', '.join(KINDS)}")
    check_writable(out, (".png", ".svg"), "--out")
    loaded, result = _plan(scenario, method)
    from pfnav.viz import plot_kind, save_figure

    with writing(out, "--out"):
        save_figure(plot_kind(loaded, result, kind), out)
    typer.echo(result.summary())
    typer.echo(f"wrote {out}", err=True)


@commands.command("animate")
def animate_command(
    scenario: Scenario,
    out: Out,
    seconds: Seconds = 10.0,
    fps: int = typer.Option(15, "--fps", min=1, max=60, help="Frames per second."),
    method: Method = None,
):
    """Animate the robot (its footprint and heading) along the planned path, with a trail.

    --seconds long (1 to 120); --out is the animation: .gif, or .mp4 with ffmpeg."""
    if not 1.0 <= seconds <= 120.0:
        raise fail(f"--seconds: expected a number of seconds from 1 to 120 (got {seconds})")
    check_writable(out, (".gif", ".mp4"), "--out")
    loaded, result = _plan(scenario, method)
    from pfnav.progress import progress
    from pfnav.viz import animate
    from pfnav.viz.animate import frame_count

    total = frame_count(result, out, seconds=seconds, fps=fps)
    with user_errors(), writing(out, "--out"), progress(total, "frames") as bar:
        movie = animate(loaded, result, out, seconds=seconds, fps=fps, progress=bar.advance)
    typer.echo(result.summary())
    typer.echo(f"wrote {out}: {movie.frames} frames at {movie.fps:.3g} fps, "
               f"{movie.bytes / 1e6:.2f} MB", err=True)


def _plan(scenario: str, method: str | None, *, engine: str = "auto",
          overrides: dict | None = None):
    from pfnav.planners.api import plan, with_overrides
    from pfnav.scenarios.io import load_scenario

    changes = dict(overrides or {})
    if method is not None:
        changes["method"] = method
    with user_errors():
        loaded = load_scenario(scenario)
        result = plan(loaded, engine=engine, **changes)
    if changes:  # the scene as planned, for the drawings
        with user_errors():
            loaded = with_overrides(loaded, changes)
    return loaded, result


@commands.command("scenarios")
def scenarios_command():
    """List the built-in scenarios, a line each."""
    from pfnav.scenarios import BUILTINS

    listing([(name, raw.get("description", "")) for name, raw in BUILTINS.items()], 10)


@commands.command("show")
def show_command(
    scenario: Scenario,
    as_json: Json = False,
):
    """Print a scenario with every key filled in: a template for your own files."""
    from pfnav.scenarios.io import load_scenario

    with user_errors():
        mapping = every_key(load_scenario(scenario))
    if as_json:
        typer.echo(json.dumps(mapping, indent=2))
    else:
        import yaml

        typer.echo(yaml.safe_dump(mapping, sort_keys=False, default_flow_style=None).rstrip())


@commands.command("methods")
def methods_command():
    """List the planning methods, a line each: the name, then what it does."""
    from pfnav.planners.registry import METHODS

    listing([(entry.name, entry.description) for entry in METHODS.values()], 18)


@commands.command("batch")
def batch_command(
    path: Path = typer.Argument(..., help="A folder of scenario files, or one file holding "
                                     "many (a list, or a `scenarios:` list / [[scenarios]])."),
    as_json: Json = False,
    csv_file: Csv = None,
    engine: Engine = "auto",
    method: Method = None,
    keep_going: bool = typer.Option(False, "--keep-going", metavar="", help="Report bad "
                                    "files on standard error and plan the rest; exit 2 if any "
                                    "was bad."),
):
    """Plan many scenarios at once (in parallel on every core); exit 0 if all reached."""
    from pfnav.planners.api import plan_many
    from pfnav.planners.engine import ENGINES
    from pfnav.planners.registry import METHODS
    from pfnav.scenarios.io import load_scenarios

    if method is not None and method not in METHODS:
        raise fail(f"--method: unknown method '{method}'; {suggest(method, METHODS)}"
                   f"allowed: {', '.join(METHODS)}")
    if csv_file is not None:
        check_writable(csv_file, (".csv",), "--csv")
    if engine not in ENGINES:
        raise fail(f"--engine: unknown engine '{engine}'; {suggest(engine, ENGINES)}"
                   f"allowed: {', '.join(ENGINES)}")
    bad: list | None = [] if keep_going else None
    with user_errors():
        scenarios = load_scenarios(path, errors=bad)
        for exc in bad or ():
            typer.echo(f"pfnav: error: {exc}", err=True)
        if method is not None:
            scenarios = [s.replace(method=method) for s in scenarios]
        results = plan_many(scenarios, engine=engine)
    if as_json:
        emit_json(report.batch_json(results))
    else:
        console = wide_console()
        console.print(report.batch_table(results, f"{len(results)} scenarios from {path}"))
        console.print(report.counts_line(results))
    if csv_file is not None:
        with writing(csv_file, "--csv"):
            report.write_csv(csv_file, report.BATCH_COLUMNS, report.batch_rows(results))
        if not as_json:
            typer.echo(f"wrote {csv_file}", err=True)
    if bad:
        raise typer.Exit(EXIT_BAD_INPUT)
    raise typer.Exit(EXIT_REACHED if all(r.reached for r in results) else EXIT_NOT_REACHED)


@commands.command("simulate")
def simulate_command(
    scenario: Scenario,
    as_json: Json = False,
    rate: MaybeRate = None,
    seconds: MaybeSeconds = None,
    gif_file: Gif = None,
    plot_file: Plot = None,
):
    """Drive the robot to the ball in closed loop: the Navigator at each camera frame.

    --seconds is the run's time limit (default: the scenario's sim.time_limit_s, 20)."""
    from pfnav.robot.simulate import RunOutcome, simulate
    from pfnav.scenarios.io import load_scenario

    if gif_file is not None:
        check_writable(gif_file, (".gif",), "--gif")
    if plot_file is not None:
        check_writable(plot_file, (".png", ".svg"), "--plot")
    with user_errors():
        loaded = load_scenario(scenario)
        run = simulate(loaded, rate_hz=rate, seconds=seconds)
    if as_json:
        report.write_run_json(run, sys.stdout)
    else:
        typer.echo(run.summary())
    if plot_file is not None:
        from pfnav.viz import save_figure
        from pfnav.viz.run import plot_run

        with writing(plot_file, "--plot"):
            save_figure(plot_run(loaded, run), plot_file)
        typer.echo(f"wrote {plot_file}", err=True)
    if gif_file is not None:
        from pfnav.progress import progress
        from pfnav.viz.run import animate_run, run_frames

        with user_errors(), writing(gif_file, "--gif"), \
                progress(len(run_frames(run)), "frames") as bar:
            animate_run(loaded, run, gif_file, progress=bar.advance)
        typer.echo(f"wrote {gif_file}", err=True)
    raise typer.Exit(EXIT_REACHED if run.outcome is RunOutcome.REACHED else EXIT_NOT_REACHED)


@commands.command("serve")
def serve_command(
    host: str = typer.Option("127.0.0.1", "--host", help="The address to listen on "
                             "(127.0.0.1: this machine only)."),
    port: int = typer.Option(8000, "--port", help="The port."),
    open_page: bool = typer.Option(False, "--open", metavar="", help="Open the page in a "
                                   "browser."),
):
    """The browser viewer: drag the robots and the ball, see the field and the path live,
    watch a match."""
    import socket

    if not 1 <= port <= 65535:
        raise fail(f"--port: expected a port from 1 to 65535 (got {port})")
    try:
        import uvicorn

        from pfnav.server.app import create_app
    except ImportError as exc:
        raise fail(f'the viewer needs FastAPI and uvicorn: pip install ".[viewer]" ({exc})') \
            from None
    sock, name, family = bound_socket(host, port)
    web = create_app(host=name, port=port)
    url = f"http://{'[' + name + ']' if family == socket.AF_INET6 else name}:{port}/"
    where = "this machine only" if host in ("127.0.0.1", "localhost", "::1") else \
        "every machine that can reach this address"
    typer.echo(f"pfnav viewer on {url} (listening on {host}: {where}); Ctrl-C stops it")
    if open_page:
        import threading
        import webbrowser

        threading.Timer(1.0, webbrowser.open, args=(url,)).start()
    # No lifespan: the app has no start-up or shut-down work, and its task, cancelled by a
    # second Ctrl-C (uvicorn's forced exit), logged a traceback.
    server = uvicorn.Server(uvicorn.Config(web, log_level="warning", lifespan="off"))
    try:
        server.run(sockets=[sock])
    finally:
        sock.close()
        web.state.pool.close()


tidy_help(app)  # every command registered by now


def main() -> None:
    """The ``pfnav`` command's entry point.

    Bad input exits 2 with one line (the commands see to it), and so does a command whose
    extra is not installed (the ``pip install`` that brings it); anything else that goes
    wrong inside pfnav is an internal error: one line on standard error and exit code 3,
    never a traceback with the exit code of an outcome (``--debug`` shows it).
    """
    guarded(lambda: app(standalone_mode=False, prog_name="pfnav"), sys.argv[1:],
            debug=lambda: _DEBUG["on"])


if __name__ == "__main__":  # pragma: no cover
    main()
