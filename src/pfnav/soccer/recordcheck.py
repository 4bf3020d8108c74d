"""A match record's lines checked against the shape ``soccer/record``'s ``write_record``
writes: the header, each tick's 35 numbers (their types and shapes per tick, their
finiteness a block of ticks at a time) and the report. Each error names the file, the line
and the key.
"""

from __future__ import annotations

from itertools import chain
from pathlib import Path
from typing import Any

import numpy as np

from pfnav.errors import PfnavError, cut

FORMAT = "pfnav-match"
VERSION = 1
#: A tick's time at most (s): a match is an hour at most, its last tick within a tick of it.
MAX_TIME_S = 3601.0
#: A score or a count of contacts at most.
MAX_COUNT = 2**31 - 1
TEAMS = ("blue", "yellow")
DISTANCE_KEYS = tuple(f"{team}{k}" for team in TEAMS for k in range(3))


def _shown(value: object) -> str:
    """A value as an error quotes it (a 400-digit number cut short, controls escaped)."""
    return cut(repr(value), 40)


def _bad(where: str, key: str, what: str, value: object = None, *, got: bool = True):
    return PfnavError(what + (f" (got {_shown(value)})" if got else ""), source=where,
                      key=key)


def _get(mapping: dict, key: str, where: str, path: str):
    if key not in mapping:
        raise PfnavError("missing", source=where, key=path)
    return mapping[key]


def _is_number(v: object) -> bool:
    return type(v) is float or type(v) is int


def _number(mapping: dict, key: str, where: str, prefix: str = "", *, lo: float = 0.0,
            hi: float = 1e9):
    v = _get(mapping, key, where, prefix + key)
    if not _is_number(v) or not lo <= v <= hi:  # a NaN, a 400-digit int: out of bounds
        raise _bad(where, prefix + key, f"expected a number from {lo:g} to {hi:g}", v)
    return v


def _whole(mapping: dict, key: str, where: str, prefix: str = "", *, hi: int = MAX_COUNT):
    v = _get(mapping, key, where, prefix + key)
    if type(v) is not int or not 0 <= v <= hi:  # (not True, not 1.0)
        raise _bad(where, prefix + key, f"expected a whole number from 0 to {hi}", v)
    return v


def _typed(kind: type, expected: str):
    """A reader of one key that must hold a value of ``kind`` (else: ``expected``)."""
    def read(mapping: dict, key: str, where: str, prefix: str = "") -> Any:
        v = _get(mapping, key, where, prefix + key)
        if not isinstance(v, kind):
            raise _bad(where, prefix + key, expected, v)
        return v
    return read


_text = _typed(str, "expected a string")
_flag = _typed(bool, "expected true or false")
_mapping = _typed(dict, "expected a JSON object")
_list = _typed(list, "expected a list")


def _config(line: dict, where: str, prefix: str = "") -> None:
    """The match's config as ``write_record`` and ``MatchResult.report`` write it."""
    for key in ("blue", "yellow"):
        _text(line, key, where, prefix)
    _whole(line, "seed", where, prefix, hi=2**63 - 1)
    _number(line, "seconds", where, prefix, hi=MAX_TIME_S)
    _number(line, "rate_hz", where, prefix, lo=1.0, hi=1e4)
    _number(line, "noise_m", where, prefix, hi=1.0)
    for key in ("delay_ticks", "periods"):
        _whole(line, key, where, prefix, hi=1000)
    _flag(line, "blue_left", where, prefix)


def check_header(line: dict, where: str) -> dict:
    """The header line as ``write_record`` writes it: the format, its version, the config."""
    if line.get("format") != FORMAT:
        raise PfnavError(f"{where}: format: expected '{FORMAT}' (not a pfnav match record)")
    version = line.get("version")
    if type(version) is not int or version != VERSION:  # exactly 1: not true, not 1.0
        raise PfnavError(f"{where}: version: expected {VERSION} (got {_shown(version)})")
    _config(line, where)
    _whole(line, "substeps", where, hi=1000)
    return line


