"""The joint search of the ``pfnav`` strategy's settings ("A joint search of sixteen
settings, not kept" in docs/notes/match-strategy.md), written again so that it can be
re-run after the physics or the strategy changes.

**It is ``pfnav tune --bench match`` with a wider space and one objective**, so it is a
thin wrapper, not a second search engine: it adds a bench, ``strategy-joint``, to
``pfnav.tune``'s public registries (``space.SPACES``, ``space.OBJECTIVES``,
``score.SCORERS``) in its own process and runs ``pfnav.tune.study.run_study`` on it
(Optuna's TPE, the defaults as trial 0, trial t seeded from the study's seed, every trial
scored on the same matches, the best trials and the defaults scored again on held-out
matches, resumable with ``--storage``). What it adds to ``pfnav tune --bench match``:

- **the space**: Roles's constructor keywords, searched together: ``far``, ``contest``,
  ``strike``, ``clear``, ``switch_m``, ``hold_s``, ``push``, ``keeper_r``, ``run_up``
  (``SPACE``: each over a range about its default; ``bench match`` tunes the first seven
  but ``hold_s`` and ``run_up``). The defaults are read from ``Roles``'s signature, not
  restated. The notes' search also moved eight of ``soccer/roles.py``'s module constants
  (``PRESSURE``, ``PRESSURE_S``, ``LANE``, ``DEFLECT_V``, ``DEFLECT_X``, ``DEFLECT_F``,
  ``DEFENDER_R``, ``KEEPER_X``) through a subclass that set them; they are not settings,
  and this script leaves them alone (it changes nothing in the package);
- **the objective**: one number a trial, the mean goal difference against ``chaser`` over
  ``--matches`` (60) matches of ``--seconds`` (60 s; ``tune``'s match bench plays 30 s),
  ends swapped in half (``bench match``'s matches), less ``--penalty`` (10) goals for each
  unit of pfnav's touches over chaser's above ``--touch-limit`` (0.085; the conduct target
  is a tenth): ``score = goal_difference − penalty × max(0, touch_ratio − limit)``, the
  ratio of the two sides' touches a minute (chaser's taken as at least 1 a minute);
- **the report**: the best ``--top`` (4) trials by their score and the shipped settings
  (trial 0), each with its score on the held-out matches (``--check-n``, 200, of the seed
  plus 1,000,003), in one table; ``--json FILE`` (or ``-``) writes that and
  ``run_study``'s report.

The notes' search ran 110 trials with 20 random first; ``run_study``'s TPE takes
Optuna's default of 10 random trials first (a hook it lacks: the number of startup
trials, or a space and a scorer passed in rather than registered).

**Cost.** Measured on this machine (2 cores shared by others, load 5): a run of 2 trials
of 4 matches of 30 s, with 4 held-out matches (20 matches, 600 s of play), took 12 s of
one core: about 1 s a 60 s match. Extrapolated: a full run with the defaults (110 trials
of 60 matches, then the shipped settings, the best and the top four on 200 held-out
matches each: about 7,600 matches of 60 s) takes about two hours on one core and one with
``--jobs 2`` on two free cores (the notes' search took 44 minutes for its 110 trials on
two).

Run it from the repository root (with pfnav installed, or ``PYTHONPATH=src``; it needs
Optuna: ``pip install ".[tune]"``)::

    python tools/search_strategy.py                            # the full search, seed 31
    python tools/search_strategy.py --budget 110 --seed 31 --jobs 2 --json joint.json
    python tools/search_strategy.py --budget 2 --matches 2 --seconds 5 --check-n 2 --top 1
"""

from __future__ import annotations

import argparse
import inspect
import statistics
import sys
import time
from collections.abc import Sequence

import toolargs  # beside this script: its folder is first on the path

from pfnav.bench.match import run_matches
from pfnav.errors import PfnavError
from pfnav.soccer.strategy import STRATEGIES
from pfnav.soccer.teams import make

