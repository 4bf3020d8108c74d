"""``pfnav/Reach-v0``: one robot to a rolling ball among five moving robots.

The world is the match's (``soccer``: pymunk, the walls, 40 Hz by default as in rSoccer);
the agent is blue robot 0, the five others wander (each drives to random points of the
field at up to 0.8 m/s, seeded). Observation (31 values, ``obs.py``'s scaling; the table
is :class:`ReachEnv`'s): the ball's x, y, vx, vy; the agent's x, y, sin θ, cos θ, vx, vy,
ω; each other robot's x, y, vx, vy. Action: the two wheel speeds in [−1, 1]. Reward: the
metres the agent closed on the ball this step × 5, +10 when the ball touches it
(terminated), −10 when it touches a robot (terminated); truncated at ``seconds`` (400
steps by default, the ``max_episode_steps`` it is registered with, so that gymnasium's
TimeLimit ends it on the same step). A step after the episode ended (terminated or
truncated) is an error until ``reset()``.
"""

from __future__ import annotations

import math

import gymnasium
import numpy as np
from gymnasium import spaces

from pfnav import checks
from pfnav.envs import obs as o
from pfnav.envs.world import World
from pfnav.robot.drive import DiffDrive
from pfnav.robot.navigator import Navigator
from pfnav.robot.simulate import ball_gap
from pfnav.soccer.field import LENGTH, WIDTH
from pfnav.soccer.match import Game, MatchConfig
from pfnav.soccer.strategy import TeamFrame, drive_at

WANDER = "pfnav.envs.reach:Wander"
#: The agent's touch of the ball: the ball within 2 mm of its footprint.
TOUCH = 0.002
HALF = DiffDrive().half
#: The episode's default length: 10 s at 40 Hz, as registered (``max_episode_steps``).
SECONDS, RATE_HZ = 10.0, 40.0
MAX_EPISODE_STEPS = round(SECONDS * RATE_HZ)


class Wander:
    """Robots that drive to random points of the field at random speeds up to 0.8 m/s;
    ``rng`` (a numpy Generator) is set by the environment."""

    def __init__(self, rate_hz: float = 60.0, robot: DiffDrive | None = None):
        self.robot = DiffDrive() if robot is None else robot
        self.rng = np.random.default_rng(0)
        #: Each robot's point and speed ((x, y), m/s), None before the first.
        self.targets: list = [None, None, None]

    def reset(self) -> None:
        """New targets at the next frame."""
        self.targets = [None, None, None]

    def act(self, frame: TeamFrame) -> list[tuple[float, float]]:
        """Each robot toward its point; a new one within 5 cm of it."""
        return self.commands(frame.own)

    def commands(self, own, agent: bool = False) -> list:
        """``act`` from the team's poses alone (in its own view), which is all it reads;
        with ``agent``, robot 0 is the learner's: its point is kept as before (the draws
        stay in their order) but its command, which the learner's replaces, is None."""
        out: list = []
        targets, robot = self.targets, self.robot
        for k, pose in enumerate(own):
            t = targets[k]
            if t is None or math.hypot(pose[0] - t[0][0], pose[1] - t[0][1]) < 0.05:
                rng = self.rng
                t = targets[k] = ((float(rng.uniform(0.1, LENGTH - 0.1)),
                                   float(rng.uniform(0.1, WIDTH - 0.1))),
                                  float(rng.uniform(0.2, 0.8)))
            out.append(None if agent and k == 0 else drive_at(pose, t[0], t[1], robot))
        return out


def ready(env) -> Game:
    """The environment's game, where a step may be taken: after ``reset()`` and before the
    episode ends (Gymnasium leaves a step after the end undefined; here it is an error,
    not a new episode that says it is not over)."""
    if env.game is None:
        raise gymnasium.error.ResetNeeded(f"{type(env).__name__}.step: call reset() first")
    if env.ended:
        raise gymnasium.error.ResetNeeded(f"{type(env).__name__}.step: the episode ended "
                                          "(terminated or truncated); call reset() first")
    return env.game


def gap(pose, ball) -> float:
    """The distance between the ball's disc and the robot's square footprint (m)."""
    return ball_gap(pose[0], pose[1], math.cos(pose[2]), math.sin(pose[2]), HALF, ball[0],
                    ball[1])


