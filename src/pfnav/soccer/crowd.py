"""The ``pfnav`` strategy's way out of a crowded goal area (``Roles``'s ``crowd_s``): two or
more of a team in its own goal area with the ball in it for 3 s is a penalty kick
(VSSReferee's rule, ``soccer/referee``). Where that has lasted ``crowd_s``, each field
player in the area (every role but the goalkeeper) leaves it out of its front, straight
at full speed, until the crowd is gone; the goalkeeper plays on. Out of the nearer side,
by the Navigator, the first try, a robot pinned against the end wall by the ball and the
opponents pressing it stayed there (the way out along the wall was theirs).

In the team's own view (its goal at x = 0, attacking +x), as ``soccer/roles``.
"""

from __future__ import annotations

from pfnav import checks
from pfnav.robot.drive import DiffDrive
from pfnav.soccer.assign import AREA_MARGIN, GOALKEEPER
from pfnav.soccer.field import AREA_DEPTH, AREA_WIDTH, WIDTH, in_goal_area
from pfnav.soccer.referee import AREA_S, CROWD
from pfnav.soccer.strategy import TeamFrame, drive_at


def crowded(frame: TeamFrame) -> bool:
    """Whether the ball and ``CROWD`` or more of the team's robots (by their centres; the
    referee's count) are in its own goal area."""
    bx, by = frame.ball
    if not in_goal_area(bx, by, left=True):
        return False
    return sum(1 for p in frame.own if in_goal_area(p[0], p[1], left=True)) >= CROWD


def exit_place(y: float) -> tuple[float, float]:
    """The place ``AREA_MARGIN`` out of the goal area's front, level with ``y`` (inside the
    area's width)."""
    low, high = 0.5 * (WIDTH - AREA_WIDTH), 0.5 * (WIDTH + AREA_WIDTH)
    return AREA_DEPTH + AREA_MARGIN, min(max(y, low), high)


class Crowd:
    """The ticks the team's own area has been crowded (``crowded``) and, past ``crowd_s``
    of them (0: never), the field players in it sent out (``leave``)."""

    def __init__(self, crowd_s: float, rate_hz: float):
        seconds = checks.number(crowd_s, "crowd_s", ge=0.0, le=AREA_S)
        self.limit = round(seconds * rate_hz) if seconds else 0
        self.ticks = 0

    def reset(self) -> None:
        """A new play: no crowd yet."""
        self.ticks = 0

    def leave(self, robot: DiffDrive, frame: TeamFrame, roles: list[int],
              out: list[tuple[float, float]]) -> None:
        """Counts this tick's crowd and, past the limit, puts in ``out`` the commands that
        take each field player in the area out of it (to ``exit_place``, at full speed with
        either face, ``drive_at``)."""
        if not self.limit:
            return
        self.ticks = self.ticks + 1 if crowded(frame) else 0
        if self.ticks < self.limit:
            return
        for k, pose in enumerate(frame.own):
            if roles[k] != GOALKEEPER and in_goal_area(pose[0], pose[1], left=True):
                out[k] = drive_at(pose, exit_place(pose[1]), robot.max_speed, robot)
