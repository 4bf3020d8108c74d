"""pfnav's environments beside rSoccer's ``VSS-v0``, side by side: steps a second on random
actions, each environment in a process of its own, the three taking turns round after
round so that the machine's load falls on all alike; a table of the medians and of each
pfnav environment's ratio to ``VSS-v0`` (issue 31 target 2: Match-v0 ≥ 8×, Reach-v0 ≥ 20×)::

    python tools/envrates.py --rsoccer-python /tmp/rsoccer-venv/bin/python --rounds 5

rSoccer is not one of pfnav's dependencies: ``--rsoccer-python`` is the Python of an
environment of its own where ``rsoccer-gym`` is installed (docs/envs.md says how); without
it only pfnav's rows are timed. pfnav's environments go through ``gymnasium.make`` (its
wrappers timed too, as a learner runs them); ``VSS-v0`` is made from its registered entry
point (rsoccer-gym 1.4 on PyPI steps gym's old four-value API, which gym 0.26's wrappers
refuse) and truncated at its registered 1,200 steps. In each: the actions drawn from the
seeded action space before the clock starts (a pool of 20,000, taken in turn), 100 steps
of warm-up, then as many steps as ``--seconds`` of wall clock hold (each run as long, so
that a burst of load on the machine weighs on each alike; a reset where an episode ends is
timed too), steps a second by the wall clock and by the process's CPU time.
"""

from __future__ import annotations

import json
import math
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

PFNAV = ("pfnav/Reach-v0", "pfnav/Match-v0")
VSS = "VSS-v0"
#: Steps before the clock starts (imports, caches, the first episode's set-up).
WARM_UP = 100
#: Random actions drawn before the clock starts, taken in turn.
POOL = 20_000
#: The clock is read once in this many steps.
EVERY = 32
#: The ratios issue 31 asks of each pfnav environment over VSS-v0.
TARGETS = {"pfnav/Reach-v0": 20.0, "pfnav/Match-v0": 8.0}
ROOT = Path(__file__).resolve().parents[1]


def child(env_id: str, seconds: float, seed: int) -> dict:
    """Time random-action steps of ``env_id`` for ``seconds`` in this process (no pfnav
    import for ``VSS-v0``): steps a second by the wall clock and by CPU time."""
    if env_id == VSS:
        import warnings

        warnings.filterwarnings("ignore")
        import importlib

        try:  # a later rSoccer registers with gymnasium, the one on PyPI with gym
            import gymnasium as gym
            import rsoccer_gym  # noqa: F401

            spec = gym.spec(env_id)
        except Exception:
            import gym  # type: ignore[no-redef]
            import rsoccer_gym  # noqa: F401

            spec = gym.spec(env_id)
        module, name = str(spec.entry_point).split(":")
        env = getattr(importlib.import_module(module), name)(**spec.kwargs)
        limit = spec.max_episode_steps or 0
        reset = env.reset
    else:
        import gymnasium

        import pfnav.envs  # noqa: F401

        env = gymnasium.make(env_id)
        limit = 0

        def reset():
            return env.reset(seed=None)

        env.reset(seed=seed)
    env.action_space.seed(seed)
    actions = [env.action_space.sample() for _ in range(POOL)]
    if env_id == VSS:
        reset()
    step, count = env.step, 0

    clock = time.perf_counter

    def run(until: float, most: int) -> int:
        """Steps until the clock passes ``until`` or ``most`` are taken; how many."""
        nonlocal count
        n = 0
        while n < most:
            out = step(actions[n % POOL])
            count += 1
            n += 1
            done = out[2] if len(out) == 4 else (out[2] or out[3])
            if done or count == limit:
                reset()
                count = 0
            if n % EVERY == 0 and clock() >= until:
                break
        return n

    run(math.inf, WARM_UP)
    wall, cpu = clock(), time.process_time()
    steps = run(wall + seconds, sys.maxsize)
    wall, cpu = clock() - wall, time.process_time() - cpu
    env.close()
    return {"env": env_id, "steps": steps, "wall": steps / wall, "cpu": steps / cpu}


