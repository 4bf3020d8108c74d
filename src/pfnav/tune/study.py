"""An Optuna study over a benchmark's parameters (``space.py``), multi-objective (NSGA-II
or TPE), resumable from its storage; its Pareto front, and the front's settings and the
defaults scored again on scenes of another seed, held out from the tuning.

Trial t of a study is seeded from the study's seed (the samplers take it), and each
trial is scored on the same N scenes, so a study run twice gives the same trials.
"""

from __future__ import annotations

import math
import unicodedata
from collections.abc import Callable

from pfnav.errors import PfnavError
from pfnav.tune.score import SCORERS
from pfnav.tune.space import OBJECTIVES, SPACES, check, defaults

METHODS = ("nsga2", "tpe")
#: The held-out scenes' seed is the tuning seed plus this.
HELD_OUT = 1_000_003


def _sampler(method: str, seed: int):
    import optuna

    if method == "nsga2":
        return optuna.samplers.NSGAIISampler(seed=seed)
    if method == "tpe":
        return optuna.samplers.TPESampler(seed=seed, multivariate=True)
    raise PfnavError(f"--method: unknown sampler '{method}'; allowed: {', '.join(METHODS)}")


def check_storage(storage: str | None) -> str | None:
    """``storage`` if it has no control character (a file named with one would be made);
    a PfnavError naming ``--storage`` otherwise."""
    if storage is not None:
        bad = next((c for c in storage if unicodedata.category(c) == "Cc"), None)
        if bad is not None:
            raise PfnavError(f"--storage: a control character ({bad!r}) in {storage!r}; "
                             "allowed: a database URL such as sqlite:///study.db, printable "
                             "characters only")
    return storage


def open_study(bench: str, objectives: list[str], *, method: str = "nsga2", seed: int = 0,
               storage: str | None = None):
    """The study (made, or loaded from ``storage`` where it exists: a study is named by
    its bench, objectives and seed)."""
    check_storage(storage)
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    directions: list = [OBJECTIVES[bench][o] for o in objectives]
    name = f"{bench}:{','.join(objectives)}:seed{seed}"
    try:
        return optuna.create_study(study_name=name, storage=storage, directions=directions,
                                   sampler=_sampler(method, seed), load_if_exists=True)
    except (ValueError, ImportError, optuna.exceptions.StorageInternalError) as exc:
        raise PfnavError(f"--storage: cannot open '{storage}' ({exc})") from None
    except Exception as exc:  # sqlalchemy's errors: a path that cannot be written
        if type(exc).__module__.startswith("sqlalchemy"):
            raise PfnavError(f"--storage: cannot open '{storage}' "
                             f"({str(exc).splitlines()[0]})") from None
        raise


def run_study(bench: str, objectives: list[str], *, trials: int = 20, n: int = 100,
              seed: int = 0, method: str = "nsga2", storage: str | None = None,
              jobs: int = 1, scheduler=None, check_n: int | None = None,
              progress: Callable[[int], None] | None = None,
              more: Callable[[int], None] | None = None) -> dict:
    """Run ``trials`` more trials; the front, and it and the defaults on held-out scenes.

    ``progress(1)`` after each trial (an Optuna callback) and after each setting scored on
    the held-out scenes; ``more(k)`` once, before those, with how many there are (the
    front's size is known only then), so that a bar of ``trials`` can grow to them."""
    objectives = check(bench, objectives)
    if method not in METHODS:
        raise PfnavError(f"--method: unknown sampler '{method}'; allowed: {', '.join(METHODS)}")
    space = SPACES[bench]
    scorer = SCORERS[bench](n, seed, jobs=jobs, scheduler=scheduler)
    study = open_study(bench, objectives, method=method, seed=seed, storage=storage)
    if not study.trials:  # the defaults first: the front is then at least as good
        study.enqueue_trial(defaults(bench))

    def objective(trial):
        params = {}
        for k, (low, high, log, _) in space.items():
            params[k] = trial.suggest_float(k, low, high, log=log)
        scores = scorer(params)
        for k, v in scores.items():
            trial.set_user_attr(k, v)
        values = [scores[o] for o in objectives]
        # A setting that reaches nothing has no mean length: the worst, not NaN.
        return [v if math.isfinite(v) else (-math.inf if OBJECTIVES[bench][o] == "maximize"
                                            else math.inf) for v, o in zip(values, objectives)]

    def tick(study, trial) -> None:
        if progress is not None:
            progress(1)

    study.optimize(objective, n_trials=trials, callbacks=[tick])
    front = sorted(study.best_trials, key=lambda t: t.number)
    held = SCORERS[bench](check_n or n, seed + HELD_OUT, jobs=jobs, scheduler=scheduler)
    if more is not None:
        more(1 + len(front))
    checked = [{"trial": "defaults", "params": defaults(bench), "tuning": None,
                "held_out": held(defaults(bench))}]
    tick(study, None)
    for t in front:
        checked.append({"trial": t.number, "params": dict(t.params),
                        "tuning": {o: t.user_attrs.get(o) for o in OBJECTIVES[bench]},
                        "held_out": held(dict(t.params))})
        tick(study, t)
    chosen = choose(checked[1:] or checked, objectives, bench, baseline=checked[0])
    return {"bench": bench, "objectives": objectives, "method": method, "n": n,
            "seed": seed, "held_out_seed": seed + HELD_OUT, "held_out_n": check_n or n,
            "trials": len(study.trials), "front": checked[1:], "defaults": checked[0],
            "chosen": chosen,
            "all": [{"trial": t.number, "values": t.values, "params": dict(t.params)}
                    for t in study.trials if t.values is not None]}


def choose(rows: list[dict], objectives: list[str], bench: str,
           baseline: dict | None = None) -> dict:
    """The front's setting best on held-out scenes by the first objective among those no
    worse than ``baseline`` (the defaults' held-out scores) on the others; where none is,
    the best by the first objective alone. Ties go to the next objective."""
    sense = OBJECTIVES[bench]

    def value(row, o):
        v = row["held_out"].get(o, math.nan)
        v = v if math.isfinite(v) else math.inf
        return -v if sense[o] == "maximize" else v

    def key(row):
        return [value(row, o) for o in objectives]

    keep = rows
    if baseline is not None:
        keep = [r for r in rows
                if all(value(r, o) <= value(baseline, o) + 1e-12 for o in objectives[1:])]
    return min(keep or rows, key=key)


def front_of(points: list[list[float]], directions: list[str]) -> list[int]:
    """The indices of the non-dominated points."""
    signs = [1.0 if d == "minimize" else -1.0 for d in directions]
    vals = [[s * v for s, v in zip(signs, p)] for p in points]
    keep = []
    for i, p in enumerate(vals):
        if not any(all(a <= b for a, b in zip(q, p)) and any(a < b for a, b in zip(q, p))
                   for j, q in enumerate(vals) if j != i):
            keep.append(i)
    return keep
