"""Seeded episodes of both environments the same to the bit (issue 31: their steps made
faster must not change what a learner sees): the observations, rewards, ends and infos of
a few seeded episodes hashed, and the digests pinned as they were before the change.

The episodes reach every way an episode goes on or ends: Reach-v0's collisions, truncations,
the ball reached and the ball into a goal first (the Navigator's baseline drives those);
Match-v0's goals both ways, a truncation and a free ball put down and played on. Match-v0
runs ``chaser`` teammates here, so that the pins stand while the ``pfnav`` strategy changes
(the wrapper's code is the same whatever the teammates)."""

import hashlib

import gymnasium
import numpy as np
import pytest

import pfnav.envs  # noqa: F401  (registers the ids)
from pfnav.envs import NavigatorPolicy


def _digest(env, runs) -> tuple[str, list]:
    """The hash of each step's observation, reward, ends and info over ``runs`` (seed,
    policy: None for seeded random actions, or a callable), and how each episode ended."""
    env.action_space.seed(7)
    h = hashlib.sha256()
    ends = []
    for seed, policy in runs:
        observation, _ = env.reset(seed=seed)
        if policy is not None:
            policy.reset()
        h.update(observation.tobytes())
        n = 0
        while True:
            action = env.action_space.sample() if policy is None else policy(observation)
            observation, reward, terminated, truncated, info = env.step(action)
            n += 1
            assert observation.dtype == np.float32 and type(reward) is float
            h.update(observation.tobytes())
            h.update(np.float64(reward).tobytes())
            h.update(repr((terminated, truncated, sorted(info.items()))).encode())
            if terminated or truncated:
                ends.append((n, terminated, truncated, info))
                break
    return h.hexdigest()[:16], ends


class _Fixed:
    """A policy that always gives the same action."""

    def __init__(self, action):
        self.action = np.array(action, dtype=np.float32)

    def reset(self) -> None:
        """Nothing is kept."""

    def __call__(self, observation):
        return self.action


def test_reach_episodes_are_the_ones_they_were():
    env = gymnasium.make("pfnav/Reach-v0")
    navigator = NavigatorPolicy()
    runs = [(s, None) for s in range(4)] + [(s, navigator) for s in (13, 14)]
    digest, ends = _digest(env, runs)
    kinds = {("reached" if i["reached"] else "collision" if i["collision"] else
              "truncated" if tr else "goal") for _, _, tr, i in ends}
    assert kinds == {"reached", "collision", "truncated", "goal"}
    assert digest == "b81e80c3947f133d"


@pytest.mark.parametrize("teams,action,runs,steps,pinned", [
    (("chaser", "chaser"), None, (0, 1, 2), 400, "7facb26f4b631b89"),
    # Nobody moves: the ball lies still for 5 s, a free ball is put down, play goes on.
    (("idle", "idle"), (0.0, 0.0), (0,), 260, "8993405e095607c3"),
])
def test_match_episodes_are_the_ones_they_were(teams, action, runs, steps, pinned):
    env = gymnasium.make("pfnav/Match-v0", teammates=teams[0], opponents=teams[1],
                         max_steps=steps, max_episode_steps=steps)
    policy = None if action is None else _Fixed(action)
    digest, ends = _digest(env, [(s, policy) for s in runs])
    if action is not None:
        assert env.unwrapped.game.frees  # the free ball was called and played on
    assert digest == pinned
