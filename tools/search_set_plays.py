"""The search that found the set plays (``KICK_OFF_PLAY``, ``FREE_BALL_PLAY`` in
``pfnav.soccer.roles``), written again so that it can be re-run after the physics or the
strategy changes.

**What it searches.** A set play is a script of (left, right) wheel speeds (m/s), each pair
held for so many ticks at 60 Hz, run open loop by the robot beside the ball at a restart,
then open play. Searched here: random two-phase scripts, a first pair held 5–30 ticks and a
second held 0–30 (0: a one-phase script), each wheel drawn uniformly within the robot's top
speed (±1.2 m/s) on a 0.05 m/s grid, for the two restarts the strategy has a play for:

- ``kickoff``: pfnav's own kick-off (``bench restarts``' "A's kick-off");
- ``free_ball``: a free ball in pfnav's half (``bench restarts``' "free ball in A's half"),
  the script written for the mark on the robot's left and mirrored (the wheels swapped) on
  its right, as ``Roles`` plays it; the restarts take the two marks by turns.

A candidate is tried on a constructed strategy, without changing the package: ``Roles``'s
public attributes ``kick_off_play``, ``free_ball_play`` and ``free_ball_mirrored`` (one
command a tick) are set on the blue team that ``soccer.match.Game`` made.

**Objective.** Each script is played on ``--restarts`` restarts against ``--opponent``
(``chaser``), each ``--seconds`` long (10) or to its first goal, the restarts
``bench restarts`` plays (restart i seeded from (seed, kind, i) alone: the referee's
places, jittered as a match jitters them, pfnav at the left end in every other one). Its
score is first goals for less first goals against, less ``--touch-cost`` for each touch
pfnav's robots drove into (0 by default), a restart. The best ``--top`` (5), the shipped
play and open play (no script) are then played on ``--fresh`` restarts of another seed
(the seed plus 1,000,003, as ``pfnav tune`` holds its scenes out); the best of the
candidates there is **cut short**: its tail trimmed by ``--cut-step`` ticks (5) at a
time, each trim scored on the same fresh restarts, for as long as the score does not
drop (the scripts as first found ran on into the opponent's kicker: "How they were
found" in docs/notes/set-plays.md). The shipped plays were found with 40 scripts, 200
restarts, the best five on 600 fresh ones, then cut by hand where their touches began.

**Output.** A table for each play: the best candidates, the shipped constant and open
play, each on the search's restarts and on the fresh ones, and the cut script, with the
line to paste into ``soccer/roles.py``; ``--json FILE`` (or ``-``) writes every
candidate's scores, the cut's steps and the arguments.

**Cost.** Measured on this machine (2 cores shared by others, load 3 to 5): a run of 2
scripts on 20 restarts, the best on 20 fresh ones, both plays (320 restarts of 10 s at
most, one cut step each), took 41 s of one core: 0.13 s a restart (many end at an early
goal). Extrapolated: a full run with the defaults plays, for each play, 42 × 200 + 7 × 600
restarts and 600 more a cut step (1 to 3 steps), about 14,000, so both plays take about
an hour on one core and half an hour with ``--jobs 2`` on two free cores.

Run it from the repository root (with pfnav installed, or ``PYTHONPATH=src``)::

    python tools/search_set_plays.py                        # both plays, the full search
    python tools/search_set_plays.py --play kickoff --seed 0 --jobs 2 --json kickoff.json
    python tools/search_set_plays.py --budget 2 --restarts 4 --fresh 4 --top 1 --seconds 2
"""

from __future__ import annotations

import argparse
import random
import sys
import time
from collections.abc import Sequence

import toolargs  # beside this script: its folder is first on the path

from pfnav.bench.dispatch import run_chunks
from pfnav.bench.restarts import KINDS, places
from pfnav.errors import PfnavError
from pfnav.robot.drive import DiffDrive
from pfnav.soccer.match import Game, MatchConfig
from pfnav.soccer.referee import GOAL_LEFT, GOAL_RIGHT
from pfnav.soccer.roles import FREE_BALL_PLAY, KICK_OFF_PLAY
from pfnav.soccer.teams import make

