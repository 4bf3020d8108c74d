import math

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import pfnav.envs
from pfnav.envs import MatchEnv, NavigatorPolicy, ReachEnv, RolesPolicy
from pfnav.envs import obs as o
from pfnav.errors import PfnavError

IDS = ["pfnav/Reach-v0", "pfnav/Match-v0"]


@pytest.mark.slow
@pytest.mark.parametrize("env_id", IDS)
def test_check_env_passes_and_render_draws_the_field(env_id):
    env = gymnasium.make(env_id, render_mode="rgb_array")
    check_env(env.unwrapped)
    env.reset(seed=0)
    image = env.render()
    assert image.dtype == np.uint8 and image.ndim == 3 and image.shape[2] == 3
    assert image.std() > 10  # a drawing, not a blank


@pytest.mark.parametrize("env_id", IDS)
def test_reset_with_a_seed_is_deterministic_and_seeds_differ(env_id):
    env = gymnasium.make(env_id)
    a, _ = env.reset(seed=3)
    steps_a = [env.step(np.array([0.5, 0.3], dtype=np.float32))[0] for _ in range(20)]
    b, _ = env.reset(seed=3)
    steps_b = [env.step(np.array([0.5, 0.3], dtype=np.float32))[0] for _ in range(20)]
    assert np.array_equal(a, b) and all(np.array_equal(x, y) for x, y in zip(steps_a, steps_b))
    c, _ = env.reset(seed=4)
    assert not np.array_equal(a, c)


def test_observations_follow_the_vss_v0_scaling():
    env = ReachEnv()
    ob, _ = env.reset(seed=1)
    game = env.game
    assert ob.shape == (31,) and ob.dtype == np.float32
    assert ob[0] == pytest.approx((game.ball[0] - 0.75) / 0.9, abs=1e-6)
    x, y, th = game.poses[0]
    assert ob[4:8] == pytest.approx([(x - 0.75) / 0.9, (y - 0.65) / 0.9, math.sin(th),
                                     math.cos(th)], abs=1e-6)
    assert o.wheels([1.0, -0.02]) == (pytest.approx(1.198), 0.0)  # the dead band
    assert o.unpos(*o.pos(0.2, 1.1)) == pytest.approx((0.2, 1.1))


def test_reach_terminates_on_the_ball_and_keeps_truncation_apart():
    env = ReachEnv(seconds=0.5)
    env.reset(seed=0)
    done = None
    for _ in range(100):
        _, _, terminated, truncated, info = env.step(np.zeros(2, dtype=np.float32))
        if terminated or truncated:
            done = (terminated, truncated, info)
            break
    assert done is not None
    terminated, truncated, info = done
    assert terminated != truncated
    if truncated:
        assert env.steps == 20 and not info["reached"]


def test_the_navigator_baseline_beats_random_actions_on_reach():
    env, policy = ReachEnv(), NavigatorPolicy()
    space = env.action_space
    space.seed(0)

    def mean_return(act, reset=lambda: None):
        total = 0.0
        for seed in range(8):
            ob, _ = env.reset(seed=seed)
            reset()
            while True:
                ob, r, terminated, truncated, _ = env.step(act(ob))
                total += r
                if terminated or truncated:
                    break
        return total / 8

    assert mean_return(policy, policy.reset) > mean_return(lambda ob: space.sample()) + 5.0


def test_the_match_env_runs_the_baseline_and_scores_goals_for_the_right_side():
    env, policy = MatchEnv(), RolesPolicy()
    ob, _ = env.reset(seed=0)
    policy.reset()
    rewards = []
    for _ in range(300):
        ob, r, terminated, truncated, info = env.step(policy(ob))
        rewards.append(r)
        if terminated:
            assert info["goal"] in ("blue", "yellow")
            assert (r > 5) == (info["goal"] == "blue")
            break
    assert all(math.isfinite(r) for r in rewards)


def test_bad_settings_fail_at_construction():
    with pytest.raises(PfnavError, match="opponents: unknown strategy"):
        MatchEnv(opponents="nobody")
    with pytest.raises(ValueError, match="render_mode"):
        ReachEnv(render_mode="human")
    assert "pfnav/Reach-v0" in gymnasium.registry and pfnav.envs.ReachEnv is ReachEnv


def test_evaluate_and_the_bench_command():
    import json

    from typer.testing import CliRunner

    from pfnav.cli import app
    from pfnav.envs import evaluate

    out = evaluate(ReachEnv(seconds=0.5), None, episodes=2, seed=5)
    assert out["episodes"] == 2 and sum(out["ends"].values()) == 2
    r = CliRunner().invoke(app, ["bench", "envs", "--episodes", "1", "--vector-steps", "2",
                                 "--json"])
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    rows = data["rows"]
    assert [(x["env"], x["policy"]) for x in rows] == [
        ("pfnav/Reach-v0", "baseline"), ("pfnav/Reach-v0", "random"),
        ("pfnav/Match-v0", "baseline"), ("pfnav/Match-v0", "random")]
    # Steps a second: each environment one, 8 in one process, 8 in a process each.
    assert [(x["env"], x["mode"], x["envs"]) for x in data["vector"]] == [
        (e, m, n) for e in ("pfnav/Reach-v0", "pfnav/Match-v0")
        for m, n in (("single", 1), ("sync", 8), ("async", 8))]
    assert all(x["steps_per_s"] > 0 and x["steps"] == 2 for x in data["vector"])
    r = CliRunner().invoke(app, ["bench", "envs", "--episodes", "1", "--vector-steps", "0",
                                 "--json"])
    assert r.exit_code == 0 and "vector" not in json.loads(r.stdout)
    r = CliRunner().invoke(app, ["bench", "envs", "--vector-steps", "-1"])
    assert r.exit_code == 2 and "--vector-steps" in r.output


