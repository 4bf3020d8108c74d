"""``pfnav tune``: an Optuna study over a benchmark's parameters. Thin, as ``cli.py``."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Optional

import typer

from pfnav.cliutil import check_output, emit_json, fail, user_errors, wide_console, writing
from pfnav.files import atomic_path
from pfnav.options import MAX_COUNT, Count, Jobs, Json, Plot, Sampler, Scheduler, Seed
from pfnav.progress import progress

#: The command, added to pfnav's own list (cli.py's docstring says how).
tune_app = typer.Typer()


@tune_app.command("tune")
def tune_command(
    bench: str = typer.Option("quality", "--bench", help="quality, motion or match."),
    objectives: str = typer.Option("success,length_ratio", "--objectives",
                                   help="Comma-separated: quality: success, length_ratio, "
                                   "clearance; motion: success, time, collisions; match: "
                                   "goal_difference, touches."),
    trials: int = typer.Option(20, "--trials", help="Trials to run (added to a stored "
                               "study)."),
    n: Count = 100,
    seed: Seed = 0,
    method: Sampler = "nsga2",
    storage: Optional[str] = typer.Option(None, "--storage", help="sqlite:///study.db: "
                                          "resumable."),
    scheduler: Scheduler = None,
    jobs: Jobs = 1,
    check_n: Optional[int] = typer.Option(None, "--check-n", help="Held-out scenes "
                                          "(default: --count)."),
    as_json: Json = False,
    plot_file: Plot = None,
    params_file: Optional[Path] = typer.Option(None, "--params", help="Write the chosen "
                                               "setting as YAML (quality: a params: block "
                                               "a scenario file takes)."),
):
    """Tune a benchmark's parameters (Optuna), report the Pareto front and check it on
    held-out scenes."""
    from pfnav.tune.space import check

    if not 1 <= trials <= 10_000:  # --n, --jobs and --seed: their types' ranges
        raise fail(f"--trials: expected a whole number from 1 to 10000 (got {trials})")
    if check_n is not None and not 1 <= check_n <= MAX_COUNT:
        raise fail(f"--check-n: expected a whole number from 1 to {MAX_COUNT} (got {check_n})")
    if plot_file is not None:
        check_output(plot_file, (".png", ".svg"), "--plot")
    if params_file is not None:
        check_output(params_file, (".yaml", ".yml"), "--params")
    with user_errors():
        names = check(bench, objectives.split(","))
        rep = _study(bench, names, scheduler, trials=trials, n=n, seed=seed, method=method,
                     storage=storage, jobs=jobs, check_n=check_n)
    if as_json:
        emit_json(rep)
    else:
        wide_console().print(front_table(rep))
        typer.echo(params_block(rep))
    if plot_file is not None:
        from pfnav.viz.tune import plot_front

        with writing(plot_file, "--plot"):
            plot_front(rep, plot_file)
        typer.echo(f"wrote {plot_file}", err=True)
    if params_file is not None:
        with writing(params_file, "--params"), atomic_path(params_file) as tmp:
            Path(tmp).write_text(params_block(rep) + "\n", encoding="utf-8")
        typer.echo(f"wrote {params_file}", err=True)


def _study(bench: str, names: list[str], scheduler: Optional[str], *, storage: Optional[str],
           trials: int, **settings) -> dict:
    """The study's report: its storage checked, then run here or on ``scheduler``'s Dask
    cluster, a progress unit a trial and then one a setting checked on the held-out scenes."""
    from pfnav.tune.study import check_storage, run_study

    check_storage(storage)
    client = None
    if scheduler is not None:
        from pfnav.bench.dispatch import connect

        client = connect(scheduler)
    try:
        with progress(trials, "tune") as bar:
            return run_study(bench, names, trials=trials, storage=storage, scheduler=client,
                             progress=bar.advance, more=bar.more, **settings)
    finally:
        if client is not None:
            client.close()


def params_block(rep: dict) -> str:
    """The chosen setting as YAML a scenario file takes: for quality its ``params:`` block;
    for motion the Navigator's settings in its ``navigator:`` section, by group (d0, which
    a scenario sets as Table I's, in ``params:``); for match the strategy's settings."""
    head = (f"# pfnav tune --bench {rep['bench']} --objectives {','.join(rep['objectives'])}"
            f": trial {rep['chosen']['trial']}")
    chosen = rep["chosen"]["params"]
    if rep["bench"] != "motion":
        key = {"quality": "params", "match": "strategy"}[rep["bench"]]
        return "\n".join([head, f"{key}:"] + [f"  {k}: {v:.6g}" for k, v in chosen.items()])
    from pfnav.robot.settings import FLAT

    table_i = {k: v for k, v in chosen.items() if FLAT[k] == ("potential", k)
               and k in ("xi", "eta", "d0")}
    groups: dict[str, list[str]] = {}
    for k, v in chosen.items():
        if k not in table_i:
            group, name = FLAT[k]
            groups.setdefault(group, []).append(f"    {name}: {v:.6g}")
    lines = [head]
    if table_i:
        lines += ["params:"] + [f"  {k}: {v:.6g}" for k, v in table_i.items()]
    lines.append("navigator:")
    for group, rows in groups.items():
        lines += [f"  {group}:"] + rows
    return "\n".join(lines)


def front_table(rep: dict):
    """The front and the defaults, on the tuning scenes and the held-out ones."""
    from rich.table import Table

    def fmt(v):
        return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) \
            else f"{v:.4g}"

    t = Table(title=f"tune {rep['bench']} ({rep['method']}): {rep['trials']} trials on "
                    f"{rep['n']} scenes (seed {rep['seed']}); held out: {rep['held_out_n']} "
                    f"(seed {rep['held_out_seed']})")
    t.add_column("trial")
    names = list(rep["defaults"]["params"])
    for k in names:
        t.add_column(k, justify="right")
    for o in rep["objectives"]:
        t.add_column(f"{o} (tuning)", justify="right")
        t.add_column(f"{o} (held out)", justify="right")
    for row in [rep["defaults"]] + rep["front"]:
        mark = " *" if row is rep["chosen"] else ""
        cells = [str(row["trial"]) + mark] + [fmt(row["params"][k]) for k in names]
        for o in rep["objectives"]:
            cells += [fmt((row["tuning"] or {}).get(o)), fmt(row["held_out"].get(o))]
        t.add_row(*cells)
    return t
