"""Gymnasium environments of pfnav's match, registered on import:

- ``pfnav/Reach-v0``: one robot to the ball among five moving robots;
- ``pfnav/Match-v0``: 3 v 3, the agent one blue robot, the others a named strategy.

Observations and actions follow rSoccer's ``VSS-v0`` (``obs.py``). Baseline policies that
drive the agent by pfnav's Navigator: ``NavigatorPolicy`` (reach) and ``RolesPolicy``
(the match, the ``pfnav`` strategy's command for the agent's robot).
"""

import gymnasium

from pfnav.envs.evaluate import evaluate
from pfnav.envs.match import MatchEnv, RolesPolicy
from pfnav.envs.reach import NavigatorPolicy, ReachEnv

for _id, _entry in (("pfnav/Reach-v0", "pfnav.envs.reach:ReachEnv"),
                    ("pfnav/Match-v0", "pfnav.envs.match:MatchEnv")):
    if _id not in gymnasium.registry:
        gymnasium.register(id=_id, entry_point=_entry)

__all__ = ["MatchEnv", "NavigatorPolicy", "ReachEnv", "RolesPolicy", "evaluate"]
