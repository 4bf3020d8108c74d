"""What the command line prints and writes: tables, CSV rows and JSON, from results.

The CLI parses, calls the library and hands the results here; nothing here plans.
"""

from __future__ import annotations

import csv
import json
import math
from collections import Counter
from collections.abc import Iterable, Iterator, Sequence
from typing import TextIO

from pfnav.files import atomic_text
from pfnav.units import to_degrees

PATH_COLUMNS = ("step", "x_m", "y_m", "theta_deg")
BATCH_COLUMNS = ("scenario", "outcome", "steps", "length_m", "min_clearance_m")


def write_csv(path, header: Sequence[str], rows: Iterable[Sequence]) -> None:
    """A CSV file with ``header`` and ``rows``, written whole or not at all."""
    with atomic_text(path) as fh:
        out = csv.writer(fh)
        out.writerow(header)
        out.writerows(rows)


def path_rows(result) -> Iterator[list]:
    """A plan's path as CSV rows, one at a time: step, x and y (m), θ (degrees)."""
    for i, (x, y, th) in enumerate(result.path):
        yield [i, f"{x:.9g}", f"{y:.9g}", f"{to_degrees(th):.6g}"]


#: Poses turned into JSON at once when a plan is written out.
JSON_CHUNK = 10_000


def write_plan_json(result, out: TextIO) -> None:
    """``result.to_dict()`` as one line of JSON on ``out``, the path streamed a chunk of
    poses at a time: a path of millions of poses never becomes millions of lists.

    The text is what ``json.dumps(result.to_dict())`` gives (the path is its last key).
    """
    head = json.dumps(result.to_dict(include_path=False))
    out.write(head[:-1] + (', "path": [' if len(head) > 2 else '"path": ['))
    path = result.path
    for a in range(0, len(path), JSON_CHUNK):
        chunk = path[a:a + JSON_CHUNK]
        rows = [[float(x), float(y), to_degrees(float(th))] for x, y, th in chunk]
        out.write((", " if a else "") + json.dumps(rows)[1:-1])
    out.write("]}\n")


def write_run_json(run, out: TextIO) -> None:
    """``run.to_dict()`` as one line of JSON on ``out`` (NaN as null), its ticks written
    one at a time: the text is what ``json.dumps(finite(run.to_dict()))`` gives."""
    head = json.dumps(finite(run.to_dict(include_ticks=False)))
    out.write(head[:-1] + ', "per_tick": [')
    for k, tick in enumerate(run.iter_ticks()):
        out.write((", " if k else "") + json.dumps(finite(tick)))
    out.write("]}\n")


def batch_rows(results) -> list[list]:
    """A row per plan: scenario, outcome, steps, length, clearance (empty: none)."""
    return [[r.scenario, r.outcome.value, r.steps, f"{r.length:.9g}",
             "" if r.min_clearance is None else f"{r.min_clearance:.9g}"] for r in results]


def outcome_counts(results) -> dict[str, int]:
    """How many plans ended in each outcome."""
    return dict(Counter(r.outcome.value for r in results))


def batch_json(results) -> dict:
    """The JSON object ``pfnav batch --json`` prints."""
    return {
        "count": len(results),
        "outcomes": outcome_counts(results),
        "results": [r.to_dict(include_path=False) for r in results],
    }


def batch_table(results, title: str):
    """A rich Table of the plans, a row each."""
    from rich.table import Table

    table = Table(title=title)
    for column in ("scenario", "outcome", "steps", "length (m)", "clearance (m)"):
        table.add_column(column, justify="left" if column in ("scenario", "outcome")
                         else "right")
    for r in results:
        clearance = "-" if r.min_clearance is None else f"{r.min_clearance:.4f}"
        table.add_row(r.scenario, r.outcome.value, str(r.steps), f"{r.length:.3f}", clearance)
    return table


def counts_line(results) -> str:
    """``local_minimum: 3, reached: 7``: the outcomes, sorted."""
    return ", ".join(f"{k}: {v}" for k, v in sorted(outcome_counts(results).items()))


def dict_rows(rows: list[dict], columns: Sequence[str]) -> list[list]:
    """Benchmark runs (mappings) as CSV rows in ``columns`` order (None as an empty cell)."""
    return [["" if row[k] is None else row[k] for k in columns] for row in rows]


def finite(x):
    """NaN and infinity as null, all through a JSON-ready value: JSON has no words for them."""
    if isinstance(x, dict):
        return {k: finite(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [finite(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x
