"""``pfnav/Match-v0``: 3 v 3, the agent plays blue robot 0 at the left end; its teammates
run ``teammates`` (the ``pfnav`` strategy by default, its command for robot 0 unused) and
yellow runs ``opponents`` (``chaser``). 40 Hz, 1,200 steps (30 s), ended early by a goal,
as rSoccer's ``VSS-v0`` (and registered with ``max_episode_steps`` 1,200 as it is).

Observation (40 values, ``obs.py``'s scaling, as ``VSS-v0``; the table is
:class:`MatchEnv`'s): the ball's x, y, vx, vy;
each blue robot's x, y, sin θ, cos θ, vx, vy, ω; each yellow robot's x, y, vx, vy, ω.
Action: robot 0's two wheel speeds in [−1, 1]. Reward: +10 for a blue goal, −10 for a
yellow one (terminated); each step, the metres the ball came nearer the yellow goal than
the blue one (× 2), and the metres robot 0 closed on the ball (× 0.5). A free ball puts
the ball on its mark and play goes on.
"""

from __future__ import annotations

import math

import gymnasium
import numpy as np
from gymnasium import spaces

from pfnav import checks
from pfnav.envs import obs as o
from pfnav.envs.reach import ready
from pfnav.envs.world import velocities
from pfnav.soccer.field import CENTRE, LENGTH
from pfnav.soccer.match import Game, MatchConfig
from pfnav.soccer.referee import GOAL_LEFT, GOAL_RIGHT
from pfnav.soccer.strategy import TeamFrame
from pfnav.soccer.teams import make

#: The episode's default length (steps), as registered (``max_episode_steps``).
MAX_EPISODE_STEPS = 1200
#: Who scored, by the referee's call (``info["goal"]``; None for any other call).
_SCORER = {GOAL_RIGHT: "blue", GOAL_LEFT: "yellow"}


def _potential(ball, agent) -> tuple[float, float]:
    """(ball nearer their goal than ours, m), (the agent's distance to the ball, m)."""
    bx, by = ball
    ours = math.hypot(bx, by - CENTRE[1])
    theirs = math.hypot(LENGTH - bx, by - CENTRE[1])
    return ours - theirs, math.hypot(agent[0] - bx, agent[1] - by)