Phase = tuple[float, float, int]
Script = tuple[Phase, ...]

#: Each play: the ``bench restarts`` kind it is run at, and the shipped constant's name
#: and value.
PLAYS: dict[str, tuple[int, str, Script]] = {
    "kickoff": (0, "KICK_OFF_PLAY", KICK_OFF_PLAY),
    "free_ball": (2, "FREE_BALL_PLAY", FREE_BALL_PLAY),
}
#: The fresh restarts' seed is the search's plus this (``pfnav tune``'s held-out offset).
FRESH = 1_000_003
#: The candidates' ranges: the first phase's and the second's ticks, the wheels' grid (m/s).
FIRST_TICKS, SECOND_TICKS, GRID = (5, 30), (0, 30), 0.05
#: The strategy searched for, and the rate the plays are written at (Hz).
STRATEGY, RATE_HZ = "pfnav", 60.0


def per_tick(script: Script, rate_hz: float = RATE_HZ) -> list[tuple[float, float]]:
    """A script as one (left, right) command a tick, the way ``Roles`` expands its plays
    (each phase's ticks at 60 Hz scaled to the rate, at least one)."""
    return [(left, right) for left, right, n in script
            for _ in range(max(1, int(round(n * rate_hz / 60.0))))]


def set_script(team, play: str, script: Script) -> None:
    """Give a constructed ``Roles`` (``team``) ``script`` as its ``play`` (``kickoff`` or
    ``free_ball``, mirrored on the right-hand mark), through its public attributes."""
    commands = per_tick(script)
    if play == "kickoff":
        team.kick_off_play = commands
    else:
        team.free_ball_play = commands
        team.free_ball_mirrored = [(right, left) for left, right in commands]


def restart(task) -> dict:
    """One restart: ``task`` = (play, script, index, seed, seconds, opponent). Who scored
    first (``A``, pfnav; ``B``; or None) and the touches pfnav's robots drove into."""
    play, script, i, seed, seconds, opponent = task
    poses, ball, a_left = places(PLAYS[play][0], i, seed)
    game = Game(MatchConfig(seconds=seconds, seed=seed, blue=STRATEGY, yellow=opponent,
                            blue_left=a_left), start=(poses, ball))
    set_script(game.teams[0], play, script)
    first = None
    for _ in range(game.config.ticks):
        call = game.tick()
        if call in (GOAL_LEFT, GOAL_RIGHT):
            first = "A" if (call == GOAL_RIGHT) == a_left else "B"
            break
    return {"first": first, "touches": game.result().caused(0)}


def restart_chunk(tasks: list) -> list[dict]:
    """``restart`` over a chunk (what one worker does)."""
    return [restart(t) for t in tasks]


def evaluate(scripts: Sequence[Script], play: str, n: int, seed: int, args) -> list[dict]:
    """Each script's scores on restarts 0 … n − 1 of ``seed``: first goals for and against,
    touches, (for − against) a restart and the score (less ``touch_cost`` a touch)."""
    tasks = [(play, s, i, seed, args.seconds, args.opponent) for s in scripts
             for i in range(n)]
    rows = run_chunks(restart_chunk, tasks, chunk=10, jobs=args.jobs)
    out = []
    for k, script in enumerate(scripts):
        mine = rows[k * n:(k + 1) * n]
        a = sum(r["first"] == "A" for r in mine)
        b = sum(r["first"] == "B" for r in mine)
        touches = sum(r["touches"] for r in mine)
        out.append({"script": [list(p) for p in script], "restarts": n, "seed": seed,
                    "a_first": a, "b_first": b, "touches": touches, "net": (a - b) / n,
                    "score": (a - b - args.touch_cost * touches) / n})
    return out


