"""What the search scripts in ``tools/`` share: an argument parser whose errors are one line
and exit code 2 (the house rule for bad input), checked number types, a check of the
``--json`` file before a long run starts, and the result written whole (NaN as null).

``tools/`` is not a package and is not installed (``pyproject.toml`` finds packages under
``src/`` only): each script is run as ``python tools/NAME.py`` from the repository root, its
folder first on the path, so that it imports this module by its name.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import NoReturn

from pfnav.files import atomic_path
from pfnav.options import MAX_JOBS, MAX_SEED
from pfnav.report import finite

#: The exit code for bad input, as pfnav's commands give it.
EXIT_BAD_INPUT = 2


class Parser(argparse.ArgumentParser):
    """An ``argparse`` parser whose error is one line, ``PROG: error: ...``, and exit code
    2 (argparse's own prints its usage first)."""

    def error(self, message: str) -> NoReturn:
        """One line on standard error, then exit code 2."""
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        sys.exit(EXIT_BAD_INPUT)


def whole(low: int, high: int) -> Callable[[str], int]:
    """An argparse type: a whole number from ``low`` to ``high``."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            value = low - 1
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(
                f"expected a whole number from {low} to {high} (got {text!r})")
        return value
    return parse


def number(low: float, high: float) -> Callable[[str], float]:
    """An argparse type: a finite number from ``low`` to ``high``."""
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not (math.isfinite(value) and low <= value <= high):
            raise argparse.ArgumentTypeError(
                f"expected a number from {low:g} to {high:g} (got {text!r})")
        return value
    return parse


def add_common(p: argparse.ArgumentParser, seed: int, seed_help: str) -> None:
    """The options every search takes, with pfnav's own ranges (``pfnav.options``): -s/--seed
    (``seed`` its default), -j/--jobs and --json FILE."""
    p.add_argument("-s", "--seed", type=whole(0, MAX_SEED), default=seed,
                   help=f"{seed_help} ({seed})")
    p.add_argument("-j", "--jobs", type=whole(1, MAX_JOBS), default=1,
                   help="local processes (1)")
    p.add_argument("--json", type=json_target, default=None, metavar="FILE",
                   help="write the result as JSON to FILE (- for standard output)")


def json_target(text: str) -> str:
    """An argparse type: ``-`` (standard output) or a ``.json`` file in a folder that
    exists and can be written, checked before the search runs, not after it."""
    if text == "-":
        return text
    path = Path(text)
    if path.suffix != ".json":
        raise argparse.ArgumentTypeError(f"expected a .json file or - (got {text!r})")
    parent = path.parent if str(path.parent) else Path(".")
    if path.is_dir() or not parent.is_dir() or not os.access(parent, os.W_OK):
        raise argparse.ArgumentTypeError(f"cannot write {text!r}: expected a file in a "
                                         "folder that exists and can be written")
    return text


def write_json(target: str | None, result: dict) -> None:
    """The result as one JSON object (NaN and infinity as null) to ``target``: ``-`` for
    standard output, else the file, written whole or not at all; nothing for None."""
    if target is None:
        return
    text = json.dumps(finite(result), allow_nan=False, indent=1) + "\n"
    if target == "-":
        sys.stdout.write(text)
        return
    with atomic_path(target) as tmp:
        Path(tmp).write_text(text, encoding="utf-8")
    print(f"wrote {target}", file=sys.stderr)