class MatchEnv(gymnasium.Env):
    """3 v 3 with the agent as blue robot 0 (see the module).

    Observation: ``Box(-1.2, 1.2, (40,), float32)``, ``VSS-v0``'s layout and scaling
    (``obs.py``): positions from the field's centre over 0.9 m, velocities over 1.198 m/s,
    turn rates over 1,716 °/s, each clipped to ±1.2; θ the heading from +x, anticlockwise,
    in the field's frame (blue defends the goal at x = 0). Yellow's robots are numbered
    0–2 within their team (the match's robots 3–5); their headings are not given.

    | Num | Observation | Min | Max |
    |-----|-------------|-----|-----|
    | 0 | ball x | -1.2 | 1.2 |
    | 1 | ball y | -1.2 | 1.2 |
    | 2 | ball vx | -1.2 | 1.2 |
    | 3 | ball vy | -1.2 | 1.2 |
    | 4 | blue robot 0 (the agent) x | -1.2 | 1.2 |
    | 5 | blue robot 0 y | -1.2 | 1.2 |
    | 6 | blue robot 0 sin θ | -1 | 1 |
    | 7 | blue robot 0 cos θ | -1 | 1 |
    | 8 | blue robot 0 vx | -1.2 | 1.2 |
    | 9 | blue robot 0 vy | -1.2 | 1.2 |
    | 10 | blue robot 0 ω | -1.2 | 1.2 |
    | 11 | blue robot 1 x | -1.2 | 1.2 |
    | 12 | blue robot 1 y | -1.2 | 1.2 |
    | 13 | blue robot 1 sin θ | -1 | 1 |
    | 14 | blue robot 1 cos θ | -1 | 1 |
    | 15 | blue robot 1 vx | -1.2 | 1.2 |
    | 16 | blue robot 1 vy | -1.2 | 1.2 |
    | 17 | blue robot 1 ω | -1.2 | 1.2 |
    | 18 | blue robot 2 x | -1.2 | 1.2 |
    | 19 | blue robot 2 y | -1.2 | 1.2 |
    | 20 | blue robot 2 sin θ | -1 | 1 |
    | 21 | blue robot 2 cos θ | -1 | 1 |
    | 22 | blue robot 2 vx | -1.2 | 1.2 |
    | 23 | blue robot 2 vy | -1.2 | 1.2 |
    | 24 | blue robot 2 ω | -1.2 | 1.2 |
    | 25 | yellow robot 0 x | -1.2 | 1.2 |
    | 26 | yellow robot 0 y | -1.2 | 1.2 |
    | 27 | yellow robot 0 vx | -1.2 | 1.2 |
    | 28 | yellow robot 0 vy | -1.2 | 1.2 |
    | 29 | yellow robot 0 ω | -1.2 | 1.2 |
    | 30 | yellow robot 1 x | -1.2 | 1.2 |
    | 31 | yellow robot 1 y | -1.2 | 1.2 |
    | 32 | yellow robot 1 vx | -1.2 | 1.2 |
    | 33 | yellow robot 1 vy | -1.2 | 1.2 |
    | 34 | yellow robot 1 ω | -1.2 | 1.2 |
    | 35 | yellow robot 2 x | -1.2 | 1.2 |
    | 36 | yellow robot 2 y | -1.2 | 1.2 |
    | 37 | yellow robot 2 vx | -1.2 | 1.2 |
    | 38 | yellow robot 2 vy | -1.2 | 1.2 |
    | 39 | yellow robot 2 ω | -1.2 | 1.2 |

    Actions: ``Box(-1.0, 1.0, (2,), float32)``, each a wheel's speed as a fraction of
    1.198 m/s (beyond ±1 clipped, below 0.05 m/s stopped, NaN a ``ValueError``).

    | Num | Action | Min | Max |
    |-----|--------|-----|-----|
    | 0 | blue robot 0's left wheel speed | -1 | 1 |
    | 1 | blue robot 0's right wheel speed | -1 | 1 |
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 40}

    def __init__(self, render_mode: str | None = None, teammates: str = "pfnav",
                 opponents: str = "chaser", rate_hz: float = 40.0,
                 max_steps: int = MAX_EPISODE_STEPS):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode: expected 'rgb_array' or None (got {render_mode!r})")
        self.render_mode = render_mode
        # Checked here, not at the first reset (and again by the match's own config).
        self.rate_hz = checks.number(rate_hz, "rate_hz", ge=10.0, le=1000.0)
        self.max_steps = checks.integer(max_steps, "max_steps", ge=1,
                                        le=int(3600 * self.rate_hz) - 1)  # a match's hour
        MatchConfig(seconds=(self.max_steps + 1) / self.rate_hz, blue=teammates,
                    yellow=opponents, rate_hz=self.rate_hz)
        make(teammates, rate_hz, option="teammates")  # a bad name fails here, not in reset
        make(opponents, rate_hz, option="opponents")
        self.teammates, self.opponents = teammates, opponents
        self.observation_space = spaces.Box(-o.CLIP, o.CLIP, (40,), np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (2,), np.float32)
        self.game: Game | None = None
        self.ended = False

    def _observe(self) -> np.ndarray:
        game = self.game
        assert game is not None
        poses, (bx, by), (bvx, bvy) = game.poses, game.ball, game.ball_velocity
        vel = velocities(game.physics)
        speed, turn = o.SPEED, o.TURN
        out = [*o.pos(bx, by), bvx / speed, bvy / speed]
        for k in range(3):
            x, y, th = poses[k]
            vx, vy, w = vel[k]
            out += [*o.pos(x, y), math.sin(th), math.cos(th), vx / speed, vy / speed,
                    w / turn]
        for k in range(3, 6):
            vx, vy, w = vel[k]
            out += [*o.pos(poses[k][0], poses[k][1]), vx / speed, vy / speed, w / turn]
        return o.clipped(out)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """A kick-off (by blue), the places jittered from the seed."""
        super().reset(seed=seed)
        seconds = (self.max_steps + 1) / self.rate_hz
        config = MatchConfig(seconds=seconds, seed=int(self.np_random.integers(2**62)),
                             blue=self.teammates, yellow=self.opponents, rate_hz=self.rate_hz)
        self.game = Game(config)
        self.steps = 0
        self.ended = False
        self._last = _potential(self.game.ball, self.game.poses[0])
        return self._observe(), {}

    def step(self, action):
        """One frame with robot 0's wheels (``ValueError`` for a NaN action; an error
        after the episode ended, until ``reset()``)."""
        game = ready(self)
        call = game.tick({0: o.wheels(action)})
        self.steps += 1
        ball = game.ball
        now = _potential(ball, game.poses[0])
        reward = 2.0 * (now[0] - self._last[0]) + 0.5 * (self._last[1] - now[1])
        terminated = call in (GOAL_LEFT, GOAL_RIGHT)
        if terminated:
            reward += 10.0 if call == GOAL_RIGHT else -10.0
        elif call is not None or game.config.periods == 2:  # else settle() has nothing to do
            game.settle(call)  # a free ball: put down, play on
            if game.ball is not ball:  # put down elsewhere: the potential from there
                now = _potential(game.ball, game.poses[0])
        self._last = now
        truncated = not terminated and self.steps >= self.max_steps
        self.ended = terminated or truncated
        return (self._observe(), float(reward), bool(terminated), bool(truncated),
                {"goal": _SCORER.get(call or "")})

    def render(self):
        """The field from above (``render_mode="rgb_array"``); the agent in red."""
        if self.render_mode != "rgb_array" or self.game is None:
            return None
        from pfnav.envs.render import rgb_array

        colors = ["#d62728", "#1f5fd1", "#1f5fd1"] + ["#e8c21a"] * 3
        return rgb_array(self.game.poses, self.game.ball, colors=colors)


class RolesPolicy:
    """The baseline: the ``pfnav`` strategy's command for robot 0, from the observation
    alone (yellow's headings, which it does not give, taken as 0)."""

    def __init__(self, rate_hz: float = 40.0):
        self.team = make("pfnav", rate_hz)

    def reset(self) -> None:
        """A new episode."""
        self.team.reset()

    def __call__(self, observation) -> np.ndarray:
        """The action for this observation."""
        v = [float(a) for a in observation]
        ball, ball_v = o.unpos(v[0], v[1]), (v[2] * o.SPEED, v[3] * o.SPEED)
        own, own_v, opp, opp_v = [], [], [], []
        for k in range(3):
            j = 4 + 7 * k
            x, y = o.unpos(v[j], v[j + 1])
            own.append((x, y, math.atan2(v[j + 2], v[j + 3])))
            own_v.append((v[j + 4] * o.SPEED, v[j + 5] * o.SPEED))
        for k in range(3):
            j = 25 + 5 * k
            x, y = o.unpos(v[j], v[j + 1])
            opp.append((x, y, 0.0))
            opp_v.append((v[j + 2] * o.SPEED, v[j + 3] * o.SPEED))
        frame = TeamFrame(0.0, own, opp, own_v, opp_v, ball, ball_v, (0, 0))
        left, right = self.team.act(frame)[0]
        return o.action(left, right)