def test_the_docs_example_runs():
    import re
    from pathlib import Path

    # The example of docs/envs.md, found by its anchor (the comment above its block).
    page = (Path(__file__).parents[2] / "docs" / "envs.md").read_text(encoding="utf-8")
    found = re.findall(r"<!-- example: envs -->\n```python\n(.*?)\n```", page, re.S)
    assert len(found) == 1
    scope: dict = {}
    exec(compile(found[0], "docs/envs.md", "exec"), scope)  # noqa: S102 - our own docs
    assert scope["frame"].shape[2] == 3 and (scope["terminated"] or scope["truncated"])


@pytest.mark.parametrize("env_id", IDS)
@pytest.mark.parametrize("action", [[math.nan, math.nan], [0.5, math.nan], [math.nan, -1.0]])
def test_a_nan_action_is_a_value_error_and_the_episode_goes_on_unharmed(env_id, action):
    env = gymnasium.make(env_id)
    env.reset(seed=2)
    with pytest.raises(ValueError, match=r"action: expected 2 wheel speeds in \[-1, 1\], "
                                         r"not NaN \(got \[.*nan.*\]\)"):
        env.step(np.array(action, dtype=np.float32))
    ob, reward, *_ = env.step(np.array([0.5, 0.3], dtype=np.float32))
    assert np.isfinite(ob).all() and math.isfinite(reward)
    # and nothing was driven on it: the same as a fresh episode's first step
    again = gymnasium.make(env_id)
    again.reset(seed=2)
    assert np.array_equal(ob, again.step(np.array([0.5, 0.3], dtype=np.float32))[0])


@pytest.mark.parametrize("env_id", IDS)
def test_infinite_and_huge_actions_are_clipped_to_full_speed(env_id):
    obs = []
    for action in ([1.0, -1.0], [math.inf, -math.inf], [1e300, -3e38]):
        env = gymnasium.make(env_id)
        env.reset(seed=2)
        obs.append(env.step(np.array(action, dtype=np.float64))[0])
    assert all(np.array_equal(obs[0], o) for o in obs) and np.isfinite(obs[0]).all()


@pytest.mark.parametrize("env_id,cls,steps", [("pfnav/Reach-v0", ReachEnv, 400),
                                              ("pfnav/Match-v0", MatchEnv, 1200)])
def test_registration_carries_the_episodes_length(env_id, cls, steps):
    from gymnasium.wrappers import TimeLimit

    assert gymnasium.spec(env_id).max_episode_steps == steps == cls().max_steps
    env = gymnasium.make(env_id)
    limits = []
    wrapper = env
    while isinstance(wrapper, gymnasium.Wrapper):
        if isinstance(wrapper, TimeLimit):
            limits.append(wrapper._max_episode_steps)
        wrapper = wrapper.env
    assert limits == [steps]  # one TimeLimit, on the environment's own length


def test_the_time_limit_and_the_environment_truncate_on_the_same_step():
    env = gymnasium.make("pfnav/Reach-v0")  # seed 1 and still wheels: no touch in 10 s
    env.reset(seed=1)
    flags = []
    while not flags or not (flags[-1][0] or flags[-1][1]):
        _, _, terminated, truncated, _ = env.step(np.zeros(2, dtype=np.float32))
        flags.append((terminated, truncated))
    assert len(flags) == 400 and flags[-1] == (False, True)
    assert env.unwrapped.steps == 400 and not any(t for t, _ in flags)


@pytest.mark.parametrize("make", [lambda: ReachEnv(seconds=0.5), lambda: MatchEnv(max_steps=5)])
def test_a_step_after_the_end_is_an_error_until_reset(make):
    from gymnasium.error import ResetNeeded

    env = make()
    with pytest.raises(ResetNeeded, match="call reset"):
        env.step(np.zeros(2, dtype=np.float32))  # before reset
    env.reset(seed=0)
    while True:
        _, _, terminated, truncated, _ = env.step(np.zeros(2, dtype=np.float32))
        if terminated or truncated:
            break
    with pytest.raises(ResetNeeded, match=r"the episode ended \(terminated or truncated\)"):
        env.step(np.zeros(2, dtype=np.float32))
    env.reset(seed=1)
    assert np.isfinite(env.step(np.zeros(2, dtype=np.float32))[0]).all()


def test_a_reach_episode_that_terminated_stays_ended():
    # Seed 0 with still wheels: a wandering robot runs into the agent (terminated); a step
    # after it used to say terminated=False again.
    from gymnasium.error import ResetNeeded

    env = ReachEnv()
    env.reset(seed=0)
    while not env.step(np.zeros(2, dtype=np.float32))[2]:
        pass
    with pytest.raises(ResetNeeded):
        env.step(np.zeros(2, dtype=np.float32))


@pytest.mark.parametrize("make,key", [
    (lambda: ReachEnv(seconds=math.nan), "seconds"), (lambda: ReachEnv(seconds=0), "seconds"),
    (lambda: ReachEnv(rate_hz=0), "rate_hz"), (lambda: ReachEnv(ball_speed=math.inf), "ball_speed"),
    (lambda: MatchEnv(max_steps=1.5), "max_steps"), (lambda: MatchEnv(max_steps=0), "max_steps"),
    (lambda: MatchEnv(max_steps=10**9), "max_steps"), (lambda: MatchEnv(rate_hz=-1), "rate_hz"),
])
def test_bad_lengths_and_rates_fail_at_construction(make, key):
    with pytest.raises(PfnavError) as info:
        make()
    assert info.value.key == key and "\n" not in str(info.value)