def scatter(rng: np.random.Generator, count: int, gap: float = 0.15,
            margin: float = 0.1) -> list[tuple[float, float]]:
    """``count`` points in the field, ``gap`` apart and ``margin`` off the walls."""
    points: list[tuple[float, float]] = []
    while len(points) < count:
        p = (float(rng.uniform(margin, LENGTH - margin)),
             float(rng.uniform(margin, WIDTH - margin)))
        if all(math.hypot(p[0] - q[0], p[1] - q[1]) >= gap for q in points):
            points.append(p)
    return points


class ReachEnv(gymnasium.Env):
    """One robot to the ball among five wandering robots (see the module).

    Observation: ``Box(-1.2, 1.2, (31,), float32)``, as rSoccer scales ``VSS-v0``'s
    (``obs.py``): positions from the field's centre over 0.9 m, velocities over 1.198 m/s,
    turn rates over 1,716 °/s, each clipped to ±1.2; θ the heading from +x, anticlockwise.
    The robots are numbered as in the match (blue 0–2, yellow 3–5): the agent is robot 0,
    the five others wander.

    | Num | Observation | Min | Max |
    |-----|-------------|-----|-----|
    | 0 | ball x | -1.2 | 1.2 |
    | 1 | ball y | -1.2 | 1.2 |
    | 2 | ball vx | -1.2 | 1.2 |
    | 3 | ball vy | -1.2 | 1.2 |
    | 4 | agent (robot 0) x | -1.2 | 1.2 |
    | 5 | agent y | -1.2 | 1.2 |
    | 6 | agent sin θ | -1 | 1 |
    | 7 | agent cos θ | -1 | 1 |
    | 8 | agent vx | -1.2 | 1.2 |
    | 9 | agent vy | -1.2 | 1.2 |
    | 10 | agent ω | -1.2 | 1.2 |
    | 11 | robot 1 (blue) x | -1.2 | 1.2 |
    | 12 | robot 1 y | -1.2 | 1.2 |
    | 13 | robot 1 vx | -1.2 | 1.2 |
    | 14 | robot 1 vy | -1.2 | 1.2 |
    | 15 | robot 2 (blue) x | -1.2 | 1.2 |
    | 16 | robot 2 y | -1.2 | 1.2 |
    | 17 | robot 2 vx | -1.2 | 1.2 |
    | 18 | robot 2 vy | -1.2 | 1.2 |
    | 19 | robot 3 (yellow) x | -1.2 | 1.2 |
    | 20 | robot 3 y | -1.2 | 1.2 |
    | 21 | robot 3 vx | -1.2 | 1.2 |
    | 22 | robot 3 vy | -1.2 | 1.2 |
    | 23 | robot 4 (yellow) x | -1.2 | 1.2 |
    | 24 | robot 4 y | -1.2 | 1.2 |
    | 25 | robot 4 vx | -1.2 | 1.2 |
    | 26 | robot 4 vy | -1.2 | 1.2 |
    | 27 | robot 5 (yellow) x | -1.2 | 1.2 |
    | 28 | robot 5 y | -1.2 | 1.2 |
    | 29 | robot 5 vx | -1.2 | 1.2 |
    | 30 | robot 5 vy | -1.2 | 1.2 |

    Actions: ``Box(-1.0, 1.0, (2,), float32)``, each a wheel's speed as a fraction of
    1.198 m/s (beyond ±1 clipped, below 0.05 m/s stopped, NaN a ``ValueError``).

    | Num | Action | Min | Max |
    |-----|--------|-----|-----|
    | 0 | agent's left wheel speed | -1 | 1 |
    | 1 | agent's right wheel speed | -1 | 1 |
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 40}

    def __init__(self, render_mode: str | None = None, rate_hz: float = RATE_HZ,
                 seconds: float = SECONDS, ball_speed: float = 1.0):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode: expected 'rgb_array' or None (got {render_mode!r})")
        self.render_mode = render_mode
        # Checked here, not at the first reset (and again by the match's own config).
        self.rate_hz = checks.number(rate_hz, "rate_hz", ge=10.0, le=1000.0)
        self.seconds = checks.number(seconds, "seconds", gt=0.0, le=3599.0)  # a match's hour
        self.ball_speed = checks.number(ball_speed, "ball_speed", ge=0.0, le=10.0)
        MatchConfig(seconds=self.seconds + 1.0, blue=WANDER, yellow=WANDER, rate_hz=self.rate_hz)
        self.max_steps = max(1, int(round(self.seconds * self.rate_hz)))
        self.observation_space = spaces.Box(-o.CLIP, o.CLIP, (31,), np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (2,), np.float32)
        self.game: Game | None = None
        self._world: World | None = None
        self.ended = False

    def _observe(self) -> np.ndarray:
        world = self._world
        assert world is not None
        game, vel = world.game, world.velocities
        poses, (bx, by), (bvx, bvy) = game.poses, game.ball, game.ball_velocity
        x, y, th = poses[0]
        speed = o.SPEED
        out = [*o.pos(bx, by), bvx / speed, bvy / speed, *o.pos(x, y), math.sin(th),
               math.cos(th), vel[0][0] / speed, vel[0][1] / speed, vel[0][2] / o.TURN]
        for k in range(1, 6):
            out += [*o.pos(poses[k][0], poses[k][1]), vel[k][0] / speed, vel[k][1] / speed]
        return o.clipped(out)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """A new scene: seven places ``scatter``-ed, headings at random, the ball rolling
        at up to ``ball_speed``."""
        super().reset(seed=seed)
        rng = self.np_random
        points = scatter(rng, 7)
        poses = [(p[0], p[1], float(rng.uniform(-math.pi, math.pi))) for p in points[:6]]
        angle, speed = rng.uniform(-math.pi, math.pi), rng.uniform(0.0, self.ball_speed)
        ball_v = (float(speed * math.cos(angle)), float(speed * math.sin(angle)))
        config = MatchConfig(seconds=self.seconds + 1.0, seed=int(rng.integers(2**62)),
                             blue=WANDER, yellow=WANDER, rate_hz=self.rate_hz)
        self.game = Game(config, start=(poses, points[6], ball_v))
        for team in self.game.teams:
            team.rng = np.random.default_rng(int(rng.integers(2**62)))  # type: ignore[attr-defined]
        self._world = World(self.game)
        self.steps = 0
        self.ended = False
        self._gap = gap(self.game.poses[0], self.game.ball)
        return self._observe(), {}

    def step(self, action):
        """One frame with the agent's wheels (``ValueError`` for a NaN action)."""
        ready(self)
        world = self._world
        assert world is not None
        agent = o.wheels(action)
        contacts = world.physics.contacts
        touches = len(contacts)
        call = world.step(agent)  # Game.tick({0: agent}), lean (envs/world.py)
        self.steps += 1
        game = world.game
        now = gap(game.poses[0], game.ball)
        reward = 5.0 * (self._gap - now)
        self._gap = now
        hit = len(contacts) > touches and any(0 in c[1:3] for c in contacts[touches:])
        reached = now <= TOUCH
        terminated = reached or hit or call is not None and call.startswith("goal")
        if reached:
            reward += 10.0
        elif hit:
            reward -= 10.0
        truncated = not terminated and self.steps >= self.max_steps
        self.ended = terminated or truncated
        info = {"reached": reached, "collision": hit and not reached}
        return self._observe(), float(reward), bool(terminated), bool(truncated), info

    def render(self):
        """The field from above (``render_mode="rgb_array"``)."""
        if self.render_mode != "rgb_array" or self.game is None:
            return None
        from pfnav.envs.render import rgb_array

        colors = ["#d62728"] + ["#7f7f7f"] * 5
        return rgb_array(self.game.poses, self.game.ball, colors=colors)


class NavigatorPolicy:
    """The baseline: pfnav's Navigator, from the observation alone (the scaled positions
    and velocities read back), to the ball among the five robots."""

    def __init__(self, rate_hz: float = 40.0):
        self.navigator = Navigator(DiffDrive(), rate_hz, escape=False)

    def reset(self) -> None:
        """A new episode."""
        self.navigator.reset()

    def __call__(self, observation) -> np.ndarray:
        """The action for this observation."""
        v = [float(a) for a in observation]
        ball = o.unpos(v[0], v[1])
        ball_v = (v[2] * o.SPEED, v[3] * o.SPEED)
        x, y = o.unpos(v[4], v[5])
        pose = (x, y, math.atan2(v[6], v[7]))
        others, speeds = [], []
        for k in range(5):
            j = 11 + 4 * k
            others.append(o.unpos(v[j], v[j + 1]))
            speeds.append((v[j + 2] * o.SPEED, v[j + 3] * o.SPEED))
        cmd = self.navigator.step(pose, ball, others, speeds, ball_v)
        return o.action(cmd.left, cmd.right)
