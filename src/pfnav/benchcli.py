"""The ``pfnav bench`` commands: each runs a benchmark and prints the table it measured.

Every command is its options and a call of ``run_bench``, the one runner: it checks the
outputs, runs the work under a progress bar (on Dask with ``--scheduler``), and writes
``--csv``, ``--plot`` and ``--json`` (``cliutil.emit_json``) or the table, which is the
benchmark module's own: ``pfnav.bench.<name>.render(data, console)``.
"""

from __future__ import annotations

from collections.abc import Callable
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Optional

import typer

from pfnav import report
from pfnav.cliutil import (
    check_output,
    emit_json,
    fail,
    overrides_from,
    user_errors,
    wide_console,
    writing,
)
from pfnav.errors import suggest
from pfnav.options import (
    Blue,
    Count,
    Csv,
    Delay,
    Jobs,
    Json,
    Noise,
    Plot,
    Scheduler,
    Seconds,
    Seed,
    Sets,
    Yellow,
)
from pfnav.progress import progress

bench_app = typer.Typer(no_args_is_help=True, help="Benchmarks: each prints its measured table.")

#: What a benchmark's work returns: the report (the JSON, the table's input) and its rows
#: (the CSV's; None where it writes none).
Work = Callable[[Any, Callable[[int], None]], tuple[dict, Optional[list]]]


@contextmanager
def cluster(scheduler: Optional[str]):
    """A Dask client for ``--scheduler`` (None without one), closed after; an unreachable
    scheduler is one line, exit 2, within seconds."""
    if scheduler is None:
        yield None
        return
    from pfnav.bench.dispatch import connect

    with user_errors():
        client = connect(scheduler)
    try:
        yield client
    finally:
        client.close()


def run_bench(module, work: Work, *, units: int | None, label: str, as_json: bool,
              scheduler: Optional[str] = None, csv_file: Optional[Path] = None,
              plot_file: Optional[Path] = None, columns=None, plot=None) -> None:
    """A benchmark run, the parts every one shares.

    The outputs are checked before any work (one line, exit 2); ``work(client, advance)``
    runs under a progress bar of ``units`` (None: elapsed time; standard error, where it
    is a terminal), ``client`` being ``--scheduler``'s Dask client or None; then the rows
    go to ``--csv`` (``columns``, or the first row's keys), ``plot(report, rows, path)``
    draws ``--plot``, and the report is printed as JSON or as ``module.render``'s table.
    """
    for path, suffixes, option in ((csv_file, (".csv",), "--csv"),
                                   (plot_file, (".png", ".svg"), "--plot")):
        if path is not None:
            check_output(path, suffixes, option)
    with cluster(scheduler) as client, user_errors(), progress(units, label) as bar:
        data, rows = work(client, bar.advance)
    if csv_file is not None:
        names = columns or (list(rows[0]) if rows else ["scene"])
        with writing(csv_file, "--csv"):
            report.write_csv(csv_file, names, report.dict_rows(rows or [], names))
    if plot_file is not None:
        with writing(plot_file, "--plot"):
            plot(data, rows, plot_file)
    if as_json:
        emit_json(data)
    else:
        module.render(data, wide_console())
    for written in (csv_file, plot_file):
        if written is not None:
            typer.echo(f"wrote {written}", err=True)


@bench_app.command("speed")
def bench_speed_command(
    n: Count = 200,
    seed: Seed = 0,
    batch: int = typer.Option(10_000, "--batch", min=1, help="Scenes for plan_many."),
    as_json: Json = False,
):
    """Pure Python vs NumPy reference vs compiled kernel, side by side, in one process."""
    from pfnav.bench import speed

    run_bench(speed, lambda _, advance: (speed.run(n=n, seed=seed, batch=batch,
                                                   progress=advance), None),
              units=speed.units(n), label="bench speed", as_json=as_json)


@bench_app.command("navigator")
def bench_navigator_command(
    n: Count = 200,
    seed: Seed = 3,
    calls: int = typer.Option(5000, "--calls", min=1, help="Navigator.step calls timed."),
    as_json: Json = False,
):
    """Navigator.step's cost a call, and the closed loop on random scenes."""
    from pfnav.bench import navigator

    run_bench(navigator, lambda _, advance: (navigator.run(n=n, seed=seed, calls=calls), None),
              units=None, label="bench navigator", as_json=as_json)


@bench_app.command("motion")
def bench_motion_command(
    n: Count = 100,
    seed: Seed = 0,
    as_json: Json = False,
    csv_file: Csv = None,
    plot_file: Plot = None,
    jobs: Jobs = 1,
    scheduler: Scheduler = None,
):
    """The Navigator among moving robots, to a rolling ball: the paper, prediction, approach."""
    from pfnav.bench import motion

    def work(client, advance):
        rows = motion.run_motion(n, seed, jobs=jobs, scheduler=client, progress=advance)
        return motion.summarise(rows, list(motion.NAVIGATORS), n=n, seed=seed), rows

    def plot(summary, rows, path):
        from pfnav.viz.motion import plot_motion

        plot_motion(summary, rows, path)

    run_bench(motion, work, units=n, label="scenes", as_json=as_json, scheduler=scheduler,
              csv_file=csv_file, plot_file=plot_file, plot=plot)


