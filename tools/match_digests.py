"""Seeded matches' digests, to hold a speed change to the bit: each match's record hashed
tick by tick (time, poses, ball, wheel commands, score), with its contacts, goals, fouls,
free balls, distances run and the ball's stuck time.

**What it plays.** For each pairing (``--pair A B``, A blue, as many as given; by default
pfnav against chaser, univector and itself), ``--seeds`` matches of
``--seconds`` each, match i seeded from (``--seed``, i) as ``pfnav bench match`` seeds it,
blue at the left end in the even ones, and every third (i = 2, 5, ...) seen by a late
noisy camera (2 mm, 2 frames late), so that the camera's noise and delay are held too.

**Comparing.** ``--json FILE`` writes the digests (and the arguments); ``--against FILE``
compares with such a file written before, by another checkout (the code before a change):
the matches whose digests differ are named, and the exit code is 1 where any does (0
where all are the same). The arguments must be the same as the file's.

A speed change must leave every digest as it was; a strategy change moves them (and the
pins of ``tests/soccer/test_shape.py``). Run it from the repository root (with pfnav
installed, or ``PYTHONPATH=src``), once in each checkout::

    python tools/match_digests.py --json /tmp/before.json          # the code before
    python tools/match_digests.py --against /tmp/before.json       # the code after
    python tools/match_digests.py --seeds 2 --seconds 5 --pair pfnav chaser

**Cost.** The defaults (10 seeds of 60 s, three pairings: 30 matches) take about 30 s of
one core on the 2-core development machine at a light load.
"""

from __future__ import annotations

import hashlib
import json
import sys
import time
from pathlib import Path

import numpy as np
import toolargs  # beside this script: its folder is first on the path

from pfnav.bench.match import match_seed
from pfnav.errors import PfnavError
from pfnav.soccer.match import MatchConfig, MatchResult, TickRecord, play
from pfnav.soccer.teams import make

#: The pairings played by default (A blue, B yellow).
PAIRINGS = (("pfnav", "chaser"), ("pfnav", "univector"), ("pfnav", "pfnav"))
#: Every third match's camera (m, frames): noisy and late.
LATE_NOISE_M, LATE_TICKS = 0.002, 2


def digest(result: MatchResult) -> str:
    """A match's record and outcome hashed (sha256, the first 16 hex digits)."""
    h = hashlib.sha256()
    t = result.ticks
    assert isinstance(t, TickRecord)  # ``play`` keeps one
    n = len(t)
    for a in (t.times[:n], t.poses[:n], t.balls[:n], t.wheels[:n], t.scores[:n]):
        h.update(np.ascontiguousarray(a).tobytes())
    h.update(repr((result.contacts, result.score, result.goals, result.fouls,
                   result.free_balls, result.distance_m, result.ball_stuck_s)).encode())
    return h.hexdigest()[:16]


def config(a: str, b: str, i: int, seed: int, seconds: float) -> MatchConfig:
    """Match i of the pairing A v B (see the module's docstring)."""
    late = i % 3 == 2
    return MatchConfig(seconds=seconds, seed=match_seed(seed, i), blue=a, yellow=b,
                       blue_left=(i % 2 == 0), noise_m=LATE_NOISE_M if late else 0.0,
                       delay_ticks=LATE_TICKS if late else 0)


def check(pairs) -> list[tuple[str, str]]:
    """The pairings, each strategy made once to check it (a ``PfnavError`` naming it where
    it is not one)."""
    for pair in pairs:
        for spec in pair:
            make(spec, 60.0, option="pair")
    return [(a, b) for a, b in pairs]


def digests(pairs: list[tuple[str, str]], seeds: int, seed: int,
            seconds: float) -> tuple[dict[str, str], dict[str, float]]:
    """Each match's digest, keyed "A v B #i", and each pairing's seconds a match (wall
    clock, the record kept)."""
    out: dict[str, str] = {}
    wall: dict[str, float] = {}
    for a, b in pairs:
        started = time.perf_counter()
        for i in range(seeds):
            out[f"{a} v {b} #{i}"] = digest(play(config(a, b, i, seed, seconds)))
        wall[f"{a} v {b}"] = (time.perf_counter() - started) / seeds
    return out, wall


def compare(mine: dict[str, str], theirs: dict[str, str]) -> list[str]:
    """The matches whose digests differ (or that only one side has), in order."""
    return [k for k in dict.fromkeys([*theirs, *mine]) if mine.get(k) != theirs.get(k)]


def parser() -> toolargs.Parser:
    """The command line."""
    p = toolargs.Parser(prog="match_digests.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--seeds", type=toolargs.whole(1, 10_000), default=10,
                   help="matches a pairing (10)")
    p.add_argument("--seconds", type=toolargs.number(0.1, 3600.0), default=60.0,
                   help="each match's length (60)")
    p.add_argument("--pair", nargs=2, action="append", metavar=("A", "B"), default=None,
                   help="a pairing, A blue; again for more (pfnav against chaser, "
                   "univector and pfnav)")
    p.add_argument("--against", type=Path, default=None, metavar="FILE",
                   help="compare with the digests a run wrote there (--json)")
    p.add_argument("-s", "--seed", type=toolargs.whole(0, 2**32 - 1), default=0,
                   help="the matches' seed (0)")
    p.add_argument("--json", type=toolargs.json_target, default=None, metavar="FILE",
                   help="write the digests as JSON to FILE (- for standard output)")
    return p


def main(argv: list[str] | None = None) -> int:
    """Play, print, write and compare; the exit code."""
    p = parser()
    args = p.parse_args(argv)
    try:
        pairs = check(args.pair or PAIRINGS)
    except PfnavError as e:
        p.error(f"argument --pair: {e}")
    asked = {"seeds": args.seeds, "seconds": args.seconds,
             "pairs": [list(pair) for pair in pairs], "seed": args.seed}
    before = None
    if args.against is not None:
        try:
            before = json.loads(args.against.read_text(encoding="utf-8"))
            if not (isinstance(before, dict) and isinstance(before.get("digests"), dict)):
                raise ValueError("no 'digests' object")
        except (OSError, ValueError) as e:
            p.error(f"argument --against: cannot read {str(args.against)!r} ({e})")
        if before.get("args") != asked:
            p.error(f"argument --against: {str(args.against)!r} was written with "
                    f"{before.get('args')}, not {asked}")
    found, wall = digests(pairs, args.seeds, args.seed, args.seconds)
    if args.json != "-":
        for name, value in found.items():
            print(f"{name:40s} {value}")
    for name, seconds in wall.items():
        print(f"{name}: {seconds:.3f} s a match (the record kept)", file=sys.stderr)
    toolargs.write_json(args.json, {"args": asked, "digests": found, "seconds": wall})
    if before is None:
        return 0
    differ = compare(found, before["digests"])
    for name in differ:
        print(f"differs: {name}: {before['digests'].get(name)} -> {found.get(name)}")
    print(f"{len(found) - len(differ)} of {len(found)} matches the same to the bit")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