def random_script(rng: random.Random, top: float) -> Script:
    """A random two-phase script: each wheel within ±``top`` on the grid, the first phase
    held FIRST_TICKS, the second SECOND_TICKS (none where 0)."""
    steps = int(round(top / GRID))

    def wheel() -> float:
        return round(rng.randint(-steps, steps) * GRID, 2)

    first = (wheel(), wheel(), rng.randint(*FIRST_TICKS))
    second = (wheel(), wheel(), rng.randint(*SECOND_TICKS))
    return (first, second) if second[2] > 0 else (first,)


def trimmed(script: Script, ticks: int) -> Script | None:
    """``script`` with its last ``ticks`` ticks cut off (phases that run out dropped), or
    None where less than a tick would be left."""
    phases = list(script)
    left = ticks
    while phases and left > 0:
        a, b, n = phases.pop()
        if n > left:
            phases.append((a, b, n - left))
        left -= n
    return tuple(phases) or None


def as_script(row: dict) -> Script:
    """A row's script back as a tuple."""
    return tuple((float(a), float(b), int(n)) for a, b, n in row["script"])


def cut_short(best: dict, play: str, args) -> list[dict]:
    """The cut: ``best`` (scored on the fresh restarts) trimmed by ``cut_step`` ticks at a
    time while the score does not drop; each step's row, ``kept`` where it was taken."""
    steps = [dict(best, trimmed=0, kept=True)]
    current, score, cut = as_script(best), best["score"], 0
    while True:
        shorter = trimmed(current, args.cut_step)
        if shorter is None:
            return steps
        cut += args.cut_step
        row = evaluate([shorter], play, args.fresh, args.seed + FRESH, args)[0]
        row.update(trimmed=cut, kept=row["score"] >= score)
        steps.append(row)
        if not row["kept"]:
            return steps
        current, score = shorter, row["score"]


def search(play: str, args, log) -> dict:
    """One play's search: the candidates, the best on fresh restarts, the cut."""
    rng = random.Random(2 * args.seed + list(PLAYS).index(play))
    top_speed = DiffDrive().max_speed
    candidates = [random_script(rng, top_speed) for _ in range(args.budget)]
    shipped, open_play = PLAYS[play][2], ()
    started = time.perf_counter()
    scored = evaluate([*candidates, shipped, open_play], play, args.restarts, args.seed, args)
    log(f"{play}: {len(candidates)} scripts and the shipped play and open play on "
        f"{args.restarts} restarts: {time.perf_counter() - started:.1f} s")
    ranked = sorted(range(len(candidates)), key=lambda k: -scored[k]["score"])
    top = [candidates[k] for k in ranked[:args.top]]
    started = time.perf_counter()
    fresh = evaluate([*top, shipped, open_play], play, args.fresh, args.seed + FRESH, args)
    log(f"{play}: the best {len(top)}, the shipped play and open play on {args.fresh} fresh "
        f"restarts: {time.perf_counter() - started:.1f} s")
    best = max(fresh[:len(top)], key=lambda r: r["score"])
    started = time.perf_counter()
    cut = cut_short(best, play, args)
    log(f"{play}: cut in {len(cut) - 1} steps: {time.perf_counter() - started:.1f} s")
    found = [r for r in cut if r["kept"]][-1]
    return {"play": play, "constant": PLAYS[play][1], "kind": KINDS[PLAYS[play][0]],
            "candidates": scored[:len(candidates)],
            "top": [dict(scored[k], fresh=f) for k, f in zip(ranked[:args.top], fresh)],
            "shipped": dict(scored[-2], fresh=fresh[-2]),
            "open_play": dict(scored[-1], fresh=fresh[-1]),
            "cut": cut, "found": found}


def show(script) -> str:
    """A script as the constant is written in ``soccer/roles.py``."""
    if not script:
        return "()"
    inner = ", ".join(f"({float(a)!r}, {float(b)!r}, {int(n)})" for a, b, n in script)
    return f"({inner}{',' if len(script) == 1 else ''})"


