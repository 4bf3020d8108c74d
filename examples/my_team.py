"""A strategy of your own, for ``pfnav match --blue my_team:Swarm`` (with this folder on
PYTHONPATH): every robot goes for the ball through the paper's field, arriving along the
line to the opponent goal, among the other five robots.

A strategy is a class with ``reset()`` and ``act(frame)``; ``frame`` is a
``pfnav.soccer.TeamFrame`` in the team's own view (its goal at x = 0, attacking +x), and
``act`` returns the (left, right) wheel speeds of its three robots, in m/s.
"""

import math

import pfnav


class Swarm:
    """Three Navigators, each to the ball along its line to the opponent goal."""

    def __init__(self, rate_hz=60.0, robot=None):
        self.navigators = [pfnav.Navigator(robot, rate_hz, escape=False) for _ in range(3)]

    def reset(self):
        """A kick-off or a free ball: fresh Navigators."""
        for nav in self.navigators:
            nav.reset()

    def act(self, frame):
        """The three robots' wheel speeds for this frame."""
        everyone = [(x, y) for x, y, _ in frame.own + frame.opponents]  # centres, not poses
        speeds = frame.own_velocities + frame.opponent_velocities
        bx, by = frame.ball
        approach = math.atan2(0.65 - by, 1.5 - bx)  # toward the opponent goal's centre
        out = []
        for k, (nav, pose) in enumerate(zip(self.navigators, frame.own)):
            cmd = nav.step(pose, frame.ball, everyone[:k] + everyone[k + 1:],
                           speeds[:k] + speeds[k + 1:], frame.ball_velocity, approach)
            out.append((cmd.left, cmd.right))
        return out