def check_report(rep: object, where: str) -> dict:
    """The report as ``MatchResult.report(timing=False)`` writes it; the contacts' parts
    (blue drove into, yellow, both at fault) and those away from the ball may be missing
    in an older record."""
    if not isinstance(rep, dict):
        raise PfnavError(f"{where}: report: expected a JSON object")
    p = "report."
    _config(rep, where, p)
    score = _mapping(rep, "score", where, p)
    for team in TEAMS:
        _whole(score, team, where, p + "score.")
    for k, goal in enumerate(_list(rep, "goals", where, p)):
        at = f"{p}goals.{k}."
        if not isinstance(goal, dict):
            raise _bad(where, at[:-1], "expected a JSON object", goal)
        _number(goal, "t", where, at, hi=MAX_TIME_S)
        if _get(goal, "team", where, at + "team") not in TEAMS:
            raise _bad(where, at + "team", "expected 'blue' or 'yellow'", goal["team"])
    for k, t in enumerate(_list(rep, "free_balls", where, p)):
        if not _is_number(t) or not 0.0 <= t <= MAX_TIME_S:
            raise _bad(where, f"{p}free_balls.{k}", f"expected a number from 0 to "
                       f"{MAX_TIME_S:g}", t)
    if "fouls" in rep:  # missing in a record from before the league's fouls
        _fouls(rep, where, p)
    contacts = _mapping(rep, "contacts", where, p)
    at = p + "contacts."
    total = _whole(contacts, "total", where, at)
    for key in ("blue_caused", "yellow_caused"):
        _whole(contacts, key, where, at)
    for key in ("blue_per_minute", "yellow_per_minute"):
        _number(contacts, key, where, at, hi=1e12)
    parts = ("blue_drove_into", "yellow_drove_into", "both_at_fault")
    if any(key in contacts for key in parts):
        if sum(_whole(contacts, key, where, at) for key in parts) != total:
            raise PfnavError(f"{where}: {at}total: {total}, but its parts ({', '.join(parts)}) "
                             "add up to " + str(sum(contacts[key] for key in parts)))
    _away(contacts, total, where, at)
    _number(rep, "ball_stuck_s", where, p, hi=MAX_TIME_S)
    distance = _mapping(rep, "distance_m", where, p)
    for key in DISTANCE_KEYS:
        _number(distance, key, where, p + "distance_m.", hi=1e9)
    for key in ("wall_s", "real_time_factor"):
        if key in rep:
            _number(rep, key, where, p, hi=1e12)
    return rep


#: The report's counts of the contacts begun away from the ball (all three, or none in a
#: record from before them).
AWAY_KEYS = ("away_from_ball", "blue_caused_away", "yellow_caused_away")


def _away(contacts: dict, total: int, where: str, at: str) -> None:
    """The contacts away from the ball: none of ``AWAY_KEYS`` (an older record) or all
    three, at most the contacts, and each team's at most the contacts away and at most
    those it caused (a contact both at fault counts for each team, so the two may add up
    to more than the contacts away)."""
    if not any(key in contacts for key in AWAY_KEYS):
        return
    away = _whole(contacts, "away_from_ball", where, at)
    if away > total:
        raise PfnavError(f"{where}: {at}away_from_ball: {away}, more than the {total} "
                         "contacts")
    for key in AWAY_KEYS[1:]:
        mine, caused = _whole(contacts, key, where, at), contacts[key[:-len("_away")]]
        if mine > min(away, caused):
            raise PfnavError(f"{where}: {at}{key}: {mine}, more than the {away} contacts "
                             f"away from the ball or the {caused} the team caused")


#: The fouls a report counts, as ``soccer/referee`` names them (a test holds the two equal).
FOUL_KINDS = ("free-ball", "penalty-kick", "goal-kick")


def _fouls(rep: dict, where: str, p: str) -> None:
    """The report's fouls: each one's time, kind and the team that takes the kick ("" for
    a free ball), their counts by kind and each team's committed, which must agree."""
    counts = dict.fromkeys(FOUL_KINDS, 0)
    taken = {"blue": 0, "yellow": 0}
    for k, foul in enumerate(_list(rep, "fouls", where, p)):
        at = f"{p}fouls.{k}."
        if not isinstance(foul, dict):
            raise _bad(where, at[:-1], "expected a JSON object", foul)
        _number(foul, "t", where, at, hi=MAX_TIME_S)
        kind = _get(foul, "kind", where, at + "kind")
        if kind not in FOUL_KINDS:
            raise _bad(where, at + "kind", "expected one of " + ", ".join(FOUL_KINDS), kind)
        team = _get(foul, "team", where, at + "team")
        if team not in (("",) if kind == "free-ball" else TEAMS):
            raise _bad(where, at + "team", "expected '' for a free ball, 'blue' or 'yellow' "
                       "else", team)
        counts[kind] += 1
        if team:
            taken[team] += 1
    by_kind = _mapping(rep, "fouls_by_kind", where, p)
    for kind in FOUL_KINDS:
        if _whole(by_kind, kind, where, p + "fouls_by_kind.") != counts[kind]:
            raise PfnavError(f"{where}: {p}fouls_by_kind.{kind}: {by_kind[kind]}, but the "
                             f"fouls list {counts[kind]}")
    committed = _mapping(rep, "fouls_committed", where, p)
    for team, other in (("blue", "yellow"), ("yellow", "blue")):
        if _whole(committed, team, where, p + "fouls_committed.") != taken[other]:
            raise PfnavError(f"{where}: {p}fouls_committed.{team}: {committed[team]}, but "
                             f"the fouls list {taken[other]} kicks for {other}")


