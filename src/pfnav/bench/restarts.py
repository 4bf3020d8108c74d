"""The restarts benchmark: who scores first after each kind of restart.

``pfnav bench restarts``: N restarts of each kind (A's kick-off, B's kick-off, a free ball
in A's half, one in B's half, A's penalty kick, B's, A's goal kick, B's), each played for
``seconds`` or to its first goal, strategy A blue and B yellow. Restart i of a kind is
seeded from (seed, kind, i) alone: the places (the free ball on a mark on one side or the
other, by i; the goal kick's ball beside the goal area on one side or the other, by i),
jittered as a match jitters them (±1 cm, ±0.2 rad), A at the left end when i is even. At a
kick-off and a free ball the places are the referee's; at a penalty and a goal kick each
team's own placement where it gives a legal one (``placement.place``: asked as a match
asks it, so that a strategy knows the restart), the referee's default else. It measures
set plays: what a strategy does with the ball put down, away from the rest of a match.
"""

from __future__ import annotations

import numpy as np

from pfnav.bench.dispatch import run_chunks
from pfnav.bench.match import camera
from pfnav.soccer import placement
from pfnav.soccer.field import (
    AREA_DEPTH,
    CENTRE,
    FREE_BALL_X,
    FREE_BALL_Y,
    LENGTH,
    WIDTH,
    mirror_poses,
)
from pfnav.soccer.match import JITTER_M, JITTER_RAD, Game, MatchConfig
from pfnav.soccer.referee import GOAL_LEFT, GOAL_RIGHT, free_ball, kick_off

KINDS = ("A's kick-off", "B's kick-off", "free ball in A's half", "free ball in B's half",
         "A's penalty kick", "B's penalty kick", "A's goal kick", "B's goal kick")
#: The kinds from the fourth on: the foul and whether A takes it.
SET_PIECES = {4: ("PENALTY_KICK", True), 5: ("PENALTY_KICK", False),
              6: ("GOAL_KICK", True), 7: ("GOAL_KICK", False)}