def table(result: dict):
    """A rich Table of one play's search."""
    from rich.table import Table

    def cells(row: dict | None) -> list[str]:
        if row is None:
            return ["-", "-", "-"]
        return [f"{row['a_first']} : {row['b_first']}", f"{row['score']:+.3f}",
                f"{row['touches'] / row['restarts']:.2f}"]

    first = result["candidates"][0] if result["candidates"] else None
    n, m = (first or result["shipped"])["restarts"], result["shipped"]["fresh"]["restarts"]
    t = Table(title=f"set play '{result['play']}' ({result['kind']}): {len(result['candidates'])}"
                    f" scripts on {n} restarts, the best on {m} fresh ones")
    for col in ("", "script", "search: A : B first", "score", "touches a restart",
                "fresh: A : B first", "score", "touches a restart"):
        t.add_column(col, justify="left" if col in ("", "script") else "right")
    for k, row in enumerate(result["top"], 1):
        t.add_row(f"#{k}", show(row["script"]), *cells(row), *cells(row["fresh"]))
    t.add_row(f"shipped {result['constant']}", show(result["shipped"]["script"]),
              *cells(result["shipped"]), *cells(result["shipped"]["fresh"]))
    t.add_row("open play", "()", *cells(result["open_play"]),
              *cells(result["open_play"]["fresh"]))
    found = result["found"]
    t.add_row(f"found: the best, cut by {found['trimmed']} ticks", show(found["script"]),
              *cells(None), *cells(found))
    return t


def parser() -> toolargs.Parser:
    """The command line."""
    p = toolargs.Parser(prog="search_set_plays", description=__doc__.split("\n\n")[0],
                        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--play", choices=("kickoff", "free_ball", "both"), default="both",
                   help="which set play to search (default both)")
    p.add_argument("-n", "--budget", type=toolargs.whole(1, 10_000), default=40,
                   help="random scripts a play (40)")
    p.add_argument("--restarts", type=toolargs.whole(1, 100_000), default=200,
                   help="restarts each script is scored on (200)")
    p.add_argument("--fresh", type=toolargs.whole(1, 100_000), default=600,
                   help="fresh restarts the best, the shipped play and the cut are scored on "
                        "(600)")
    p.add_argument("--top", type=toolargs.whole(1, 1_000), default=5,
                   help="the best scripts scored again on the fresh restarts (5)")
    p.add_argument("--seconds", type=toolargs.number(0.1, 60.0), default=10.0,
                   help="a restart's length at most, s (10)")
    p.add_argument("--cut-step", type=toolargs.whole(1, 60), default=5,
                   help="ticks trimmed off the tail a step (5)")
    p.add_argument("--touch-cost", type=toolargs.number(0.0, 100.0), default=0.0,
                   help="first goals a touch by pfnav costs in the score (0)")
    p.add_argument("--opponent", default="chaser",
                   help="the opponent strategy, registered name or module:Class (chaser)")
    toolargs.add_common(p, 0, "the search's seed: the scripts and the restarts")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run the search; the tables on standard output (standard error with ``--json -``)."""
    p = parser()
    args = p.parse_args(argv)
    if args.top > args.budget:
        p.error(f"argument --top: {args.top} is more than --budget's {args.budget}")
    try:
        make(args.opponent, option="--opponent")
    except PfnavError as exc:
        p.error(str(exc))
    from rich.console import Console

    console = Console(stderr=args.json == "-", width=200)

    def log(line: str) -> None:
        print(line, file=sys.stderr, flush=True)

    started = time.perf_counter()
    plays = list(PLAYS) if args.play == "both" else [args.play]
    results = {}
    for play in plays:
        results[play] = search(play, args, log)
        console.print(table(results[play]))
        found = results[play]["found"]
        console.print(f"{results[play]['constant']} = {show(found['script'])}")
    toolargs.write_json(args.json, {
        "tool": "search_set_plays", "strategy": STRATEGY, "opponent": args.opponent,
        "args": {k: v for k, v in vars(args).items() if k != "json"},
        "fresh_seed": args.seed + FRESH, "plays": results,
        "wall_s": time.perf_counter() - started})
    return 0


if __name__ == "__main__":
    sys.exit(main())