@bench_app.command("match")
def bench_match_command(
    n: Count = 20,
    seed: Seed = 0,
    seconds: Seconds = 60.0,
    blue: Blue = "pfnav",
    yellow: Yellow = "chaser",
    jobs: Jobs = 1,
    scheduler: Scheduler = None,
    noise: Noise = 0.0,
    delay: Delay = 0,
    as_json: Json = False,
):
    """N seeded matches between two strategies, ends swapped in half of them."""
    from pfnav.bench import match

    _soccer_bench(match, match.run_matches, "matches", n, seed, seconds, blue, yellow,
                  jobs, scheduler, as_json, noise, delay, units=n)


def _soccer_bench(module, run, key: str, n: int, seed: int, seconds: float, blue: str,
                  yellow: str, jobs: int, scheduler: Optional[str], as_json: bool,
                  noise: float, delay: int, *, units: int) -> None:
    """A soccer benchmark: the options checked as a match's (one line, exit 2) before
    ``run_bench`` plays them; its report is ``module``'s summary with the rows under
    ``key``."""
    from pfnav.soccercli import match_config

    camera = {"noise_m": noise, "delay_ticks": delay}
    with user_errors():
        match_config(seconds=seconds, seed=seed, blue=blue, yellow=yellow, **camera)

    def work(client, advance):
        rows = run(n, seed, seconds, blue, yellow, jobs=jobs, scheduler=client,
                   progress=advance, **camera)
        summary = module.summarise(rows, a=blue, b=yellow, n=n, seed=seed, seconds=seconds,
                                   **camera)
        return {**summary, key: rows}, None

    run_bench(module, work, units=units, label=key, as_json=as_json, scheduler=scheduler)


@bench_app.command("restarts")
def bench_restarts_command(
    n: Count = 200,
    seed: Seed = 0,
    seconds: Seconds = 10.0,
    blue: Blue = "pfnav",
    yellow: Yellow = "chaser",
    jobs: Jobs = 1,
    scheduler: Scheduler = None,
    noise: Noise = 0.0,
    delay: Delay = 0,
    as_json: Json = False,
):
    """Who scores first after each kind of restart (kick-offs, free balls, penalty kicks,
    goal kicks): set plays.

    Each is played --seconds at most: it ends at its first goal."""
    from pfnav.bench import restarts

    _soccer_bench(restarts, restarts.run_restarts, "restarts", n, seed, seconds, blue,
                  yellow, jobs, scheduler, as_json, noise, delay,
                  units=n * len(restarts.KINDS))


@bench_app.command("targets")
def bench_targets_command(
    n: Count = 200,
    seed: Seed = 0,
    seconds: Seconds = 60.0,
    blue: Blue = "pfnav",
    jobs: Jobs = 1,
    scheduler: Scheduler = None,
    as_json: Json = False,
):
    """Issue 30's targets for the team: N matches of each pairing (v chaser, v univector,
    v itself), every target met or missed, in one table.

    The wins, the goal differences, the conduct (touches caused away from the ball, fouls
    committed) and the real-time factor, each with its threshold; --blue is the team under
    test (A)."""
    from pfnav.bench import targets
    from pfnav.soccercli import match_config

    team = blue
    if n < 2:  # one match's "interval" is its value alone: v itself would be judged on it
        raise fail(f"--n: at least 2 for the targets (an interval needs two matches; got {n})")
    with user_errors():
        match_config(seconds=seconds, seed=seed, blue=team)

    def work(client, advance):
        rows = targets.run_targets(n, seed, seconds, team, jobs=jobs, scheduler=client,
                                   progress=advance)
        summary = targets.summarise(rows, team=team, n=n, seed=seed, seconds=seconds)
        return {**summary, "matches": rows}, None

    run_bench(targets, work, units=n * len(targets.OPPONENTS), label="matches",
              as_json=as_json, scheduler=scheduler)


