"""The ``pfnav bench`` commands: each runs a benchmark and prints the table it measured."""

from __future__ import annotations

from contextlib import contextmanager
from typing import Optional

import typer

from pfnav import report
from pfnav.cliutil import emit_json, fail, overrides_from, user_errors, wide_console, writing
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
from pfnav.tunecli import check_output

bench_app = typer.Typer(no_args_is_help=True, help="Benchmarks: each prints its measured table.")

# Every command shows a progress bar on standard error where it is a terminal
# (``pfnav.progress``): by the scenes, matches or episodes done where the library counts
# them, a bar of unknown length (elapsed time) where it does not (navigator, vss).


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


# --- speed (issue 4) -------------------------------------------------------------------


@bench_app.command("speed")
def bench_speed_command(
    n: Count = 200,
    seed: Seed = 0,
    batch: int = typer.Option(10_000, "--batch", min=1, help="Scenes for plan_many."),
    as_json: Json = False,
):
    """Pure Python vs NumPy reference vs compiled kernel, side by side, in one process."""
    from pfnav.bench import speed

    data = speed.main(n=n, seed=seed, batch=batch, as_json=as_json)
    if as_json:
        emit_json(data)
    else:
        speed.render(data)


@bench_app.command("navigator")
def bench_navigator_command(
    n: Count = 200,
    seed: Seed = 3,
    calls: int = typer.Option(5000, "--calls", min=1, help="Navigator.step calls timed."),
    as_json: Json = False,
):
    """Navigator.step's cost a call, and the closed loop on random scenes."""
    from pfnav.bench import navigator

    with progress(None, "bench navigator"):
        data = navigator.run(n=n, seed=seed, calls=calls)
    if as_json:
        emit_json(data)
    else:
        navigator.render(data, wide_console())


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

    if csv_file is not None:
        check_output(csv_file, (".csv",), "--csv")
    if plot_file is not None:
        check_output(plot_file, (".png", ".svg"), "--plot")
    with cluster(scheduler) as client, progress(n, "scenes") as bar:
        rows = motion.run_motion(n, seed, jobs=jobs, scheduler=client, progress=bar.advance)
    summary = motion.summarise(rows, list(motion.NAVIGATORS), n=n, seed=seed)
    if csv_file is not None:
        columns = list(rows[0]) if rows else ["scene"]
        with writing(csv_file, "--csv"):
            report.write_csv(csv_file, columns, report.dict_rows(rows, columns))
    if plot_file is not None:
        from pfnav.viz.motion import plot_motion

        with writing(plot_file, "--plot"):
            plot_motion(summary, rows, plot_file)
    if as_json:
        emit_json(summary)
    else:
        wide_console().print(motion.table(summary))
    if plot_file is not None:
        typer.echo(f"wrote {plot_file}", err=True)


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
    """A soccer benchmark's run: the options checked (one line, exit 2), ``run`` here or on
    Dask (a progress bar of its ``units`` rows on a terminal), then ``module``'s summary as
    its table, or as JSON with the rows under ``key``."""
    from pfnav.soccercli import match_config

    camera = {"noise_m": noise, "delay_ticks": delay}
    with user_errors():
        match_config(seconds=seconds, seed=seed, blue=blue, yellow=yellow, **camera)
    with cluster(scheduler) as client, user_errors(), progress(units, key) as bar:
        rows = run(n, seed, seconds, blue, yellow, jobs=jobs, scheduler=client,
                   progress=bar.advance, **camera)
    summary = module.summarise(rows, a=blue, b=yellow, n=n, seed=seed, seconds=seconds,
                               **camera)
    if as_json:
        emit_json({**summary, key: rows})
    else:
        wide_console().print(module.table(summary))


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
    """Who scores first after each kind of restart (kick-offs, free balls): set plays,
    each played --seconds at most (it ends at its first goal)."""
    from pfnav.bench import restarts

    _soccer_bench(restarts, restarts.run_restarts, "restarts", n, seed, seconds, blue,
                  yellow, jobs, scheduler, as_json, noise, delay,
                  units=n * len(restarts.KINDS))


