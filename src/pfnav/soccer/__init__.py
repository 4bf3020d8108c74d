"""Robot soccer (IEEE Very Small Size Soccer, 3 v 3): the field, its physics (pymunk), the
referee, the camera, the strategies that set the Navigators' goals, and the match.

    >>> from pfnav.soccer import MatchConfig, play
    >>> result = play(MatchConfig(seconds=5, blue="pfnav", yellow="chaser"))
    >>> sorted(result.report())[:3]
    ['ball_stuck_s', 'blue', 'blue_left']
"""

from pfnav.soccer.match import MatchConfig, MatchResult, play
from pfnav.soccer.record import Recording, read_record, write_record
from pfnav.soccer.roles import Roles
from pfnav.soccer.strategy import STRATEGIES, Chaser, Idle, Strategy, TeamFrame, strategy
from pfnav.soccer.teams import make

__all__ = ["STRATEGIES", "Chaser", "Idle", "MatchConfig", "MatchResult", "Recording", "Roles",
           "Strategy", "TeamFrame", "make", "play", "read_record", "strategy", "write_record"]
