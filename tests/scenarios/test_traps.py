"""Structured traps: seeded, valid, trapping; and every method on each of them."""

import math

import numpy as np
import pytest

from pfnav import Outcome
from pfnav.geometry import body_distance
from pfnav.planners import METHODS
from pfnav.planners.chain import first_collision
from pfnav.planners.shortest import scenario_reference
from pfnav.scenarios.model import PAPER_D0, ROBOT_SIZE
from pfnav.scenarios.schema import check_placement
from pfnav.scenarios.traps import TRAPS, gap_wall, near_ball, trap_scenes

# One seed per kind for the all-methods test; max_steps keeps the escapes' budget small.
CASES = {"barrier": 0, "u": 0, "gap-wall": 5, "near-ball": 0}


@pytest.mark.parametrize("kind", list(TRAPS))
def test_traps_are_seeded_and_valid(kind):
    a = trap_scenes(kind, 3, seed=7)
    b = trap_scenes(kind, 3, seed=7)
    c = trap_scenes(kind, 3, seed=8)
    assert [s.to_mapping() for s in a] == [s.to_mapping() for s in b]
    assert [s.to_mapping() for s in a] != [s.to_mapping() for s in c]
    for s in a:
        check_placement(s)  # raises on a start or ball in a body or off the field
        assert first_collision(s.world(), np.array([s.start])) is None


@pytest.mark.parametrize("kind", ["barrier", "u"])
def test_barrier_and_u_trap_the_papers_method(kind):
    scenes = trap_scenes(kind, 4, seed=1)
    trapped = [METHODS["paper"].run(s).outcome is Outcome.LOCAL_MINIMUM for s in scenes]
    assert all(trapped)
    for s in scenes:  # and yet a way exists
        assert scenario_reference(s).solvable
        centers = np.array([o.center for o in s.obstacles])
        assert (np.linalg.norm(centers - s.start[:2], axis=1) >= PAPER_D0 - 1e-12).all()


def test_gap_wall_gap_is_in_range_and_the_wall_spans_the_field():
    for seed in range(5):
        s = gap_wall(seed)
        ys = sorted(o.center[1] for o in s.obstacles)
        gaps = np.diff(ys) - ROBOT_SIZE
        wide = gaps[gaps > 1e-9]
        assert len(wide) == 1 and 1.1 * ROBOT_SIZE - 1e-9 <= wide[0] <= 3.0 * ROBOT_SIZE + 1e-9
        assert ys[0] - ROBOT_SIZE / 2 <= 0.0 and ys[-1] + ROBOT_SIZE / 2 >= s.field_size[1]
        x = s.obstacles[0].center[0]
        assert s.start[0] < x < s.goal[0]


def test_near_ball_puts_the_ball_within_d0_of_a_robot_or_a_wall():
    for seed in range(8):
        s = near_ball(seed)
        centers = np.array([o.center for o in s.obstacles])
        to_robot = np.linalg.norm(centers - np.array(s.goal), axis=1).min()
        length, width = s.field_size
        to_wall = min(s.goal[0], length - s.goal[0], s.goal[1], width - s.goal[1])
        assert min(to_robot, to_wall) <= PAPER_D0 + 1e-12
        d, _ = body_distance(s.obstacle_arrays(), s.goal)
        assert d.min() > 0


@pytest.fixture(scope="module")
def trap_results():
    out = {}
    for kind, seed in CASES.items():
        s = TRAPS[kind](seed).replace(max_steps=3000)
        ref = scenario_reference(s)
        # The escapes' budget is 10·max_steps over all their tries: keep it small here.
        steps = {"random-walk": 800, "virtual-obstacle": 800}
        out[kind] = (s, ref, {m: METHODS[m].run(s.replace(method=m, max_steps=steps.get(m, 3000)))
                              for m in METHODS})
    return out


@pytest.mark.parametrize("kind", list(CASES))
def test_every_method_on_each_trap(trap_results, kind):
    s, ref, results = trap_results[kind]
    assert ref.solvable
    for name, r in results.items():
        assert r.path.shape[1] == 3 and np.isfinite(r.path).all()
        if r.reached:
            assert math.dist(r.final[:2], s.goal) <= s.tolerance
            assert first_collision(s.world(), r.path) is None, name
    # The global methods reach the ball on every trap that has a way.
    for name in ("navfn", "harmonic", "subgoals"):
        assert results[name].reached, (kind, name, results[name].summary())


def test_harmonic_retries_on_a_finer_grid_when_a_narrow_gap_creases_its_field():
    s = trap_scenes("gap-wall", 14, 0)[13]  # a gap about 1.5 robot widths
    r = METHODS["harmonic"].run(s.replace(method="harmonic"))
    assert r.reached and r.diagnostics["attempts"] == 2 and r.diagnostics["grid_step"] == 0.005
    assert first_collision(s.world(), r.path) is None
