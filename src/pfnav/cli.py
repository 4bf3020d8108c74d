"""The ``pfnav`` command. Thin: parse, call the library, print or write, map to exit codes.

Exit codes: 0 the goal was reached; 1 planned but not reached (the outcome says why);
2 bad input (one line on standard error, no traceback).
"""

from __future__ import annotations

import csv
import json
import os
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Optional

import typer

from pfnav.errors import ScenarioError

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    help="Mobile robot navigation with artificial potential fields (Soares & Alsina).",
)

bench_app = typer.Typer(no_args_is_help=True, help="Benchmarks: each prints its measured table.")
app.add_typer(bench_app, name="bench")

EXIT_REACHED, EXIT_NOT_REACHED, EXIT_BAD_INPUT = 0, 1, 2


def fail(message: str) -> typer.Exit:
    typer.echo(f"pfnav: error: {message}", err=True)
    return typer.Exit(EXIT_BAD_INPUT)


@contextmanager
def user_errors():
    """Bad input becomes one line and exit code 2."""
    try:
        yield
    except ScenarioError as exc:
        raise fail(str(exc)) from None


def check_writable(path: Path, suffixes: tuple[str, ...], option: str) -> None:
    """Refuse an output before any work is done, so a mistake loses nothing."""
    if path.suffix.lower() not in suffixes:
        raise fail(f"{path}: {option}: unknown file type '{path.suffix}'; allowed: "
                   f"{', '.join(suffixes)}")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise fail(f"{path}: {option}: folder '{parent}' does not exist")
    if path.is_dir():
        raise fail(f"{path}: {option}: is a folder")


@contextmanager
def atomic_write(path: Path, mode: str = "w"):
    """Write to a temporary file beside ``path`` and move it into place when done."""
    fd, tmp = tempfile.mkstemp(dir=path.parent if str(path.parent) else ".",
                               prefix=f".{path.name}.", suffix=path.suffix)
    try:
        with os.fdopen(fd, mode, **({} if "b" in mode else {"newline": ""})) as fh:
            yield fh
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_path_csv(result, path: Path) -> None:
    from pfnav.units import to_degrees

    with atomic_write(path) as fh:
        out = csv.writer(fh)
        out.writerow(["step", "x_m", "y_m", "theta_deg"])
        for i, (x, y, th) in enumerate(result.path):
            out.writerow([i, f"{x:.9g}", f"{y:.9g}", f"{to_degrees(th):.6g}"])


@app.command("plan")
def plan_command(
    scenario: str = typer.Argument(..., help="A built-in name (see `pfnav scenarios`) or a "
                                        "YAML / TOML / JSON file."),
    as_json: bool = typer.Option(False, "--json", help="Print one JSON object, nothing else."),
    csv_file: Optional[Path] = typer.Option(None, "--csv", help="Write the path as CSV."),
    plot_file: Optional[Path] = typer.Option(None, "--plot", help="Draw the plan (PNG or SVG)."),
    method: Optional[str] = typer.Option(None, "--method", help="Planning method "
                                         "(see `pfnav methods`); default: the scenario's."),
):
    """Plan a path from the scenario's start to its goal."""
    from pfnav import load_scenario, plan

    if csv_file is not None:
        check_writable(csv_file, (".csv",), "--csv")
    if plot_file is not None:
        check_writable(plot_file, (".png", ".svg"), "--plot")
    with user_errors():
        loaded = load_scenario(scenario)
        result = plan(loaded, **({"method": method} if method else {}))
    if as_json:
        sys.stdout.write(json.dumps(result.to_dict()) + "\n")
    else:
        typer.echo(result.summary())
    if csv_file is not None:
        write_path_csv(result, csv_file)
    if plot_file is not None:
        from pfnav.viz import save_figure, plot_plan

        fig = plot_plan(loaded, result)
        save_figure(fig, plot_file)
    if not as_json:
        for written in (csv_file, plot_file):
            if written is not None:
                typer.echo(f"wrote {written}", err=True)
    raise typer.Exit(EXIT_REACHED if result.reached else EXIT_NOT_REACHED)


@app.command("scenarios")
def scenarios_command():
    """List the built-in scenarios, a line each."""
    from pfnav.scenarios import BUILTINS

    for name, raw in BUILTINS.items():
        typer.echo(f"{name:<10} {raw.get('description', '')}")


