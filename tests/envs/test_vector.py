"""The environments vectorised by ``gymnasium.make_vec`` (sync and async) and the steps a
second of ``pfnav bench envs``."""

import multiprocessing

import gymnasium
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space
from rich.console import Console

import pfnav.envs  # noqa: F401  (registers the ids)
from pfnav.bench import envs as table
from pfnav.envs import vector

IDS = ["pfnav/Reach-v0", "pfnav/Match-v0"]


def _actions(n: int, steps: int, seed: int = 1) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-1, 1, (steps, n, 2)).astype(np.float32)


def _run(env, seed: int, actions: np.ndarray) -> list:
    out = [env.reset(seed=seed)[0]]
    for a in actions:
        obs, reward, terminated, truncated, _ = env.step(a)
        out += [obs, reward, terminated, truncated]
    return out


@pytest.mark.parametrize("env_id", IDS)
def test_make_vec_batches_the_single_spaces_and_seeds_sub_env_i_with_seed_plus_i(env_id):
    single = gymnasium.make(env_id)
    env = gymnasium.make_vec(env_id, num_envs=3, vectorization_mode="sync")
    try:
        assert env.observation_space == batch_space(single.observation_space, 3)
        assert env.action_space == batch_space(single.action_space, 3)
        assert env.single_observation_space == single.observation_space
        obs, _ = env.reset(seed=7)
        assert obs.shape == (3, *single.observation_space.shape) and obs.dtype == np.float32
        assert obs in env.observation_space
        actions = _actions(3, 5)
        for a in actions:
            obs, reward, terminated, truncated, _ = env.step(a)
        assert obs in env.observation_space
        assert reward.shape == terminated.shape == truncated.shape == (3,)
        assert reward.dtype == np.float64 and terminated.dtype == truncated.dtype == np.bool_
        # Sub-env i is the single environment reset with 7 + i and given column i.
        for i in range(3):
            o, _ = single.reset(seed=7 + i)
            for a in actions:
                o = single.step(a[i])[0]
            assert np.array_equal(o, obs[i])
    finally:
        env.close()


@pytest.mark.parametrize("env_id", IDS)
def test_same_seed_same_trajectories_and_the_sub_envs_differ(env_id):
    actions = np.repeat(_actions(1, 10), 4, axis=1)  # every sub-env the same actions
    runs = []
    for _ in range(2):
        env = gymnasium.make_vec(env_id, num_envs=4, vectorization_mode="sync")
        runs.append(_run(env, 3, actions))
        env.close()
    assert all(np.array_equal(a, b) for a, b in zip(*runs))
    last = runs[0][-4]  # the last observations
    assert all(not np.array_equal(last[i], last[j]) for i in range(4) for j in range(i))
    env = gymnasium.make_vec(env_id, num_envs=4, vectorization_mode="sync")
    other = _run(env, 4, actions)
    env.close()
    assert not np.array_equal(other[0], runs[0][0])


def test_a_finished_sub_env_resets_on_its_next_step_as_gymnasium_says():
    """Next-step autoreset (Gymnasium's default): the step after an episode's end gives
    the new episode's first observation, reward 0, neither end; with ``max_episode_steps``
    2 every episode is truncated on its second step."""
    env = gymnasium.make_vec("pfnav/Reach-v0", num_envs=2, vectorization_mode="sync",
                             max_episode_steps=2)
    single = gymnasium.make("pfnav/Reach-v0", max_episode_steps=2)
    try:
        assert env.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
        env.reset(seed=0)
        a = np.zeros((2, 2), np.float32)
        env.step(a)
        _, _, terminated, truncated, _ = env.step(a)
        assert list(truncated) == [True, True] and not terminated.any()
        obs, reward, terminated, truncated, _ = env.step(a)
        assert list(reward) == [0.0, 0.0] and not terminated.any() and not truncated.any()
        for i in range(2):  # the sub-env's own next episode (no new seed)
            single.reset(seed=i)
            single.step(a[i])
            single.step(a[i])
            assert np.array_equal(obs[i], single.reset()[0])
        assert not env.step(a)[3].any()  # the new episodes' first steps
    finally:
        env.close()
        single.close()


