"""The step API: each piece alone, against a brute-force replica of what it must do."""

import hashlib
import math

import numpy as np
import pytest

import pfnav
from pfnav.planners.step import (
    HEADING_CHORD,
    ChordHeading,
    Goal,
    ProgressWindow,
    step,
)
from pfnav.scenarios.random import random_soccer_scenes


def test_a_step_is_delta_along_the_force():
    x, y = step(0.5, 0.25, 3.0, -4.0, 0.01)
    assert (x, y) == (0.5 + 0.01 * 3.0 / 5.0, 0.25 + 0.01 * -4.0 / 5.0)
    assert math.hypot(x - 0.5, y - 0.25) == pytest.approx(0.01, rel=1e-15)
    # Any force of any size gives a step of exactly δ: only its direction counts.
    for fx, fy in [(1e-150, 0.0), (1e150, 1e150), (-2.0, 0.0)]:
        x, y = step(0.0, 0.0, fx, fy, 0.002)
        assert math.hypot(x, y) == pytest.approx(0.002, rel=1e-12)


@pytest.mark.parametrize("fx,fy", [(0.0, 0.0), (-0.0, 0.0), (math.nan, 1.0),
                                   (math.inf, 0.0), (1e300, 1e300), (1e-300, 0.0)])
def test_no_direction_no_step(fx, fy):
    # A zero force is a local minimum; NaN and overflowing forces give no direction
    # either, nor one whose square underflows (the reference and the kernel alike).
    assert step(0.3, 0.3, fx, fy, 0.001) is None


def test_the_goal_test_is_inclusive_at_the_tolerance():
    g = Goal(1.0, 1.0, 0.5)
    assert g.reached(1.5, 1.0) and g.reached(1.0, 0.5) and g.reached(1.0, 1.0)
    assert not g.reached(1.5000001, 1.0)
    assert not Goal(0.0, 0.0, 1e-3).reached(1e-3, 1e-3)


def reference_headings(xy, theta0, delta):
    """The chord heading as it was written before the step API: an index walk over the
    whole path (the tail j advances while q_{j+1} is a chord away from q_i)."""
    reach = (HEADING_CHORD * delta) ** 2
    out = [theta0]
    j = 0
    for i in range(1, len(xy)):
        while j + 1 < i and ((xy[i, 0] - xy[j + 1, 0]) ** 2
                             + (xy[i, 1] - xy[j + 1, 1]) ** 2) >= reach:
            j += 1
        dx, dy = xy[i, 0] - xy[j, 0], xy[i, 1] - xy[j, 1]
        out.append(out[-1] if dx * dx + dy * dy < (0.5 * delta) ** 2 else math.atan2(dy, dx))
    return np.array(out)


@pytest.mark.parametrize("seed", range(5))
def test_chord_heading_equals_the_index_walk_on_random_paths(seed):
    rng = np.random.default_rng(seed)
    delta = 0.001
    # Runs, dithers and U-turns: steps of δ in directions that wander, flip and stall.
    angles = np.cumsum(rng.normal(0, 0.3, 3000))
    angles[rng.random(3000) < 0.2] += math.pi
    steps = delta * np.column_stack([np.cos(angles), np.sin(angles)])
    steps[rng.random(3000) < 0.05] = 0.0
    xy = np.vstack([[0.5, 0.5], 0.5 + np.cumsum(steps, axis=0)])
    heading = ChordHeading(0.5, 0.5, 0.3, delta, capacity=None)
    got = [0.3] + [heading.push(float(x), float(y)) for x, y in xy[1:]]
    np.testing.assert_array_equal(got, reference_headings(xy, 0.3, delta))


def test_chord_heading_is_tangent_on_a_line_and_keeps_still():
    h = ChordHeading(0.0, 0.0, 1.0, 0.01)
    assert h.push(0.001, 0.0) == 1.0  # shorter than δ/2: the start's heading stays
    for k in range(2, 40):
        theta = h.push(0.01 * k, 0.01 * k)
    assert theta == pytest.approx(math.pi / 4)
    # Dithering by ±δ/2 about the end turns it by a few degrees at most: the chord is
    # 10 δ long, and reaches back past the dither.
    for k in range(200):
        wobble = 0.005 * (-1) ** k
        theta = h.push(0.39 + wobble, 0.39 - wobble)
        assert abs(theta - math.pi / 4) < math.radians(5)


def test_chord_heading_memory_is_bounded():
    h = ChordHeading(0.0, 0.0, 0.0, 0.01, capacity=64)
    for k in range(100_000):  # a robot held still for half an hour of 60 Hz frames
        h.push(0.001 * (k % 2), 0.0)
    assert len(h._points) <= 64


@pytest.mark.parametrize("window,ratio", [(200, 0.05), (10, 0.5), (1, 0.1)])
def test_progress_equals_the_window_test_and_its_memory_is_fixed(window, ratio):
    rng = np.random.default_rng(window)
    delta = 0.001
    detector = ProgressWindow(window, ratio)
    # A walk that slows down until it only dithers.
    speed = np.linspace(1.0, 0.0, 4000)[:, None]
    xy = np.vstack([[0.2, 0.2], 0.2 + np.cumsum(speed * rng.normal(0, delta, (4000, 2)), 0)])
    progress = detector.tracker(0.2, 0.2, delta)
    below = detector.threshold(delta)
    for i in range(1, len(xy)):
        stuck = progress.push(float(xy[i, 0]), float(xy[i, 1]))
        expected = i >= window and ((xy[i, 0] - xy[i - window, 0]) ** 2
                                    + (xy[i, 1] - xy[i - window, 1]) ** 2) < below * below
        assert stuck == expected, i
        if stuck:
            assert progress.trap() == detector.trap_location(xy[: i + 1])
            break
    else:
        pytest.fail("the walk never stalled")
    assert len(progress._ring) == window + 1


# The paths of the built-in and some random scenes, by the readable reference, before the
# step API replaced its loop: SHA-256 of the x and y columns (IEEE arithmetic only: the
# same bytes on any machine). The step API must leave every one unchanged.
BEFORE = {
    "paper-1": "0aacdaa92f4b2c37", "paper-2": "0634353c902e6b51", "paper-3": "a1a52beff0bbe742",
    "soccer-7-0": "482a83b270d4c8e5", "soccer-7-1": "78b2bdf4cbe80128", "soccer-7-2": "288ee7f6142d0889",
}


def _digest(path):
    return hashlib.sha256(np.ascontiguousarray(path[:, :2]).tobytes()).hexdigest()[:16]


@pytest.mark.parametrize("engine", ["reference", "kernel"])
def test_the_descent_gives_the_paths_it_gave_before_the_step_api(engine):
    scenes = [pfnav.load_scenario(f"paper-{i}") for i in (1, 2, 3)]
    scenes += random_soccer_scenes(3, seed=7)
    got = {s.name: _digest(pfnav.plan(s, engine=engine).path) for s in scenes}
    assert got == BEFORE
