"""The environments' observation and action tables (their docstrings, rSoccer's
``Num | Observation | Min | Max``) say what the observation holds: a row per value, in
order, each row's quantity the value at its index, so a changed layout fails here."""

import math
import re

import numpy as np
import pytest

from pfnav.envs import MatchEnv, ReachEnv
from pfnav.envs import obs as o

ROW = re.compile(r"^\s*\|\s*(\d+)\s*\|\s*([^|]+?)\s*\|\s*(-?[\d.]+)\s*\|\s*(-?[\d.]+)\s*\|\s*$")
#: A row's label: whose (the ball, the agent, a robot by the env's numbering) and what.
LABEL = re.compile(r"^(?P<who>ball|agent|robot (?P<k>\d)|(?P<team>blue|yellow) robot "
                   r"(?P<j>\d))(?: \([^)]*\))? (?P<what>x|y|sin θ|cos θ|vx|vy|ω)$")


def table(doc: str, header: str) -> list[tuple[int, str, float, float]]:
    """The rows of the table whose header line starts ``| Num | header``."""
    lines = doc.splitlines()
    start = next(i for i, line in enumerate(lines)
                 if re.match(rf"^\s*\|\s*Num\s*\|\s*{header}\s*\|", line))
    rows = []
    for line in lines[start + 2:]:
        m = ROW.match(line)
        if not m:
            break
        rows.append((int(m[1]), m[2], float(m[3]), float(m[4])))
    return rows


def robot_index(m: re.Match, env) -> int | None:
    """The match's robot index (0-5) a row's label names, or None for the ball."""
    if m["who"] == "ball":
        return None
    if m["who"] == "agent":
        return 0
    if m["k"] is not None:
        return int(m["k"])
    return int(m["j"]) + (3 if m["team"] == "yellow" else 0)


def expected(label: str, env) -> float:
    """The value a row's label names, from the game's state and ``obs.py``'s scaling."""
    m = LABEL.match(label)
    assert m, f"a row's label not understood: {label!r}"
    game, what = env.game, m["what"]
    k = robot_index(m, env)
    if k is None:
        place, speed = game.ball, game.ball_velocity
        theta = rate = math.nan
    else:
        pose, vel = game.poses[k], game.physics.velocities()[k]
        place, speed, theta, rate = pose[:2], vel[:2], pose[2], vel[2]
    values = {"x": o.pos(*place)[0], "y": o.pos(*place)[1], "sin θ": math.sin(theta),
              "cos θ": math.cos(theta), "vx": speed[0] / o.SPEED, "vy": speed[1] / o.SPEED,
              "ω": rate / o.TURN}
    return values[what]


@pytest.mark.parametrize("make", [ReachEnv, MatchEnv])
def test_the_observation_table_has_a_row_per_value_in_order_within_the_space(make):
    env = make()
    rows = table(type(env).__doc__, "Observation")
    size = env.observation_space.shape[0]
    assert len(rows) == size
    assert [r[0] for r in rows] == list(range(size))
    for num, _, lo, hi in rows:
        assert env.observation_space.low[num] <= lo < hi <= env.observation_space.high[num]


@pytest.mark.parametrize("make", [ReachEnv, MatchEnv])
def test_each_row_names_the_value_at_its_index(make):
    env = make()
    env.reset(seed=5)
    for _ in range(12):  # moving: velocities and turn rates that are not 0
        observation, *_ = env.step(np.array([0.9, 0.4], dtype=np.float32))
    rows = table(type(env).__doc__, "Observation")
    want = np.clip(np.array([expected(label, env) for _, label, _, _ in rows],
                            dtype=np.float32), -o.CLIP, o.CLIP)
    assert np.abs(want).max() > 0.05
    assert np.array_equal(observation, want)


@pytest.mark.parametrize("make", [ReachEnv, MatchEnv])
def test_the_action_table_has_the_two_wheels_in_the_space(make):
    env = make()
    rows = table(type(env).__doc__, "Action")
    assert [(r[0], r[2], r[3]) for r in rows] == [(0, -1.0, 1.0), (1, -1.0, 1.0)]
    assert "left" in rows[0][1] and "right" in rows[1][1]
    assert env.action_space.shape == (len(rows),)
