"""Mean returns of a policy over seeded episodes: the baselines' numbers."""

from __future__ import annotations

import statistics
from collections import Counter


def evaluate(env, policy, episodes: int = 20, seed: int = 0) -> dict:
    """Run ``episodes`` episodes (``reset(seed=seed + i)``) with ``policy`` (a callable
    from an observation to an action; its ``reset()`` is called each episode if it has
    one, and ``None`` means random actions seeded by ``seed``); their mean return, its
    spread and how they ended."""
    if policy is None:
        env.action_space.seed(seed)

        def policy(_observation):
            return env.action_space.sample()

    returns: list[float] = []
    steps: list[int] = []
    ends: Counter[str] = Counter()
    for i in range(episodes):
        observation, _ = env.reset(seed=seed + i)
        if hasattr(policy, "reset"):
            policy.reset()
        total, n = 0.0, 0
        while True:
            observation, reward, terminated, truncated, info = env.step(policy(observation))
            total += reward
            n += 1
            if terminated or truncated:
                break
        returns.append(total)
        steps.append(n)
        end = "truncated" if truncated else next(
            (f"{k}" if v is True else f"{k}:{v}" for k, v in info.items() if v), "terminated")
        ends[end] += 1
    return {"episodes": episodes, "seed": seed,
            "mean_return": statistics.fmean(returns) if returns else float("nan"),
            "stdev_return": statistics.stdev(returns) if len(returns) > 1 else 0.0,
            "mean_steps": statistics.fmean(steps) if steps else float("nan"),
            "ends": dict(ends)}
