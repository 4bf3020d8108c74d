"""The options many commands share, each declared once: its names, one help text and one
range, as ``Annotated`` types (typer's way): ``def command(seed: Seed = 0, as_json: Json =
False)``. A command gives only its default; what the option means and allows is here."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

#: The most scenes, matches or restarts one command runs, and the most worker processes.
MAX_COUNT, MAX_JOBS = 100_000, 256
#: Seeds are whole numbers from 0 to 2**31 (NumPy's and Optuna's seeds take them all).
MAX_SEED = 2**31

#: Old spellings that still work and are left out of the help: ``--n`` (now -n/--count).
HIDDEN_ALIASES = frozenset({"--n"})

# (Flags are declared with metavar="": Typer would show them as taking a <bool> value.)
Json = Annotated[bool, typer.Option(
    "--json", metavar="",
    help="Print one JSON object, nothing else (progress goes to standard error).")]
Seed = Annotated[int, typer.Option(
    "-s", "--seed", min=0, max=MAX_SEED,
    help="The seed of the scenes, matches or noise: the same seed, the same result.")]
Count = Annotated[int, typer.Option(
    "-n", "--count", "--n", min=1, max=MAX_COUNT,
    help="How many scenes, matches or restarts (the command's line says which).")]
Jobs = Annotated[int, typer.Option(
    "-j", "--jobs", min=1, max=MAX_JOBS, help="Local worker processes (without --scheduler).")]
Scheduler = Annotated[Optional[str], typer.Option(
    "--scheduler", help="A Dask scheduler, tcp://HOST:PORT, to run on (default: here, or "
    "on --jobs local processes).")]
#: (Its range is the match's own: the library checks the seconds with the rest of the match.)
MatchSeconds = Annotated[float, typer.Option("--seconds", help="Length of a match (s).")]
Csv = Annotated[Optional[Path], typer.Option("--csv", help="Write every row as CSV.")]
Plot = Annotated[Optional[Path], typer.Option("--plot", help="Draw the result (PNG or SVG).")]
Gif = Annotated[Optional[Path], typer.Option("--gif", help="Draw it as a GIF.")]