#: The bench this script adds to ``pfnav.tune``'s registries, and its one objective.
BENCH, OBJECTIVE = "strategy-joint", "score"
#: The strategy searched, and its opponent.
STRATEGY, OPPONENT = "pfnav", "chaser"
#: Each setting's range searched: name → (low, high, log scale); the defaults are the
#: strategy's own (``shipped``).
SPACE: dict[str, tuple[float, float, bool]] = {
    "far": (0.1, 2.0, False), "contest": (0.0, 0.3, False), "strike": (0.05, 0.5, False),
    "clear": (0.0, 1.0, False), "switch_m": (0.0, 0.3, False), "hold_s": (0.05, 1.5, False),
    "push": (0.0, 0.5, False), "keeper_r": (0.0, 0.8, False), "run_up": (0.0, 0.25, False),
}


def shipped() -> dict[str, float]:
    """The searched settings as the strategy ships them: its constructor's defaults."""
    make(STRATEGY)  # the registry filled (pfnav.soccer.teams imports the strategy)
    params = inspect.signature(STRATEGIES[STRATEGY]).parameters
    return {k: float(params[k].default) for k in SPACE}


def spec(params: dict[str, float]) -> str:
    """The strategy with these settings, as ``pfnav match --blue`` takes it."""
    return STRATEGY + "[" + ",".join(f"{k}={v!r}" for k, v in sorted(params.items())) + "]"


def scorer(seconds: float, limit: float, penalty: float) -> type:
    """A ``pfnav.tune`` scorer class (made with n matches and a seed) for this objective."""

    class JointScorer:
        """The strategy with a setting against chaser: ``n`` matches of ``seconds``."""

        def __init__(self, n: int, seed: int, *, jobs: int = 1, scheduler=None):
            self.n, self.seed, self.jobs, self.scheduler = n, seed, jobs, scheduler

        def __call__(self, params: dict) -> dict[str, float]:
            """The score and what it is made of."""
            rows = run_matches(self.n, self.seed, seconds, spec(params), OPPONENT,
                               jobs=self.jobs, scheduler=self.scheduler)
            gd = statistics.fmean(r["a_goals"] - r["b_goals"] for r in rows)
            touches = statistics.fmean(r["a_contacts_per_min"] for r in rows)
            theirs = statistics.fmean(r["b_contacts_per_min"] for r in rows)
            ratio = touches / max(theirs, 1.0)
            return {OBJECTIVE: gd - penalty * max(0.0, ratio - limit), "goal_difference": gd,
                    "touches": touches, "touch_ratio": ratio, "scenes": len(rows)}

    return JointScorer


def register(seconds: float, limit: float, penalty: float) -> None:
    """Add the bench to ``pfnav.tune``'s registries, in this process only."""
    from pfnav.tune.score import SCORERS
    from pfnav.tune.space import OBJECTIVES, SPACES

    defaults = shipped()
    SPACES[BENCH] = {k: (low, high, log, defaults[k]) for k, (low, high, log) in SPACE.items()}
    OBJECTIVES[BENCH] = {OBJECTIVE: "maximize", "goal_difference": "maximize",
                         "touches": "minimize", "touch_ratio": "minimize"}
    SCORERS[BENCH] = scorer(seconds, limit, penalty)


def top_trials(rep: dict, k: int, held) -> list[dict]:
    """The best ``k`` trials by their score (the defaults' trial left out), each with its
    held-out scores (``run_study``'s where it scored them, else ``held``'s)."""
    checked = {row["trial"]: row["held_out"] for row in rep["front"]}
    trials = [t for t in rep["all"] if t["trial"] != 0]
    best = sorted(trials, key=lambda t: (-t["values"][0], t["trial"]))[:k]
    out = []
    for t in best:
        held_out = checked.get(t["trial"])
        out.append({"trial": t["trial"], "params": t["params"], "score": t["values"][0],
                    "held_out": held_out if held_out is not None else held(t["params"])})
    return out