@bench_app.command("envs")
def bench_envs_command(
    episodes: int = typer.Option(50, "--episodes", min=1, help="Episodes a policy."),
    seed: Seed = 0,
    as_json: Json = False,
):
    """The Gymnasium environments' baselines (pfnav's Navigator, the pfnav strategy)
    against random actions: mean return over seeded episodes."""
    try:
        from pfnav.envs import MatchEnv, NavigatorPolicy, ReachEnv, RolesPolicy, evaluate
    except ImportError as exc:  # gymnasium is an extra
        raise fail(f"the environments need gymnasium: pip install \".[envs]\" ({exc})") from None
    rows = []
    with progress(4, "policies") as bar:
        for name, env, policy in (("pfnav/Reach-v0", ReachEnv(), NavigatorPolicy()),
                                  ("pfnav/Match-v0", MatchEnv(), RolesPolicy())):
            for label, pol in (("baseline", policy), ("random", None)):
                rows.append({"env": name, "policy": label,
                             **evaluate(env, pol, episodes, seed)})
                bar.advance()
    if as_json:
        emit_json({"episodes": episodes, "seed": seed, "rows": rows})
        return
    from rich.table import Table

    table = Table(title=f"{episodes} episodes a policy (seeds {seed}-{seed + episodes - 1})")
    for col in ("environment", "policy", "mean return", "stdev", "mean steps", "ends"):
        table.add_column(col, justify="left" if col in ("environment", "policy", "ends")
                         else "right")
    for r in rows:
        table.add_row(r["env"], r["policy"], f"{r['mean_return']:.2f}",
                      f"{r['stdev_return']:.2f}", f"{r['mean_steps']:.0f}",
                      ", ".join(f"{k} {v}" for k, v in sorted(r["ends"].items())))
    wide_console().print(table)


@bench_app.command("vss")
def bench_vss_command(
    seconds: Seconds = 20.0,
    seed: Seed = 0,
    as_json: Json = False,
):
    """The FIRASim client's latency, through real sockets on 127.0.0.1 against the fake
    simulator, and that match beside the same match in-process: --seconds of match time
    (0.1 to 600)."""
    if not 0.1 <= seconds <= 600.0:
        raise fail(f"--seconds: expected a number of seconds from 0.1 to 600 (got {seconds})")
    try:
        from pfnav.bench import vss
    except ImportError as exc:  # protobuf is an extra
        raise fail(f"the protocol needs protobuf: pip install \".[vss]\" ({exc})") from None
    with progress(None, "bench vss"):
        data = vss.run(seconds=seconds, seed=seed)
    if as_json:
        emit_json(data)
        return
    typer.echo(f"{data['frames']} frames through the sockets ({data['replies']} replies, "
               f"{data['waits']} frames without one) in {data['wall_s']:.2f} s")
    typer.echo(f"vision packet in to three commands out: median "
               f"{data['latency_median_ms']:.3f} ms, p99 {data['latency_p99_ms']:.3f} ms, "
               f"max {data['latency_max_ms']:.3f} ms")
    typer.echo(f"score through the sockets {data['score_sockets']}, in-process "
               f"{data['score_in_process']}; positions apart by at most "
               f"{data['drift_1s_m']:.2g} m in the first second, {data['drift_max_m']:.2g} m "
               "in all")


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
    with progress(scale.units(n), "scenes") as bar:
        data = scale.run(n=n, seed=seed, chunk=chunk, progress=bar.advance)
    if as_json:
        emit_json(data)
        return
    from rich.table import Table

    t = Table(title=f"the quality benchmark's work (reference + paper) on {n} scenes, "
                    f"{chunk} a task")
    for col in ("where", "wall", "scenes/s", "× this process"):
        t.add_column(col, justify="left" if col == "where" else "right")
    for r in data["rows"]:
        t.add_row(r["where"], f"{r['wall_s']:.2f} s", f"{r['scenes_per_s']:.1f}",
                  f"{r['speedup']:.2f}")
    wide_console().print(t)
    typer.echo(f"same results each way: {data['same_results']}; Dask 2 workers / 1: "
               f"{data['dask_2_over_1']:.2f}x; Dask overhead "
               f"{data['dask_overhead_ms_per_task']:.2f} ms a task")


# --- bench quality -------------------------------------------------------------------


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
    if csv_file is not None:
        check_output(csv_file, (".csv",), "--csv")
    if plot_file is not None:
        check_output(plot_file, (".png", ".svg"), "--plot")
    chunk = max(1, n // 40)  # a task a fortieth of the scenes on Dask; one here
    with cluster(scheduler) as client, progress(n, "scenes") as bar:
        rows = quality.run_quality(n, seed, names, jobs=jobs, family=family,
                                   overrides=overrides, scheduler=client,
                                   chunk=1 if client is None else chunk,
                                   progress=bar.advance)
    summary = quality.summarise(rows, names, n=n, seed=seed, family=family)
    _quality_out(quality, summary, rows, csv_file, plot_file, as_json)


def _quality_out(quality, summary, rows, csv_file, plot_file, as_json):
    """The quality benchmark's files and table."""
    if csv_file is not None:
        with writing(csv_file, "--csv"):
            report.write_csv(csv_file, quality.COLUMNS,
                             report.dict_rows(rows, quality.COLUMNS))
    if plot_file is not None:
        from pfnav.viz.quality import plot_quality

        with writing(plot_file, "--plot"):
            plot_quality(summary, rows, plot_file)
    if as_json:
        emit_json(summary)
    else:
        wide_console().print(report.quality_table(summary))
    for written in (csv_file, plot_file):
        if written is not None:
            typer.echo(f"wrote {written}", err=True)
