"""Gymnasium environments of pfnav's match, registered on import:

- ``pfnav/Reach-v0``: one robot to the ball among five moving robots;
- ``pfnav/Match-v0``: 3 v 3, the agent one blue robot, the others a named strategy.

Observations and actions follow rSoccer's ``VSS-v0`` (``obs.py``). Baseline policies that
drive the agent by pfnav's Navigator: ``NavigatorPolicy`` (reach) and ``RolesPolicy``
(the match, the ``pfnav`` strategy's command for the agent's robot).
"""

import gymnasium

from pfnav.envs.evaluate import evaluate
from pfnav.envs.match import MAX_EPISODE_STEPS as _MATCH_STEPS
from pfnav.envs.match import MatchEnv, RolesPolicy
from pfnav.envs.reach import MAX_EPISODE_STEPS as _REACH_STEPS
from pfnav.envs.reach import NavigatorPolicy, ReachEnv

# With the episode's length, as Gymnasium's and rSoccer's are: gymnasium.make wraps a
# TimeLimit that truncates on the same step as the environment itself (at the defaults;
# with ``seconds=``/``max_steps=`` pass the matching ``max_episode_steps=`` to make).
for _id, _entry, _steps in (
        ("pfnav/Reach-v0", "pfnav.envs.reach:ReachEnv", _REACH_STEPS),
        ("pfnav/Match-v0", "pfnav.envs.match:MatchEnv", _MATCH_STEPS)):
    if _id not in gymnasium.registry:
        gymnasium.register(id=_id, entry_point=_entry, max_episode_steps=_steps)

__all__ = ["MatchEnv", "NavigatorPolicy", "ReachEnv", "RolesPolicy", "evaluate"]