def _once(python: str, env_id: str, seconds: float, seed: int) -> dict:
    """One timing of ``env_id`` in a fresh process of ``python``."""
    env = dict(os.environ)
    if env_id != VSS:  # pfnav from this checkout
        env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT / "src"),
                                                           env.get("PYTHONPATH")]))
    out = subprocess.run([python, str(Path(__file__).resolve()), "--child", env_id,
                          str(seconds), str(seed)], capture_output=True, text=True, env=env,
                         check=False, timeout=1800)
    if out.returncode != 0:
        raise SystemExit(f"envrates.py: error: {env_id} failed in {python}:\n"
                         f"{out.stderr.strip()[-2000:]}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def measure(rsoccer: str | None, seconds: float, rounds: int, progress=print) -> dict:
    """``rounds`` rounds, each environment once a round in its own process; every row's
    medians, each pfnav row's ratio to VSS-v0 (the median of the rounds' ratios)."""
    ids = PFNAV + ((VSS,) if rsoccer else ())
    runs: dict[str, list[dict]] = {e: [] for e in ids}
    load = [os.getloadavg()[0]]
    for r in range(rounds):
        for env_id in ids:
            python = rsoccer if env_id == VSS else sys.executable
            assert python is not None
            runs[env_id].append(_once(python, env_id, seconds, r))
            progress(f"round {r + 1}/{rounds} {env_id}: {runs[env_id][-1]['wall']:,.0f} "
                     f"steps/s (load {os.getloadavg()[0]:.1f})")
        load.append(os.getloadavg()[0])
    rows = []
    for env_id in ids:
        row = {"env": env_id, "wall": statistics.median(x["wall"] for x in runs[env_id]),
               "cpu": statistics.median(x["cpu"] for x in runs[env_id]),
               "rounds": [x["wall"] for x in runs[env_id]]}
        if rsoccer and env_id != VSS:
            for clock in ("wall", "cpu"):
                row[f"x_{clock}"] = statistics.median(
                    a[clock] / b[clock] for a, b in zip(runs[env_id], runs[VSS]))
        rows.append(row)
    return {"seconds": seconds, "rounds": rounds, "load": load, "cores": os.cpu_count(),
            "rows": rows}


def table(data: dict) -> str:
    """The result as a Markdown table."""
    vss = any(r["env"] == VSS for r in data["rows"])
    head = "| environment | steps/s (wall) | steps/s (CPU) |"
    rule = "|---|---:|---:|"
    if vss:
        head += " × VSS-v0 (wall) | × VSS-v0 (CPU) | target |"
        rule += "---:|---:|---:|"
    lines = [f"{data['seconds']:g} s a run, median of {data['rounds']} interleaved rounds, "
             f"load {min(data['load']):.1f}–{max(data['load']):.1f} on {data['cores']} cores",
             "", head, rule]
    for r in data["rows"]:
        line = f"| {r['env']} | {r['wall']:,.0f} | {r['cpu']:,.0f} |"
        if vss:
            line += (f" {r['x_wall']:.1f}× | {r['x_cpu']:.1f}× | {TARGETS[r['env']]:g}× |"
                     if r["env"] in TARGETS else " 1 | 1 | |")
        lines.append(line)
    return "\n".join(lines)


def main(argv: list[str]) -> int:
    """The command line (``--help``)."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from toolargs import Parser, number, whole, write_json

    parser = Parser(prog="envrates.py", description=__doc__.split("\n\n")[0])
    parser.add_argument("--rsoccer-python", default=None,
                        help="the Python of an environment with rsoccer-gym installed")
    parser.add_argument("--seconds", type=number(0.5, 600.0), default=3.0,
                        help="seconds of wall clock timed a run (0.5 to 600)")
    parser.add_argument("--rounds", type=whole(1, 100), default=5,
                        help="interleaved rounds (1 to 100)")
    parser.add_argument("--json", default=None, help="also write the result here")
    args = parser.parse_args(argv)
    if args.rsoccer_python and not os.access(args.rsoccer_python, os.X_OK):
        parser.error(f"--rsoccer-python: not an executable file ({args.rsoccer_python!r})")
    data = measure(args.rsoccer_python, args.seconds, args.rounds,
                   progress=lambda line: print(line, file=sys.stderr))
    if args.json:
        write_json(args.json, data)
    print(table(data))
    return 0


if __name__ == "__main__":
    if len(sys.argv) == 5 and sys.argv[1] == "--child":
        print(json.dumps(child(sys.argv[2], float(sys.argv[3]), int(sys.argv[4]))))
    else:
        sys.exit(main(sys.argv[1:]))
