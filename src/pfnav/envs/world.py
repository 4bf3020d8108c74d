"""The environments' world stepped lean: Reach-v0's step without ``Game.tick``'s layers
(issue 31).

- :func:`velocities`: each robot's velocity and turn rate (``Physics.velocities``),
  Match-v0's observation.
- :class:`World`: Reach-v0's step. The wanderers see the true field (no camera noise, no
  delay: the camera shows each tick's poses as they are), so their frames, the match's
  command check and counters are work whose result Reach-v0 never reads. A step here
  does what ``Game.tick`` does to the bodies, the wanderers and the referee: the same
  ``Physics.step`` on the same commands, so the same bits (``tests/envs/test_world.py``
  steps a game both ways side by side and compares every pose, velocity, contact and
  call). The game's camera, its distances and slow-ball clock are left as they were
  (nothing of Reach-v0 reads them).
"""

from __future__ import annotations

from pfnav.soccer.field import mirror_poses


def velocities(physics) -> list[tuple[float, float, float]]:
    """Each robot's (vx, vy, ω) (m/s, rad/s): ``Physics.velocities()``."""
    return physics.velocities()


class World:
    """Reach-v0's game (``soccer.match.Game`` with two teams of ``Wander``) stepped by
    :meth:`step`: the wanderers' commands, the agent's wheels, the physics, the referee.
    After each step (and at construction) the game's ``poses``, ``ball`` and
    ``ball_velocity`` are the physics' state as ``Physics.state()`` gives it, and
    ``velocities`` each robot's (vx, vy, ω)."""

    def __init__(self, game):
        self.physics = game.physics
        self.game = game
        self.teams = game.teams
        self.velocities: list[tuple[float, float, float]] = []
        self.read()

    def read(self) -> None:
        """The bodies' state into the game (``Physics.state()``'s) and ``velocities``."""
        physics, game = self.physics, self.game
        game.poses, game.ball, game.ball_velocity = physics.state()
        self.velocities = physics.velocities()

    def step(self, agent: tuple[float, float]) -> str | None:
        """One tick with robot 0's wheels ``agent`` (m/s): ``Game.tick({0: agent})``'s
        bodies, wanderers and referee; the referee's call."""
        game = self.game
        poses = game.poses
        blue, yellow = self.teams
        # Game.tick: each team's commands in its own view (blue on the left, yellow's
        # turned half round), robot 0's replaced by the agent's.
        commands = (blue.commands(poses[:3], agent=True)
                    + yellow.commands(mirror_poses(poses[3:])))
        commands[0] = agent
        self.physics.step(commands)
        game.commands = commands
        self.read()
        game.ticks += 1
        return game.referee.judge(game.ball, game.ball_velocity, game.poses)
