"""The Navigator's field in one compiled call (``compiled/lookahead.direction``): the same
bits as its Python (``Field.predicted`` and the look-ahead's ``py_func``), CPython's
``hypot`` included."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pfnav.planners import field_core
from pfnav.planners.compiled import lookahead
from pfnav.robot.field import Field


def _bits(values) -> list[int]:
    return np.asarray(values, dtype=np.float64).view(np.int64).tolist()


@pytest.mark.parametrize("scale", [1e-3, 1.0, 1.5, 1e4, 1e-300, 1e300])
def test_the_compiled_hypot_is_pythons_to_the_bit(scale):
    # numba's own math.hypot (libm's) differs from CPython's in ~0.6 % of these pairs.
    rng = np.random.default_rng(int(-math.log10(scale)) + 400)
    a = rng.uniform(-scale, scale, 200_000)
    b = rng.uniform(-scale, scale, 200_000) * rng.choice([1.0, 1e-3, 1e-9], 200_000)
    got = [lookahead.exact_hypot(x, y) for x, y in zip(a.tolist()[:2000], b.tolist()[:2000])]
    want = [math.hypot(x, y) for x, y in zip(a.tolist()[:2000], b.tolist()[:2000])]
    assert _bits(got) == _bits(want)
    many = _many_hypots(a, b)
    assert _bits(many) == _bits([math.hypot(x, y) for x, y in zip(a.tolist(), b.tolist())])


def _many_hypots(a, b):
    import numba

    @numba.njit
    def run(a, b, out):
        for i in range(a.size):
            out[i] = lookahead.exact_hypot(a[i], b[i])

    out = np.empty_like(a)
    run(a, b, out)
    return out


@pytest.mark.parametrize("x, y", [(0.0, 0.0), (-0.0, 3.0), (math.inf, math.nan),
                                  (math.nan, -math.inf), (math.nan, 1.0), (5e-324, 5e-324),
                                  (1e-310, 3e-309), (1e308, 1e308), (-3.0, 4.0), (1.0, 0.0)])
def test_the_compiled_hypot_keeps_pythons_edges(x, y):
    got, want = lookahead.exact_hypot(x, y), math.hypot(x, y)
    assert _bits([got]) == _bits([want]) or (math.isnan(got) and math.isnan(want))


def test_the_compiled_prediction_is_the_pythons_own_code():
    # One source: the compiled prediction is field_core.predict's code object, with only
    # its ``hypot`` bound to the exact one (and the Python's is math.hypot).
    assert lookahead.predict.py_func.__code__ is field_core.predict.__code__
    assert lookahead.predict.py_func.__globals__["hypot"] is lookahead.exact_hypot
    assert field_core.hypot is math.hypot


def _field(engine: str, **settings) -> Field:
    base = {"xi": 1.0, "eta": 0.005, "d0": 0.15, "barrier_n": 0, "walls": False,
            "field_size": (1.5, 1.3), "horizon": 0.5, "relative_velocity": False,
            "brake": 2.0, "steps": 5, "step": 0.01}
    return Field(**{**base, **settings}, engine=engine)


@pytest.mark.parametrize("settings", [{}, {"relative_velocity": True}, {"walls": True},
                                      {"barrier_n": 2, "relative_velocity": True},
                                      {"d0": 0.4, "horizon": 1.0, "steps": 9}])
def test_one_compiled_call_gives_the_pythons_direction_to_the_bit(settings):
    kernel, reference = _field("auto", **settings), _field("reference", **settings)
    rng = np.random.default_rng(31)
    for k in range(400):
        x, y = (float(v) for v in rng.uniform(0.02, 1.28, 2))
        theta, v = float(rng.uniform(-3.2, 3.2)), float(rng.uniform(-1.2, 1.2))
        gx, gy = (float(v) for v in rng.uniform(0.0, 1.3, 2))
        n = int(rng.integers(0, 6))
        # Obstacles near the robot (inside d0, often), some on it, some far.
        flat = (np.array([x, y] * n) + rng.normal(0.0, 0.12, 2 * n)).tolist()
        if n and k % 7 == 0:
            flat[0], flat[1] = x, y
        speeds = None if k % 3 == 0 else rng.uniform(-1.0, 1.0, 2 * n).tolist()
        if speeds and k % 5 == 0:
            speeds[0] = speeds[1] = 0.0
        ditch = None
        if k % 4 == 1:
            a = float(rng.uniform(-3.2, 3.2))
            ditch = (math.cos(a), math.sin(a), gx + 0.05, gy - 0.03, 0.09, 20.0)
        got = kernel.direction(x, y, theta, gx, gy, None, flat, speeds, v, ditch)
        want = reference.direction(x, y, theta, gx, gy, None, flat, speeds, v, ditch)
        assert _bits(got) == _bits(want), (k, settings)
        assert got[2] == reference.predicted(x, y, theta, flat, speeds, v)[1]
    assert kernel._kernel is lookahead.direction


@pytest.mark.parametrize("approach", [None, "stage", "univector", "ditch"])
def test_a_compiled_navigator_steps_as_its_python_among_moving_robots(approach):
    # The whole step, kernel against reference: the field's one call, and the window
    # given the arrays that call made (not made again), the same commands to the bit.
    from pfnav.robot.navigator import Navigator

    kernel = Navigator(approach=approach) if approach else Navigator()
    reference = (Navigator(approach=approach, engine="reference") if approach
                 else Navigator(engine="reference"))
    rng = np.random.default_rng(37)
    reused = 0
    for k in range(300):
        pose = (float(rng.uniform(0.05, 1.45)), float(rng.uniform(0.05, 1.25)),
                float(rng.uniform(-3.1, 3.1)))
        ball = (float(rng.uniform(0.1, 1.4)), float(rng.uniform(0.1, 1.2)))
        n = int(rng.integers(0, 6))
        others = (np.array(pose[:2] * n) + rng.normal(0.0, 0.1, 2 * n)).reshape(-1, 2)
        speeds = rng.uniform(-0.8, 0.8, (n, 2))
        ball_v = tuple(float(v) for v in rng.uniform(-0.5, 0.5, 2)) if k % 2 else None
        turn = float(rng.uniform(-3.1, 3.1)) if approach else None
        a = kernel.step(pose, ball, others.tolist(), speeds.tolist(), ball_v, approach=turn)
        b = reference.step(pose, ball, others.tolist(), speeds.tolist(), ball_v,
                           approach=turn)
        assert _bits([a.left, a.right]) == _bits([b.left, b.right]), (k, approach)
        reused += kernel.field.arrays is not None and kernel.field.arrays[0] == others.ravel().tolist()
    assert reused > 0 or approach == "univector"