def test_same_step_autoreset_gives_the_final_observation_in_the_infos():
    env = gymnasium.make_vec("pfnav/Reach-v0", num_envs=2, vectorization_mode="sync",
                             max_episode_steps=2,
                             vector_kwargs={"autoreset_mode": AutoresetMode.SAME_STEP})
    try:
        env.reset(seed=0)
        a = np.zeros((2, 2), np.float32)
        env.step(a)
        obs, _, _, truncated, info = env.step(a)
        assert truncated.all() and list(info["_final_obs"]) == [True, True]
        assert not np.array_equal(obs[0], info["final_obs"][0])
    finally:
        env.close()


@pytest.mark.parametrize("env_id", IDS)
def test_async_gives_sync_s_results_and_close_leaves_no_process(env_id):
    actions = _actions(2, 5)
    sync = gymnasium.make_vec(env_id, num_envs=2, vectorization_mode="sync")
    expected = _run(sync, 11, actions)
    sync.close()
    env = gymnasium.make_vec(env_id, num_envs=2, vectorization_mode="async")
    processes = list(env.processes)
    try:
        got = _run(env, 11, actions)
    finally:
        env.close()
    assert all(np.array_equal(a, b) for a, b in zip(expected, got))
    assert env.closed and not any(p.is_alive() for p in processes)
    assert not set(processes) & set(multiprocessing.active_children())


@pytest.mark.parametrize(("kwargs", "error"), [
    ({"num_envs": 0, "vectorization_mode": "sync"}, IndexError),
    ({"num_envs": 0, "vectorization_mode": "async"}, IndexError),
    ({"num_envs": 2, "vectorization_mode": "threads"}, ValueError),
    ({"num_envs": 2, "vectorization_mode": "vector_entry_point"}, gymnasium.error.Error),
])
def test_bad_arguments_are_gymnasium_s_own_errors_not_a_hang(kwargs, error):
    with pytest.raises(error):
        gymnasium.make_vec("pfnav/Reach-v0", **kwargs)
    assert not multiprocessing.active_children()


def test_steps_per_second_closes_what_it_makes_and_refuses_an_unknown_mode():
    rate = vector.steps_per_second("pfnav/Reach-v0", "async", steps=3, num_envs=2)
    assert rate > 0 and not multiprocessing.active_children()
    with pytest.raises(ValueError, match="mode: expected one of single, sync, async"):
        vector.steps_per_second("pfnav/Reach-v0", "threads", steps=3)


def test_measure_gives_a_row_per_env_and_mode_and_the_bench_prints_them():
    calls = []
    rows = vector.measure(("pfnav/Reach-v0",), steps=2, rounds=2,
                          modes=("single", "sync"), progress=lambda: calls.append(1))
    assert [(r["env"], r["mode"], r["envs"]) for r in rows] == [
        ("pfnav/Reach-v0", "single", 1), ("pfnav/Reach-v0", "sync", vector.NUM_ENVS)]
    assert all(r["steps_per_s"] > 0 and r["rounds"] == 2 for r in rows) and len(calls) == 4
    console = Console(record=True, width=120)
    table.render({"episodes": 1, "seed": 0, "rows": [], "vector": rows}, console)
    text = console.export_text()
    assert "Steps a second" in text and "sync" in text and "1.00" in text
    console = Console(record=True, width=120)
    table.render({"episodes": 1, "seed": 0, "rows": []}, console)  # an old record
    assert "Steps a second" not in console.export_text()


def test_measure_gives_every_mode_the_same_sub_env_steps_interleaved(monkeypatch):
    calls = []

    def fake(env_id, mode, steps, seed):
        calls.append((env_id, mode, steps, seed))
        return float(len(calls))

    monkeypatch.setattr(vector, "steps_per_second", fake)
    rows = vector.measure(("a", "b"), steps=5, rounds=3, modes=("single", "sync"))
    assert calls[:4] == [("a", "single", 5 * vector.NUM_ENVS, 0), ("a", "sync", 5, 0),
                         ("b", "single", 5 * vector.NUM_ENVS, 0), ("b", "sync", 5, 0)]
    assert [c[3] for c in calls[4::4]] == [1, 2]  # a seed a round
    assert [r["steps_per_s"] for r in rows] == [5.0, 6.0, 7.0, 8.0]  # each its median