@bench_app.command("envs")
def bench_envs_command(
    episodes: int = typer.Option(50, "--episodes", min=1, help="Episodes a policy."),
    vector_steps: int = typer.Option(
        200, "--vector-steps", min=0, max=100_000,
        help="Steps a round of 8 environments, sync and async, for the steps a second "
             "(one environment: 8 times as many); 0: none."),
    seed: Seed = 0,
    as_json: Json = False,
):
    """The Gymnasium environments' baselines against random actions, and steps a second.

    The baselines (pfnav's Navigator, the pfnav strategy) and random actions: mean return
    over seeded episodes; the steps a second of one environment and of 8 vectorised
    (gymnasium.make_vec, sync and async)."""
    from pfnav.bench import envs as table

    try:
        from pfnav.envs import MatchEnv, NavigatorPolicy, ReachEnv, RolesPolicy, evaluate
    except ImportError as exc:  # gymnasium is an extra
        raise fail(f"the environments need gymnasium: pip install \".[envs]\" ({exc})") from None

    def work(_, advance):
        rows = []
        for name, env, policy in (("pfnav/Reach-v0", ReachEnv(), NavigatorPolicy()),
                                  ("pfnav/Match-v0", MatchEnv(), RolesPolicy())):
            for label, pol in (("baseline", policy), ("random", None)):
                rows.append({"env": name, "policy": label,
                             **evaluate(env, pol, episodes, seed)})
                advance(1)
        data = {"episodes": episodes, "seed": seed, "rows": rows}
        if vector_steps:
            from pfnav.envs import vector

            data["vector"] = vector.measure(("pfnav/Reach-v0", "pfnav/Match-v0"),
                                            vector_steps, seed, progress=lambda: advance(1))
        return data, None

    run_bench(table, work, units=4 + (6 * 3 if vector_steps else 0), label="runs",
              as_json=as_json)


@bench_app.command("vss")
def bench_vss_command(
    seconds: Seconds = 20.0,
    seed: Seed = 0,
    as_json: Json = False,
):
    """The FIRASim client's latency, through real sockets on 127.0.0.1 against the fake
    simulator, and that match beside the same match in-process.

    --seconds is the match time played through the sockets (0.1 to 600)."""
    if not 0.1 <= seconds <= 600.0:
        raise fail(f"--seconds: expected a number of seconds from 0.1 to 600 (got {seconds})")
    try:
        from pfnav.bench import vss
    except ImportError as exc:  # protobuf is an extra
        raise fail(f"the protocol needs protobuf: pip install \".[vss]\" ({exc})") from None
    run_bench(vss, lambda _, advance: (vss.run(seconds=seconds, seed=seed), None),
              units=None, label="bench vss", as_json=as_json)


@bench_app.command("scale")
def bench_scale_command(
    n: Count = 400,
    seed: Seed = 0,
    chunk: int = typer.Option(25, "--chunk", min=1, help="Scenes a task."),
    as_json: Json = False,
):
    """Scenes a second in this process, on 2 local processes and on Dask (1 and 2
    workers), the same results each way, and Dask's overhead per task."""
    try:
        from pfnav.bench import scale
    except ImportError as exc:
        raise fail(f'the scale benchmark needs dask.distributed: pip install ".[tune]" '
                   f"({exc})") from None
    run_bench(scale, lambda _, advance: (scale.run(n=n, seed=seed, chunk=chunk,
                                                   progress=advance), None),
              units=scale.units(n), label="scenes", as_json=as_json)


@bench_app.command("quality")
def bench_quality_command(
    n: Count = 100,
    seed: Seed = 0,
    methods: Optional[str] = typer.Option(None, "--methods", help="Comma-separated method "
                                          "names (see `pfnav methods`); default: all."),
    as_json: Json = False,
    csv_file: Csv = None,
    plot_file: Plot = None,
    jobs: Jobs = 1,
    scheduler: Scheduler = None,
    family: str = typer.Option("soccer", "--scenes", help="Scene family: soccer (random "
                               "soccer scenes) or a trap: barrier, u, gap-wall, near-ball."),
    sets: Sets = None,
):
    """Every method on the same random soccer scenes: success, path quality, time."""
    from pfnav.bench import quality
    from pfnav.planners.registry import METHODS

    if family not in quality.FAMILIES:
        raise fail(f"--scenes: unknown scene family '{family}'; "
                   f"{suggest(family, quality.FAMILIES)}allowed: {', '.join(quality.FAMILIES)}")
    overrides = overrides_from(sets or [])
    with user_errors():
        names = quality.check_methods(methods.split(",") if methods else list(METHODS))
        quality.scenes(1, seed, family, overrides)  # a bad --set is refused before any work

    def work(client, advance):
        chunk = max(1, n // 40)  # a task a fortieth of the scenes on Dask; one here
        rows = quality.run_quality(n, seed, names, jobs=jobs, family=family,
                                   overrides=overrides, scheduler=client,
                                   chunk=1 if client is None else chunk, progress=advance)
        return quality.summarise(rows, names, n=n, seed=seed, family=family), rows

    def plot(summary, rows, path):
        from pfnav.viz.quality import plot_quality

        plot_quality(summary, rows, path)

    run_bench(quality, work, units=n, label="scenes", as_json=as_json, scheduler=scheduler,
              csv_file=csv_file, plot_file=plot_file, columns=quality.COLUMNS, plot=plot)