def table(rep: dict, top: list[dict], tuning: dict):
    """The best trials and the shipped settings, on the tuning matches and held out."""
    from rich.table import Table

    t = Table(title=f"joint search of {STRATEGY}'s settings v {OPPONENT}: {rep['trials']} "
                    f"trials on {rep['n']} matches (seed {rep['seed']}); held out: "
                    f"{rep['held_out_n']} (seed {rep['held_out_seed']})")
    t.add_column("trial")
    for k in SPACE:
        t.add_column(k, justify="right")
    for col in ("score", "held out: score", "goal difference", "touch ratio"):
        t.add_column(col, justify="right")
    rows = [(str(r["trial"]), r["params"], r["score"], r["held_out"]) for r in top]
    rows.append(("shipped (0)", rep["defaults"]["params"], tuning.get(OBJECTIVE),
                 rep["defaults"]["held_out"]))
    for name, params, score, held in rows:
        t.add_row(name, *(f"{params[k]:.3g}" for k in SPACE),
                  "-" if score is None else f"{score:+.2f}", f"{held[OBJECTIVE]:+.2f}",
                  f"{held['goal_difference']:+.2f}", f"{held['touch_ratio']:.3f}")
    return t


def parser() -> toolargs.Parser:
    """The command line."""
    p = toolargs.Parser(prog="search_strategy", description=__doc__.split("\n\n")[0],
                        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("-n", "--budget", type=toolargs.whole(1, 10_000), default=110,
                   help="trials, the defaults' included (110)")
    p.add_argument("--matches", type=toolargs.whole(1, 100_000), default=60,
                   help="matches each trial is scored on (60)")
    p.add_argument("--seconds", type=toolargs.number(0.5, 3600.0), default=60.0,
                   help="a match's length, s (60)")
    p.add_argument("--check-n", type=toolargs.whole(1, 100_000), default=200,
                   help="held-out matches the best and the shipped settings are scored on "
                        "(200)")
    p.add_argument("--top", type=toolargs.whole(1, 1_000), default=4,
                   help="the best trials shown and scored on the held-out matches (4)")
    p.add_argument("--touch-limit", type=toolargs.number(0.0, 10.0), default=0.085,
                   help="pfnav's touches over chaser's allowed before the penalty (0.085)")
    p.add_argument("--penalty", type=toolargs.number(0.0, 1000.0), default=10.0,
                   help="goals the score loses a unit of touch ratio above the limit (10)")
    p.add_argument("--storage", default=None,
                   help="an Optuna storage (sqlite:///joint.db): the study resumes there; "
                        "resume with the same arguments")
    toolargs.add_common(p, 31, "the study's seed: its trials and its matches")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run the search; the table on standard output (standard error with ``--json -``)."""
    p = parser()
    args = p.parse_args(argv)
    try:
        import optuna  # noqa: F401 - pfnav[tune]
    except ImportError:
        p.error('needs Optuna: pip install ".[tune]"')
    from rich.console import Console

    from pfnav.tune.study import HELD_OUT, check_storage, run_study

    try:
        check_storage(args.storage)
    except PfnavError as exc:
        p.error(str(exc))
    register(args.seconds, args.touch_limit, args.penalty)
    done = [0]
    started = time.perf_counter()

    def progress(k: int) -> None:
        done[0] += k
        print(f"{done[0]} scored ({args.budget} trials, then the best on the held-out "
              f"matches): {time.perf_counter() - started:.0f} s", file=sys.stderr, flush=True)

    try:
        rep = run_study(BENCH, [OBJECTIVE], trials=args.budget, n=args.matches, seed=args.seed,
                        method="tpe", storage=args.storage, jobs=args.jobs,
                        check_n=args.check_n, progress=progress)
    except PfnavError as exc:
        p.error(str(exc))
    from pfnav.tune.score import SCORERS

    held = SCORERS[BENCH](args.check_n, args.seed + HELD_OUT, jobs=args.jobs)
    top = top_trials(rep, args.top, held)
    tuning = next(t for t in rep["all"] if t["trial"] == 0)
    tuning = {OBJECTIVE: tuning["values"][0]}
    console = Console(stderr=args.json == "-", width=200)
    console.print(table(rep, top, tuning))
    toolargs.write_json(args.json, {
        "tool": "search_strategy", "strategy": STRATEGY, "opponent": OPPONENT,
        "args": {k: v for k, v in vars(args).items() if k != "json"},
        "space": {k: list(v) for k, v in SPACE.items()}, "shipped": rep["defaults"],
        "shipped_score": tuning[OBJECTIVE], "top": top, "study": rep,
        "wall_s": time.perf_counter() - started})
    return 0


if __name__ == "__main__":
    sys.exit(main())
