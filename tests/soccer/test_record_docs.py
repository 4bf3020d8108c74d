"""The record format's table (``soccer/record``'s docstring) names every key a record's
lines hold, and only those, so a key added to or dropped from ``write_record`` fails
here until the table says so."""

import json
import re

import pytest

from pfnav.soccer import record
from pfnav.soccer.match import MatchConfig, play
from pfnav.soccer.record import write_record

ROW = re.compile(r"^\|\s*(header|tick|report)\s*\|([^|]+)\|")


def documented() -> dict[str, set[str]]:
    """The keys each line's rows name: backticked, ``.name`` after ``a.b`` read ``a.name``."""
    out: dict[str, set[str]] = {"header": set(), "tick": set(), "report": set()}
    for line in record.__doc__.splitlines():
        m = ROW.match(line)
        if not m:
            continue
        last = ""
        for key in re.findall(r"`([^`]+)`", m[2]):
            if key.startswith("."):
                key = last.rsplit(".", 1)[0] + key
            out[m[1]].add(key)
            last = key
    return out


def keys(mapping: dict, prefix: str = "", nested=("contacts",)) -> set[str]:
    """A line's keys, those of the ``nested`` mappings as ``a.b``."""
    out = set()
    for key, value in mapping.items():
        if key in nested and isinstance(value, dict):
            out |= {f"{prefix}{key}.{k}" for k in value}
        else:
            out.add(prefix + key)
    return out


@pytest.fixture(scope="module")
def lines(tmp_path_factory):
    path = tmp_path_factory.mktemp("rec") / "m.jsonl"
    write_record(play(MatchConfig(seconds=0.5, seed=2, blue="chaser", yellow="chaser")), path)
    return [json.loads(text) for text in path.read_text(encoding="utf-8").splitlines()]


def test_the_record_table_names_every_key_of_the_header_ticks_and_report(lines):
    table = documented()
    assert table["header"] == set(lines[0])
    assert all(table["tick"] == set(line) for line in lines[1:-1])
    assert set(lines[-1]) == {"report"}
    assert table["report"] == keys(lines[-1]["report"])


def test_the_record_table_of_a_tick_matches_its_shapes(lines):
    tick = lines[1]
    assert len(tick["robots"]) == 6 and {len(p) for p in tick["robots"]} == {3}
    assert len(tick["wheels"]) == 6 and {len(w) for w in tick["wheels"]} == {2}
    assert len(tick["ball"]) == 2 and len(tick["score"]) == 2
    doc = record.__doc__
    assert "6 × [x, y, θ]" in doc and "6 × [left, right]" in doc and "[blue, yellow]" in doc
