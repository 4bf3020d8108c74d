"""Reach-v0's lean step (``envs/world.py``) is the match's own tick to the bit: a game
stepped by ``World.step`` beside its twin stepped by ``Game.tick``, the same seed and the
same wheels, agree on every pose, velocity, touch and call; and the actions' fast reading
(``obs.wheels``) gives what ``np.asarray`` gives."""

import math

import numpy as np
import pytest

from pfnav.envs import ReachEnv
from pfnav.envs import obs as o
from pfnav.envs.world import velocities


@pytest.mark.parametrize("seed", [0, 3])
def test_the_lean_step_is_the_game_tick(seed):
    lean, twin = ReachEnv(), ReachEnv()
    lean.reset(seed=seed)
    twin.reset(seed=seed)
    world, game = lean._world, twin.game
    rng = np.random.default_rng(seed)
    calls = set()
    for _ in range(600):
        agent = tuple(float(v) for v in rng.uniform(-1.2, 1.2, 2))
        a, b = world.step(agent), game.tick({0: agent})
        calls.add(a)
        assert a == b
        assert world.game.poses == game.poses and world.game.ball == game.ball
        assert world.game.ball_velocity == game.ball_velocity
        assert world.velocities == game.physics.velocities() == velocities(game.physics)
        assert world.physics.contacts == game.physics.contacts
        assert world.physics.wheels.tolist() == game.physics.wheels.tolist()
    assert world.physics.contacts  # robots touched: the callbacks ran in both
    assert world.game.ticks == game.ticks == world.physics.tick == 600


@pytest.mark.parametrize("action", [
    [0.5, -0.25], [1.5, -7.0], [math.inf, -math.inf], [0.03, -0.03], [-0.0, 0.0],
    [1.0, -1.0], [0.0417, -0.0418]])
@pytest.mark.parametrize("kind", ["float32", "float64", "list", "row", "float16"])
def test_an_action_reads_the_same_whatever_its_form(action, kind):
    given = {"float32": lambda a: np.array(a, dtype=np.float32),
             "float64": lambda a: np.array(a, dtype=np.float64),
             "list": lambda a: list(a),
             "row": lambda a: np.array([a], dtype=np.float32),
             "float16": lambda a: np.array(a, dtype=np.float16)}[kind](action)
    reference = np.clip(np.asarray(given, dtype=float).reshape(2), -1.0, 1.0) * o.SPEED
    expected = tuple(0.0 if abs(v) < o.DEAD else float(v) for v in reference)
    got = o.wheels(given)
    assert got == expected and all(type(v) is float for v in got)
    assert [math.copysign(1.0, v) for v in got] == [math.copysign(1.0, v) for v in expected]


@pytest.mark.parametrize("given", [np.array([np.nan, 0.2], dtype=np.float32),
                                   [0.1, float("nan")], np.array([[0.0, np.nan]])])
def test_a_nan_action_is_refused_in_every_form(given):
    with pytest.raises(ValueError, match="not NaN"):
        o.wheels(given)


def test_the_clipped_observation_is_np_clip_s():
    edges = [1.3, -1.3, 1.2, -1.2, 1.19999999, 0.5, -0.0, 1e9, -1e9, 1.2000000476837158,
             1.2 + 2e-16, -1.2000000476837158, 1.1999999284744263, 1.19999995]
    rng = np.random.default_rng(0)
    for values in [edges] + [list(rng.choice(edges + list(rng.uniform(-2, 2, 8)), 31))
                             for _ in range(200)]:
        got = o.clipped(values)
        assert got.dtype == np.float32
        expected = np.clip(np.asarray(values, dtype=np.float32), -1.2, 1.2)
        assert got.tobytes() == expected.tobytes()
