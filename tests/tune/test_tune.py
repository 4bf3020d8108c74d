import json
import time

import pytest
from typer.testing import CliRunner

import pfnav
from pfnav.bench import match as match_bench
from pfnav.bench import motion as motion_bench
from pfnav.bench.dispatch import chunks, connect, run_chunks
from pfnav.cli import app
from pfnav.errors import PfnavError
from pfnav.tune.score import QualityScorer
from pfnav.tune.space import check, defaults, within
from pfnav.tune.study import front_of, run_study


def _square(part):
    return [x * x for x in part]


def test_chunks_and_the_local_runs_keep_the_order():
    assert chunks(list(range(7)), 3) == [[0, 1, 2], [3, 4, 5], [6]]
    assert chunks([], 3) == []
    items = list(range(23))
    assert run_chunks(_square, items, chunk=4) == [x * x for x in items]
    assert run_chunks(_square, items, chunk=4, jobs=2) == [x * x for x in items]
    seen = []
    run_chunks(_square, items, chunk=10, progress=seen.append)
    assert seen == [10, 10, 3]


def test_the_pareto_front_is_the_non_dominated_points():
    points = [[1.0, 5.0], [2.0, 2.0], [3.0, 3.0], [5.0, 1.0], [2.0, 2.0]]
    assert front_of(points, ["minimize", "minimize"]) == [0, 1, 3, 4]
    assert front_of(points, ["maximize", "maximize"]) == [0, 2, 3]


@pytest.mark.slow
def test_a_small_study_runs_resumes_from_sqlite_and_its_front_is_non_dominated(tmp_path):
    storage = f"sqlite:///{tmp_path / 'study.db'}"
    first = run_study("quality", ["success", "length_ratio"], trials=3, n=12, seed=0,
                      storage=storage)
    assert first["trials"] == 3 and first["all"][0]["params"] == defaults("quality")
    again = run_study("quality", ["success", "length_ratio"], trials=2, n=12, seed=0,
                      storage=storage)
    assert again["trials"] == 5
    assert [t["params"] for t in again["all"][:3]] == [t["params"] for t in first["all"]]
    values = [t["values"] for t in again["all"]]
    on_front = set(front_of(values, ["maximize", "minimize"]))
    assert {t["trial"] for t in again["front"]} <= {again["all"][i]["trial"]
                                                   for i in on_front}
    assert again["defaults"]["held_out"]["scenes"] == 12
    assert again["chosen"] in again["front"]


def test_objectives_and_parameters_are_checked():
    with pytest.raises(PfnavError, match="unknown objective for quality 'speed'"):
        check("quality", ["speed"])
    with pytest.raises(PfnavError, match="unknown benchmark 'qualty'"):
        check("qualty", ["success"])
    with pytest.raises(PfnavError, match=r"d0: expected a number in \[0.05, 0.35\]"):
        within("quality", {"d0": 2.0})
    with pytest.raises(PfnavError, match="unknown parameter for motion"):
        within("motion", {"xi": 1.0})
    assert within("quality", {"xi": 2.0})["xi"] == 2.0


@pytest.mark.slow
def test_an_unreachable_scheduler_is_one_line_within_seconds():
    started = time.monotonic()
    with pytest.raises(PfnavError, match="--scheduler: cannot reach"):
        connect("tcp://127.0.0.1:9")
    assert time.monotonic() - started < 15.0
    with pytest.raises(PfnavError, match="expected tcp://HOST:PORT"):
        connect("127.0.0.1:8786")


@pytest.mark.slow
@pytest.mark.parametrize("args,words", [
    (["tune", "--objectives", "success,speed"], "unknown objective"),
    (["tune", "--bench", "nope"], "unknown benchmark"),
    (["tune", "--trials", "0"], "--trials"),
    (["tune", "--method", "grid", "--trials", "1", "--n", "2"], "--method"),
    (["tune", "--scheduler", "tcp://127.0.0.1:9", "--trials", "1"], "--scheduler"),
    (["tune", "--storage", "nosuch://x", "--trials", "1", "--n", "2"], "--storage"),
    (["bench", "motion", "--n", "1", "--scheduler", "tcp://127.0.0.1:9"], "--scheduler"),
])
def test_bad_tune_input_is_one_line_and_exit_2(args, words):
    r = CliRunner().invoke(app, args)
    assert r.exit_code == 2, r.output
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and words in lines[0]