#: A tick's columns in a block: t, the poses, the ball, the wheels, the score.
_COLUMNS = [("t", 0, 1), ("robots", 1, 19), ("ball", 19, 21), ("wheels", 21, 33),
            ("score", 33, 35)]
_SHAPES = {"t": (1,), "robots": (6, 3), "ball": (2,), "wheels": (6, 2), "score": (2,)}
_NUMBERS = frozenset((float, int))  # not bool: type(True) is bool
_LISTS = frozenset((list,))


def _is_grid(value: object, rows: int, cols: int) -> bool:
    """A list of ``rows`` lists of ``cols`` items (their types are checked with the row's)."""
    return (type(value) is list and len(value) == rows and _LISTS.issuperset(map(type, value))
            and set(map(len, value)) == {cols})


def tick_row(line: dict, where: str) -> list:
    """One tick's 35 numbers, their types and shapes checked (their finiteness is checked
    a block at a time). Per tick, so the checks run in C as much as they can."""
    for key in ("t", "robots", "ball", "wheels", "score"):
        if key not in line:
            raise PfnavError(f"{where}: {key}: missing")
    t = line["t"]
    if not (type(t) is float or type(t) is int) or not 0.0 <= t <= MAX_TIME_S:
        raise PfnavError(f"{where}: t: expected a time in seconds from 0 to {MAX_TIME_S:g} "
                         f"(got {_shown(t)})")
    robots, ball, wheels, score = line["robots"], line["ball"], line["wheels"], line["score"]
    if not (type(score) is list and len(score) == 2
            and all(type(s) is int and 0 <= s <= MAX_COUNT for s in score)):
        raise PfnavError(f"{where}: score: expected 2 whole numbers from 0 to {MAX_COUNT} "
                         f"(got {_shown(score)})")
    if (_is_grid(robots, 6, 3) and _is_grid(wheels, 6, 2) and type(ball) is list
            and len(ball) == 2):
        row = [t, *chain.from_iterable(robots), *ball, *chain.from_iterable(wheels), *score]
        if _NUMBERS.issuperset(map(type, row)):
            return row
    for key, value in (("robots", robots), ("ball", [ball]), ("wheels", wheels)):
        rows, cols = _SHAPES[key] if key != "ball" else (1, 2)
        if not (_is_grid(value, rows, cols)
                and _NUMBERS.issuperset(chain.from_iterable(map(type, v) for v in value))):
            dims = " x ".join(map(str, _SHAPES[key]))
            raise PfnavError(f"{where}: {key}: expected {dims} finite numbers")
    raise AssertionError("a tick's row is checked key by key")  # pragma: no cover


def as_block(rows: list[list], numbers: list[int], path: Path) -> np.ndarray:
    """The rows as a (n, 35) array; a PfnavError naming the line and key of the first
    number that is not finite (NaN, infinity, or an integer too large for a float)."""
    try:
        block = np.array(rows, dtype=np.float64)
    except OverflowError:
        block = np.empty((len(rows), 35))
        for i, row in enumerate(rows):
            block[i] = [float(v) if abs(v) < 1e308 else np.inf for v in row]
    bad = ~np.isfinite(block)
    if bad.any():
        i, col = (int(x) for x in np.argwhere(bad)[0])
        key = next(name for name, a, b in _COLUMNS if a <= col < b)
        dims = " x ".join(map(str, _SHAPES[key]))
        raise PfnavError(f"{path}:{numbers[i]}: {key}: expected {dims} finite numbers")
    return block
