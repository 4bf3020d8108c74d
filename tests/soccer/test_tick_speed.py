"""The match tick's fast paths (issue 31 target 1): the physics reads, sets and steps its
bodies through Chipmunk's own functions, not pymunk's Python properties and
``Space.step``; a team's plain float pairs are checked without NumPy; each gives what the
slower path gave, to the bit (``tools/match_digests.py`` holds whole matches)."""

import math

import numpy as np
import pymunk
import pytest

import pfnav.soccer.commands as commands
from pfnav.soccer.match import Game, MatchConfig
from pfnav.soccer.physics import Physics
from pfnav.soccer.referee import kick_off


def _refuse(*args, **kwargs):
    raise AssertionError("the slow path was taken")


def _moving_physics() -> Physics:
    p = Physics()
    p.place(np.asarray(kick_off(True)[0]), (0.75, 0.65), (0.8, -0.4))
    return p


def _slow_step(p: Physics, commands) -> None:
    """``Physics.step`` as it was written on pymunk's properties (the code before)."""
    robot, dt = p.robot, p.dt
    wheels = p.wheels
    speeds = []
    from pfnav.robot.drive import limit

    for k in range(len(p.bodies)):
        left, right = limit(float(commands[k][0]), float(commands[k][1]), wheels[k, 0],
                            wheels[k, 1], robot, dt)
        wheels[k] = left, right
        speeds.append((0.5 * (left + right), (right - left) / robot.track))
    p._wheels[:] = wheels.ravel().tolist()
    for body, control, (v, omega) in zip(p.bodies, p.controls, speeds):
        a = body.angle + 0.5 * omega * dt
        control.velocity = (v * math.cos(a), v * math.sin(a))
        control.angular_velocity = omega
    h = dt / p.substeps
    for _ in range(p.substeps):
        p.space.step(h)
        bvx, bvy = p.ball.velocity
        s = math.hypot(bvx, bvy)
        if s > 0.0:
            kept = (s - p.rolling * h) / s
            p.ball.velocity = (bvx * kept, bvy * kept) if kept > 0.0 else (0.0, 0.0)
    p.tick += 1


def test_a_physics_tick_goes_through_no_pymunk_property_nor_space_step(monkeypatch):
    p = _moving_physics()
    for name in ("velocity", "angle", "position", "angular_velocity"):
        monkeypatch.setattr(pymunk.Body, name, property(_refuse, _refuse))
    monkeypatch.setattr(pymunk.Space, "step", _refuse)
    for _ in range(30):
        p.step([(1.0, 0.5)] * 6)
        p.state()
    assert p.tick == 30


def test_the_fast_physics_tick_is_the_one_on_pymunks_properties_to_the_bit():
    fast, slow = _moving_physics(), _moving_physics()
    rng = np.random.default_rng(4)
    for _ in range(240):  # robots into each other and the walls, the ball rolling
        commands = rng.uniform(-1.5, 1.5, (6, 2)).tolist()
        fast.step(commands)
        _slow_step(slow, commands)
        assert fast.state() == slow.state()
        assert fast.velocities() == slow.velocities()
    np.testing.assert_array_equal(fast.wheels, slow.wheels)
    assert fast.wheels.shape == (6, 2) and fast.contacts == slow.contacts


def test_plain_float_pairs_skip_numpy_and_anything_else_takes_its_check(monkeypatch):
    game = Game(MatchConfig(seconds=1.0, blue="chaser", yellow="chaser"))
    monkeypatch.setattr(commands.np, "asarray", _refuse)
    game.tick()  # chaser gives a list of tuples of floats
    assert all(type(v) is float for c in game.commands for v in c)
    monkeypatch.undo()
    plain = [(0.1, -0.2), (0.3, 0.4), (-0.5, 0.6)]
    assert commands.plain(plain) == plain and commands.plain(tuple(plain)) == plain
    for other in ([(1, 0.0), (0.0, 0.0), (0.0, 0.0)],  # an int: NumPy's check makes a float
                  [[0.1, 0.2], (0.0, 0.0), (0.0, 0.0)],  # a list pair
                  [(np.float64(0.1), 0.2), (0.0, 0.0), (0.0, 0.0)],
                  [(math.nan, 0.0), (0.0, 0.0), (0.0, 0.0)],
                  [(math.inf, -math.inf), (0.0, 0.0), (0.0, 0.0)],
                  [(1e308, 1e308), (0.0, 0.0), (0.0, 0.0)],  # finite, its sum not
                  [(0.0, 0.0)] * 2, np.zeros((3, 2)), "abc", None):
        assert commands.plain(other) is None


@pytest.mark.parametrize("pairs, taken", [
    ([(1, 0), (0.5, 0.5), (0.0, 0.0)], [(1.0, 0.0), (0.5, 0.5), (0.0, 0.0)]),
    ([(1e308, 1e308), (0.0, 0.0), (0.0, 0.0)], [(1e308, 1e308), (0.0, 0.0), (0.0, 0.0)]),
])
def test_pairs_off_the_fast_path_are_taken_as_before(monkeypatch, pairs, taken):
    game = Game(MatchConfig(seconds=1.0, blue="chaser", yellow="chaser"))
    monkeypatch.setattr(game.teams[0], "act", lambda frame: pairs)
    game.tick()
    assert game.commands[:3] == taken
    assert all(type(v) is float for c in game.commands for v in c)