def set_piece(kind: int, i: int, teams) -> tuple[list, tuple[float, float]]:
    """The places of restart i of a penalty or goal kick ``kind`` (the left team's three,
    then the right's, in the field's frame) and the ball, each team (``teams``: blue's
    strategy and yellow's) placed by its own placement where legal, the default else; the
    ball where the referee puts it, the goal kick's on one side of the goal area or the
    other by i."""
    foul, a_kicks = SET_PIECES[kind]
    a_left = i % 2 == 0
    cx, cy = CENTRE
    if foul == "PENALTY_KICK":
        ball = (cx + placement.PENALTY_X, cy)  # in the kicking team's view
    else:
        ball = (AREA_DEPTH, cy + (placement.GOAL_KICK_Y if (i // 2) % 2 == 0
                                  else -placement.GOAL_KICK_Y))
    left_kicks = a_kicks == a_left
    out = []
    for left in (True, False):
        team = teams[0] if left == a_left else teams[1]
        ours = left == left_kicks
        seen = ball if ours else (LENGTH - ball[0], WIDTH - ball[1])
        poses = placement.place(team, foul, ours, seen)[0]
        out.extend(poses if left else mirror_poses(poses))
    field_ball = ball if left_kicks else (LENGTH - ball[0], WIDTH - ball[1])
    return out, field_ball


def places(kind: int, i: int, seed: int, teams=None):
    """Restart i of ``kind``: (blue's and yellow's poses, blue's first, in the field's
    frame; the ball; whether A, blue, is at the left end); ``teams`` (blue's strategy and
    yellow's) place themselves at a penalty and a goal kick."""
    a_left = i % 2 == 0
    if kind in SET_PIECES:
        poses, ball = set_piece(kind, i, teams)
    elif kind < 2:
        poses, ball = kick_off(left_kicks=(kind == 0) == a_left)
    else:
        in_a = kind == 2
        left_half = in_a == a_left
        x = CENTRE[0] + (-FREE_BALL_X if left_half else FREE_BALL_X)
        y = CENTRE[1] + (FREE_BALL_Y if (i // 2) % 2 == 0 else -FREE_BALL_Y)
        poses, ball = free_ball(kick_off(True)[0], (x, y))
    rng = np.random.default_rng(np.random.SeedSequence([seed, kind, i]))
    shaken = (np.asarray(poses) + rng.uniform(-1.0, 1.0, (6, 3))
              * (JITTER_M, JITTER_M, JITTER_RAD)).tolist()
    if not a_left:  # the referee's places are the left team's first
        shaken = shaken[3:] + shaken[:3]
    return shaken, ball, a_left


def restart_row(task) -> dict:
    """One restart: ``task`` = (kind, index, seed, seconds, strategy A, strategy B, config
    keys: the camera's). Who scores first (``A``, ``B`` or None) and when (s)."""
    kind, i, seed, seconds, a, b, config = task
    a_left = i % 2 == 0
    match = MatchConfig(seconds=seconds, seed=seed, blue=a, yellow=b, blue_left=a_left,
                        **config)
    if kind in SET_PIECES:  # the match's strategies asked for their placements, then put
        game = Game(match, start=(kick_off(True)[0], CENTRE))  # down where they asked
        poses, ball, _ = places(kind, i, seed, game.teams)
        game.physics.place(poses, ball)
        game.poses, game.ball, game.ball_velocity = game.physics.state()
    else:
        poses, ball, _ = places(kind, i, seed)
        game = Game(match, start=(poses, ball))
    for tick in range(game.config.ticks):
        call = game.tick()
        if call in (GOAL_LEFT, GOAL_RIGHT):
            scorer = "A" if (call == GOAL_RIGHT) == a_left else "B"
            return {"kind": KINDS[kind], "restart": i, "first": scorer,
                    "t": (tick + 1) / game.config.rate_hz}
    return {"kind": KINDS[kind], "restart": i, "first": None, "t": None}


def restart_chunk(tasks: list) -> list[dict]:
    """``restart_row`` over a chunk (what one worker does)."""
    return [restart_row(t) for t in tasks]


def run_restarts(n: int, seed: int, seconds: float = 10.0, a: str = "pfnav",
                 b: str = "chaser", *, jobs: int = 1, scheduler=None,
                 progress=None, **config) -> list[dict]:
    """One row a restart, kind by kind, in order; ``config``: MatchConfig keys (the
    camera's ``noise_m``, ``delay_ticks``)."""
    tasks = [(kind, i, seed, seconds, a, b, config) for kind in range(len(KINDS))
             for i in range(n)]
    return run_chunks(restart_chunk, tasks, chunk=10, jobs=jobs, scheduler=scheduler,
                      progress=progress)


def summarise(rows: list[dict], *, a: str, b: str, n: int, seed: int, seconds: float,
              noise_m: float = 0.0, delay_ticks: int = 0) -> dict:
    """For each kind: restarts, A first, B first, neither, and (A − B) a restart."""
    kinds = []
    for kind in KINDS:
        mine = [r for r in rows if r["kind"] == kind]
        first_a = sum(r["first"] == "A" for r in mine)
        first_b = sum(r["first"] == "B" for r in mine)
        kinds.append({"kind": kind, "restarts": len(mine), "a_first": first_a,
                      "b_first": first_b, "neither": len(mine) - first_a - first_b,
                      "net": (first_a - first_b) / len(mine) if mine else 0.0})
    return {"benchmark": "restarts", "n": n, "seed": seed, "seconds": seconds, "a": a,
            "b": b, "noise_m": noise_m, "delay_ticks": delay_ticks, "kinds": kinds}


def render(summary: dict, console) -> None:
    """The summary's table, printed on ``console`` (a rich Console)."""
    from rich.table import Table

    s = summary
    t = Table(title=f"{s['n']} restarts of each kind, {s['seconds']:g} s or to the first "
                    f"goal (seed {s['seed']}{camera(s)}): {s['a']} (A) v {s['b']} (B)")
    for col in ("restart", "n", "A scores first", "B scores first", "neither",
                "(A − B) a restart"):
        t.add_column(col, justify="left" if col == "restart" else "right")
    for k in s["kinds"]:
        t.add_row(k["kind"], str(k["restarts"]), str(k["a_first"]), str(k["b_first"]),
                  str(k["neither"]), f"{k['net']:+.3f}")
    console.print(t)
