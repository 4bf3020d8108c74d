"""The spin: a robot with the ball against it turns on the spot so that the face meeting
the ball sweeps it toward the other end (``Roles(spin=...)``; ``soccer/roles``).

In the team's own view (its goal at x = 0, attacking +x).
"""

from __future__ import annotations

from pfnav.robot.drive import DiffDrive
from pfnav.soccer.field import BALL_RADIUS
from pfnav.soccer.strategy import TeamFrame

#: A robot spins with the ball against it: within ``SPIN_MARGIN`` of its reach (m, centre
#: to centre, the ball's radius added), no more than ``SPIN_BEHIND`` behind its centre along
#: x (m), and no teammate within two reaches and ``SPIN_MARGIN`` (a spin beside a teammate
#: drives into it).
SPIN_MARGIN = 0.01
SPIN_BEHIND = 0.02


def spun(robot: DiffDrive, k: int, pose, frame: TeamFrame) -> tuple[float, float] | None:
    """Robot k's spin: with the ball against it (``SPIN_MARGIN``) and no teammate beside
    it, the wheel speeds that make the face meeting the ball sweep it toward the other end
    (ω × r along +x); else None."""
    rx, ry = frame.ball[0] - pose[0], frame.ball[1] - pose[1]
    if rx * rx + ry * ry < (robot.reach + BALL_RADIUS + SPIN_MARGIN) ** 2 \
            and rx > -SPIN_BEHIND \
            and not mate_near(k, frame, 2.0 * robot.reach + SPIN_MARGIN):
        top = robot.max_speed
        return (top, -top) if ry > 0.0 else (-top, top)
    return None


def mate_near(k: int, frame: TeamFrame, r: float) -> bool:
    """Whether a teammate of robot k is within r of it (centres)."""
    x, y = frame.own[k][0], frame.own[k][1]
    return any((p[0] - x) ** 2 + (p[1] - y) ** 2 < r * r
               for j, p in enumerate(frame.own) if j != k)