def test_tune_prints_the_front_and_writes_the_params_block(tmp_path):
    out, plot = tmp_path / "tuned.yaml", tmp_path / "front.png"
    r = CliRunner().invoke(app, ["tune", "--trials", "3", "--n", "8", "--params", str(out),
                                 "--plot", str(plot), "--json"])
    assert r.exit_code == 0, r.output
    data = json.loads(r.stdout)
    assert data["bench"] == "quality" and data["trials"] == 3
    text = out.read_text()
    assert text.splitlines()[1] == "params:" and "  xi:" in text
    assert plot.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.slow
def test_dask_and_local_give_the_same_numbers():
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        drop = ("step_us",)
        local = motion_bench.run_motion(4, 1, ["paper", "dodge"])
        far = motion_bench.run_motion(4, 1, ["paper", "dodge"], scheduler=client)
        strip = [[{k: v for k, v in r.items() if k not in drop} for r in rows]
                 for rows in (local, far)]
        assert strip[0] == strip[1]
        m_local = match_bench.run_matches(2, 0, 5.0)
        m_far = match_bench.run_matches(2, 0, 5.0, scheduler=client)
        for a, b in zip(m_local, m_far):
            a.pop("real_time_factor"), b.pop("real_time_factor")
        assert m_local == m_far
        params = {"xi": 1.5, "eta": 2.0, "d0": 0.12, "delta": 0.001}
        assert QualityScorer(20, 3)(params) == QualityScorer(20, 3, scheduler=client)(params)


def test_each_space_starts_from_the_defaults_it_tunes():
    import dataclasses
    import inspect

    from pfnav.robot.settings import FLAT, GROUPS
    from pfnav.scenarios.model import Params
    from pfnav.soccer.roles import Roles
    from pfnav.tune.space import SPACES, defaults

    # Changing nothing: the defaults pfnav shipped before they were read from their homes.
    assert defaults("quality") == {"xi": 1.0, "eta": 2.82, "d0": 0.14, "delta": 0.0008}
    assert defaults("motion") == {"horizon": 1.0, "cruise": 0.8, "turn_gain": 15.0,
                                  "lookahead": 0.05, "d0": 0.14, "dodge_s": 1.0,
                                  "dodge_margin": 0.02}
    assert defaults("match") == {"far": 1.0, "contest": 0.15, "strike": 0.25, "clear": 0.5,
                                 "switch_m": 0.1, "push": 0.3, "keeper_r": 0.4,
                                 "stuck_s": 2.0, "crowd_s": 1.5, "charge": 0.6, "shoot": 0.0,
                                 "support": 0.0, "ahead_s": 0.0}
    # ... and each one is its home's: the Navigator's groups, Params, Roles's keywords.
    homes = {"quality": {f.name: f.default for f in dataclasses.fields(Params)},
             "match": {k: p.default for k, p in inspect.signature(Roles).parameters.items()},
             "motion": {}}
    for name, (group, field) in FLAT.items():
        homes["motion"][name] = {f.name: f.default for f in
                                 dataclasses.fields(GROUPS[group])}[field]
    for bench, home in homes.items():
        for name, (low, high, _, default) in SPACES[bench].items():
            assert default == home[name], (bench, name)
            assert low <= default <= high


@pytest.mark.parametrize("address", ["inproc://x", "tls://127.0.0.1:8786", "tcp://127.0.0.1",
                                     "tcp://:8786", "tcp://127.0.0.1:0",
                                     "tcp://127.0.0.1:99999", "tcp://127.0.0.1:８７",
                                     "tcp://a\nb:8786"])
def test_a_scheduler_that_is_not_tcp_host_port_is_refused_at_once(address):
    with pytest.raises(PfnavError, match="--scheduler: expected tcp://HOST:PORT, .*e.g. tcp://127"):
        connect(address)
    r = CliRunner().invoke(app, ["tune", "--trials", "2", "--n", "2", "--scheduler", address])
    assert r.exit_code == 2, r.output
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "--scheduler" in lines[0] and "tcp://HOST:PORT" in lines[0]


