"""The options many commands share, each declared once: its names, one help text and one
range, as ``Annotated`` types (typer's way): ``def command(seed: Seed = 0, as_json: Json =
False)``. A command gives only its default; what the option means and allows is here.

An option two commands take is declared here and nowhere else (tests/test_cli.py walks
every command's parameters: a long name has one help text and one range). Where one
option has a default of None in one command and a number in another, both types share
one ``typer.Option`` (typer copies it per parameter). A range the library checks (a
match's seconds and camera, simulate's rate) is left to the library: its message names
the option and says what is allowed.
"""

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
Csv = Annotated[Optional[Path], typer.Option("--csv", help="Write every row as CSV.")]
Plot = Annotated[Optional[Path], typer.Option("--plot", help="Draw the result (PNG or SVG).")]
Gif = Annotated[Optional[Path], typer.Option("--gif", help="Draw it as a GIF.")]
#: (Required where the command gives no default; its file types are the command's.)
Out = Annotated[Path, typer.Option(
    "-o", "--out", help="What to write: the file or folder the command's line names.")]

# --- a scenario and its plan -----------------------------------------------------------
Scenario = Annotated[str, typer.Argument(
    help="A built-in name (see `pfnav scenarios`) or a YAML / TOML / JSON file.")]
_METHOD = typer.Option(
    "--method", help="The planning method (see `pfnav methods`; default: the scenario's); "
    "tune's: its sampler, nsga2 or tpe.")
Method = Annotated[Optional[str], _METHOD]
Sampler = Annotated[str, _METHOD]
Engine = Annotated[str, typer.Option("--engine", help="auto, kernel or reference.")]
Sets = Annotated[Optional[list[str]], typer.Option(
    "--set", help="KEY=VALUE: change a scenario key (of every scene) for this run (d0=0.2, "
    "max_steps=5000, goal=[0.5,0.5]); repeatable.")]

# --- time and the camera ---------------------------------------------------------------
_SECONDS = typer.Option(
    "--seconds", help="How long (s): a match, a run, a restart at most or an animation "
    "(the command's line says which).")
Seconds = Annotated[float, _SECONDS]
MaybeSeconds = Annotated[Optional[float], _SECONDS]
_RATE = typer.Option(
    "--rate", help="Camera frames a second (Hz), 1 to 10,000 (the league's: 60); "
    "simulate's default: the scenario's sim.rate_hz.")
Rate = Annotated[float, _RATE]
MaybeRate = Annotated[Optional[float], _RATE]
Noise = Annotated[float, typer.Option("--noise", help="The camera's noise on positions (m).")]
Delay = Annotated[int, typer.Option("--delay", help="The camera's delay (frames).")]

# --- the match -------------------------------------------------------------------------
Blue = Annotated[str, typer.Option(
    "--blue", help="Blue's strategy (a benchmark's strategy A; ends swapped in half of "
    "them): a registered name (pfnav, chaser) or module:Class.")]
Yellow = Annotated[str, typer.Option(
    "--yellow", help="Yellow's strategy (a benchmark's strategy B): a registered name or "
    "module:Class.")]
Vision = Annotated[str, typer.Option(
    "--vision", help="The vision packets' HOST:PORT: where vss listens and fake-sim sends "
    "(FIRASim's default is a multicast group: point it at 127.0.0.1).")]
Commands = Annotated[str, typer.Option(
    "--commands", help="The wheel commands' HOST:PORT: where vss sends and fake-sim "
    "listens (FIRASim's default).")]
Realtime = Annotated[bool, typer.Option(
    "--realtime", help="Pace the frames at the simulator's rate against the wall clock (at "
    "60 Hz a frame every 1/60 s, on absolute deadlines: no drift), as FIRASim does for "
    "teams that take their time step from the clock; off, as fast as the client answers.")]
Transition = Annotated[float, typer.Option(
    "--transition", help="With --referee-to: the seconds of frames held under STOP after "
    "each placement before GAME_ON, and under HALT at the end (VSSReferee's transition "
    "time: 4); 0 to 60.")]
Periods = Annotated[int, typer.Option(
    "--periods", help="1, or 2 halves of half --seconds each: the ends change at half time "
    "and the other team kicks off (a league match: --seconds 600 --periods 2).")]
WheelRadius = Annotated[str, typer.Option(
    "--wheel-radius", help="The simulator's wheel radius (m), which wheel commands in "
    "rad/s are over: a number from 0.005 to 0.05, or firasim (0.02, FIRASim's robot) or "
    "rsoccer (0.026).")]