@app.command("methods")
def methods_command():
    """List the planning methods, a line each: the name, then what it does."""
    from pfnav.planners import METHODS

    for entry in METHODS.values():
        typer.echo(f"{entry.name:<18} {entry.description}")


# Benchmark commands register on ``bench_app`` below, each in its own section.


# --- bench quality -------------------------------------------------------------------


@bench_app.command("quality")
def bench_quality_command(
    n: int = typer.Option(100, "--n", min=1, help="How many random soccer scenes."),
    seed: int = typer.Option(0, "--seed", min=0, help="The scenes' seed."),
    methods: Optional[str] = typer.Option(None, "--methods", help="Comma-separated method "
                                          "names (see `pfnav methods`); default: all."),
    as_json: bool = typer.Option(False, "--json", help="Print only the JSON summary."),
    csv_file: Optional[Path] = typer.Option(None, "--csv", help="Write every run as CSV."),
    plot_file: Optional[Path] = typer.Option(None, "--plot", help="Plot the methods (PNG/SVG)."),
    jobs: int = typer.Option(1, "--jobs", min=1, help="Worker processes."),
    family: str = typer.Option("soccer", "--scenes", help="Scene family: soccer (random "
                               "soccer scenes) or a trap: barrier, u, gap-wall, near-ball."),
):
    """Every method on the same random soccer scenes: success, path quality, time."""
    from pfnav.bench import quality
    from pfnav.planners import METHODS

    if family not in quality.FAMILIES:
        raise fail(f"--scenes: unknown scene family '{family}'; allowed: "
                   f"{', '.join(quality.FAMILIES)}")

    try:
        names = quality.check_methods(methods.split(",") if methods else list(METHODS))
    except ValueError as exc:
        raise fail(f"--methods: {exc}") from None
    if csv_file is not None:
        check_writable(csv_file, (".csv",), "--csv")
    if plot_file is not None:
        check_writable(plot_file, (".png", ".svg"), "--plot")
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeRemainingColumn

    err = Console(stderr=True)
    if err.is_terminal:
        with Progress("[progress.description]{task.description}", BarColumn(),
                      MofNCompleteColumn(), TimeRemainingColumn(), console=err,
                      transient=as_json) as bar:
            task = bar.add_task("scenes", total=n)
            rows = quality.run_quality(n, seed, names, jobs=jobs, family=family,
                                       progress=lambda k: bar.advance(task, k))
    else:
        # A log file gets a line every 5 % instead of a bar it cannot redraw.
        done = [0]

        def tick(k):
            done[0] += k
            if done[0] == n or done[0] % max(1, n // 20) == 0:
                err.print(f"scenes {done[0]}/{n}")

        rows = quality.run_quality(n, seed, names, jobs=jobs, family=family, progress=tick)
    summary = quality.summarise(rows, names, n=n, seed=seed, family=family)
    if csv_file is not None:
        with atomic_write(csv_file) as fh:
            out = csv.DictWriter(fh, fieldnames=list(quality.COLUMNS))
            out.writeheader()
            for row in rows:
                out.writerow({k: ("" if row[k] is None else row[k]) for k in quality.COLUMNS})
    if plot_file is not None:
        quality.plot_quality(summary, rows, plot_file)
    if as_json:
        sys.stdout.write(json.dumps(_finite(summary), allow_nan=False) + "\n")
    else:
        from rich.table import Table

        what = "random soccer scenes" if family == "soccer" else f"'{family}' traps"
        table = Table(title=f"quality on {summary['scenes']} {what} (seed {seed}); "
                            f"{summary['solvable']} with a collision-free path, "
                            f"{summary['unsolvable']} without")
        for h in quality.TABLE_HEADER:
            table.add_column(h, justify="left" if h == "method" else "right")
        for cells in quality.table_rows(summary):
            table.add_row(*cells)
        out = Console()
        # A pipe or a file gets the whole table rather than one squeezed into 80 columns.
        (out if out.is_terminal else Console(width=180)).print(table)
    for written in (csv_file, plot_file):
        if written is not None:
            err.print(f"wrote {written}")


def _finite(x):
    """NaN and infinity as null: JSON has no words for them."""
    import math

    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_finite(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def main() -> None:
    app()


if __name__ == "__main__":  # pragma: no cover
    main()
