"""Steps a second of the environments, one and vectorised: the vector rows of ``pfnav bench
envs``.

The environments need no vector entry point of their own: ``gymnasium.make_vec(id,
num_envs=8, vectorization_mode="sync")`` (or ``"async"``) wraps ``num_envs`` registered
environments, each with its ``TimeLimit``, seeds sub-environment i with ``seed + i`` and
resets a finished one on its next step (Gymnasium's next-step autoreset). One step of a
sub-environment is the match's physics and strategies, 130 µs or more; Gymnasium's
batching (the wrappers, the loop, the infos) is about 5 µs of it, and a native vector env
that steps the environments in one loop was measured at 3 µs: no measurable gain, so there
is none (the ``single`` row against ``sync`` shows what the batching costs).
"""

from __future__ import annotations

import statistics
import time

import gymnasium

#: The modes measured: one environment through ``gymnasium.make``, and ``NUM_ENVS`` of them
#: through ``gymnasium.make_vec`` stepped in this process or each in its own process.
MODES = ("single", "sync", "async")
#: Sub-environments of the vectorised rows.
NUM_ENVS = 8
#: Interleaved rounds; each row is the median of its rounds.
ROUNDS = 3


def steps_per_second(env_id: str, mode: str, steps: int, seed: int = 0,
                     num_envs: int = NUM_ENVS) -> float:
    """Sub-environment steps a second of ``env_id`` on random actions (seeded by ``seed``):
    ``steps`` steps of one environment (``mode`` ``"single"``) or of ``num_envs`` of them
    vectorised (``"sync"``, ``"async"``: ``num_envs × steps`` steps). Only the steps are
    timed (an episode that ends is reset, the reset timed too), not making or closing,
    nor drawing the actions (drawn first: a draw a step, eight times as many draws for one
    environment, would weigh unequally); the environments are closed (async: its
    processes joined) however it ends."""
    if mode not in MODES:
        raise ValueError(f"mode: expected one of {', '.join(MODES)} (got {mode!r})")
    env: gymnasium.Env | gymnasium.vector.VectorEnv
    if mode == "single":
        env = gymnasium.make(env_id)
        count = 1
    else:
        env = gymnasium.make_vec(env_id, num_envs=num_envs, vectorization_mode=mode)
        count = num_envs
    try:
        env.action_space.seed(seed)
        actions = [env.action_space.sample() for _ in range(steps)]  # not timed
        env.reset(seed=seed)
        step = env.step
        start = time.perf_counter()
        for action in actions:
            _, _, terminated, truncated, _ = step(action)
            if count == 1 and (terminated or truncated):
                env.reset()
        elapsed = time.perf_counter() - start
    finally:
        env.close()
    return count * steps / elapsed


def measure(env_ids: tuple[str, ...], steps: int, seed: int = 0, rounds: int = ROUNDS,
            modes: tuple[str, ...] = MODES, progress=None) -> list[dict]:
    """Steps a second of each environment in each mode: ``rounds`` interleaved rounds
    (every environment and mode once a round, so that the machine's load falls on all
    alike), a row each with the median; ``progress()`` is called after each row's round.
    Every mode takes the same sub-environment steps: ``steps`` of ``NUM_ENVS`` vectorised,
    ``NUM_ENVS × steps`` of the single one."""
    rates: dict[tuple[str, str], list[float]] = {(e, m): [] for e in env_ids for m in modes}
    for r in range(rounds):
        for env_id in env_ids:
            for mode in modes:
                n = steps * NUM_ENVS if mode == "single" else steps
                rates[env_id, mode].append(steps_per_second(env_id, mode, n, seed + r))
                if progress is not None:
                    progress()
    return [{"env": e, "mode": m, "envs": 1 if m == "single" else NUM_ENVS,
             "steps": steps, "rounds": rounds,
             "steps_per_s": statistics.median(rates[e, m])} for (e, m) in rates]