@pytest.mark.parametrize("option,name", [("--plot", "x.png"), ("--params", "x.yaml")])
def test_an_output_where_nothing_can_be_written_is_refused_before_the_study(tmp_path, option,
                                                                           name, monkeypatch):
    import pfnav.tune.study as study

    def no_study(*args, **kwargs):
        raise AssertionError("the study ran")

    monkeypatch.setattr(study, "run_study", no_study)
    db = tmp_path / "s.db"
    r = CliRunner().invoke(app, ["tune", "--trials", "1", "--n", "2", "--storage",
                                 f"sqlite:///{db}", option, f"/proc/{name}"])
    assert r.exit_code == 2, r.output
    assert r.stdout == "" and not db.exists()
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and option in lines[0] and "cannot write" in lines[0]


def test_the_params_file_is_written_whole_or_not_at_all(tmp_path, monkeypatch):
    import pathlib

    out = tmp_path / "tuned.yaml"
    out.write_text("old: 1\n")
    real = pathlib.Path.write_text

    def half_then_full_disk(self, text, *args, **kwargs):
        real(self, text[: len(text) // 2], *args, **kwargs)
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(pathlib.Path, "write_text", half_then_full_disk)
    r = CliRunner().invoke(app, ["tune", "--trials", "1", "--n", "2", "--params", str(out)])
    assert r.exit_code == 2, r.output
    assert "--params" in r.stderr and "No space left" in r.stderr
    assert out.read_bytes() == b"old: 1\n"
    assert [p.name for p in tmp_path.iterdir()] == ["tuned.yaml"]


@pytest.mark.parametrize("char", ["\x01", "\n", "\x7f", "\x9b"])
def test_a_control_character_in_the_storage_is_refused(tmp_path, monkeypatch, char):
    monkeypatch.chdir(tmp_path)
    storage = f"sqlite:///a{char}b.db"
    r = CliRunner().invoke(app, ["tune", "--trials", "1", "--n", "2", "--storage", storage])
    assert r.exit_code == 2, r.output
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("pfnav: error: --storage: a control")
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(PfnavError, match="--storage: a control character"):
        run_study("quality", ["success"], trials=1, n=2, storage=storage)
    assert list(tmp_path.iterdir()) == []


def test_the_study_counts_each_trial_and_each_held_out_check():
    seen, grown = [], []
    rep = run_study("quality", ["success", "length_ratio"], trials=3, n=4,
                    progress=seen.append, more=grown.append)
    assert grown == [1 + len(rep["front"])]
    assert seen == [1] * (3 + grown[0])


def test_local_processes_call_back_for_every_chunk_whatever_order_they_finish():
    seen = []
    items = list(range(23))
    assert run_chunks(_square, items, chunk=4, jobs=2, progress=seen.append) == \
        [x * x for x in items]
    assert sorted(seen) == [3, 4, 4, 4, 4, 4]


def test_a_cluster_calls_back_as_each_chunk_finishes_and_keeps_the_order():
    pytest.importorskip("distributed")
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        seen = []
        items = list(range(23))
        assert run_chunks(_square, items, chunk=4, scheduler=client,
                          progress=seen.append) == [x * x for x in items]
        assert sorted(seen) == [3, 4, 4, 4, 4, 4]


def test_the_motion_params_block_is_a_scenario_files_settings(tmp_path):
    """``tune --bench motion --params`` writes what a scenario file takes: d0 as Table I's,
    the rest in the ``navigator:`` section by group, each value arriving where it was."""
    import yaml

    from pfnav.robot.simulate import navigator_settings
    from pfnav.tune.space import RANGES
    from pfnav.tunecli import params_block

    chosen = {k: (low + high) / 2 for k, (low, high, _) in RANGES["motion"].items()}
    rep = {"bench": "motion", "objectives": ["success"],
           "chosen": {"trial": 3, "params": chosen}}
    block = yaml.safe_load(params_block(rep))
    scene = {"start": [0.2, 0.65, 0], "goal": [1.3, 0.65], "obstacles": [[0.75, 0.62]],
             **block}
    s = pfnav.load_scenario(scene)
    settings = navigator_settings(s)
    assert s.params.d0 == pytest.approx(chosen["d0"], rel=1e-5)
    assert settings.prediction.horizon == pytest.approx(chosen["horizon"], rel=1e-5)
    assert settings.control.turn_gain == pytest.approx(chosen["turn_gain"], rel=1e-5)
    assert settings.escape.dodge_margin == pytest.approx(chosen["dodge_margin"], rel=1e-5)
