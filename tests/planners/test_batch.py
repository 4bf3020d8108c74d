"""plan_many, load_scenarios, ``pfnav batch`` and ``pfnav bench speed``'s output shape."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

import pfnav
from pfnav.cli import app
from pfnav.planners import METHODS, batch, descend_scenario, method, result_from
from pfnav.scenarios import WallParams, load_scenarios
from pfnav.scenarios.random import random_soccer_scenes

runner = CliRunner()


def same(a, b):
    assert a.scenario == b.scenario and a.method == b.method
    assert a.outcome is b.outcome and a.steps == b.steps
    np.testing.assert_array_equal(a.path, b.path)
    assert a.length == b.length and a.min_clearance == b.min_clearance
    assert a.minimum == b.minimum and a.hit == b.hit


def mixed_scenes():
    scenes = random_soccer_scenes(24, seed=41)
    scenes[3] = scenes[3].replace(distance="body")
    scenes[5] = scenes[5].replace(walls=WallParams())
    scenes[7] = scenes[7].replace(max_steps=90)
    return ["paper-1", "paper-3", *scenes]


@pytest.mark.parametrize("parallel_from", [1, 10_000])  # the parallel kernel, and not
def test_plan_many_equals_plan_one_by_one(monkeypatch, parallel_from):
    monkeypatch.setattr(batch, "PARALLEL_FROM", parallel_from)
    scenes = mixed_scenes()
    many = pfnav.plan_many(scenes)
    assert len(many) == len(scenes)
    for s, r in zip(scenes, many):
        same(r, pfnav.plan(s))
    assert {r.outcome for r in many} >= {pfnav.Outcome.REACHED, pfnav.Outcome.LOCAL_MINIMUM,
                                          pfnav.Outcome.STEP_LIMIT}


def test_small_chunks_and_overflowing_buffers_change_nothing(monkeypatch):
    scenes = mixed_scenes()
    expected = pfnav.plan_many(scenes)
    monkeypatch.setattr(batch, "PARALLEL_FROM", 1)
    monkeypatch.setattr(batch, "CHUNK", 5)
    monkeypatch.setattr(batch, "CHUNK_POSES", 400)  # paper-1 needs 2,116 poses
    for a, b in zip(pfnav.plan_many(scenes), expected):
        same(a, b)


def test_plan_many_on_the_reference_equals_plan_on_it():
    scenes = random_soccer_scenes(3, seed=42)
    for s, r in zip(scenes, pfnav.plan_many(scenes, engine="reference")):
        same(r, pfnav.plan(s, engine="reference"))


def test_other_methods_are_planned_one_by_one():
    @method("test-detour", "the paper's descent through an intermediate point")
    def detour(scenario):
        first = descend_scenario(scenario, goal=(0.75, 0.65))
        return result_from(scenario, first, "test-detour")

    try:
        scenes = [s.replace(method="test-detour") for s in random_soccer_scenes(3, seed=43)]
        scenes.append(pfnav.load_scenario("paper-2"))
        many = pfnav.plan_many(scenes)
        for s, r in zip(scenes, many):
            same(r, pfnav.plan(s))
        assert [r.method for r in many] == ["test-detour"] * 3 + ["paper"]
    finally:
        METHODS.pop("test-detour")


ONE = "{start: [1.1, 0.1, 100], goal: [0.1, 1.2], obstacles: [[0.4, 0.4]]}"
TRAP = ("{start: [0.85, 0.45, 90], goal: [0.40, 0.80], obstacles: [{center: [0.95, 0.75]}, "
        "{center: [0.70, 0.70]}, {center: [0.60, 0.60]}, {center: [0.65, 0.50]}, "
        "{center: [0.70, 0.35]}]}")


def test_load_scenarios_reads_a_folder_sorted_and_names_by_file(tmp_path):
    (tmp_path / "b.yaml").write_text(ONE)
    (tmp_path / "a.json").write_text(json.dumps(
        {"name": "first", "start": [1.1, 0.1, 100], "goal": [0.1, 1.2]}))
    (tmp_path / "c.toml").write_text('start = [1.1, 0.1, 100]\ngoal = [0.1, 1.2]\n')
    (tmp_path / "notes.txt").write_text("not a scenario")
    scenes = load_scenarios(tmp_path)
    assert [s.name for s in scenes] == ["first", "b", "c"]


@pytest.mark.parametrize("suffix,text", [
    (".yaml", f"- {ONE}\n- {TRAP}\n"),
    (".yml", f"scenarios:\n  - {ONE}\n  - {TRAP}\n"),
    (".json", json.dumps([{"start": [1.1, 0.1, 100], "goal": [0.1, 1.2]},
                          {"name": "t", "start": [0.85, 0.45, 90], "goal": [0.4, 0.8]}])),
    (".toml", "[[scenarios]]\nstart = [1.1, 0.1, 100]\ngoal = [0.1, 1.2]\n\n"
              "[[scenarios]]\nname = 't'\nstart = [0.85, 0.45, 90]\ngoal = [0.4, 0.8]\n"),
])
def test_load_scenarios_reads_a_file_of_many(tmp_path, suffix, text):
    path = tmp_path / f"many{suffix}"
    path.write_text(text)
    scenes = load_scenarios(path)
    assert len(scenes) == 2
    assert scenes[0].name == "many-0"
    assert scenes[1].name in ("many-1", "t")
    assert scenes[0].start[:2] == (1.1, 0.1)


def test_load_scenarios_names_the_file_entry_and_key_of_bad_input(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(f"- {ONE}\n- {{start: [1.1, 0.1, 100], goal: [0.1, 1.2], delat: 3}}\n")
    with pytest.raises(pfnav.ScenarioError) as info:
        load_scenarios(path)
    assert str(info.value).startswith(f"{path}[1]: delat: unknown key")
    with pytest.raises(pfnav.ScenarioError, match="no scenario files"):
        load_scenarios(_empty(tmp_path))


def _empty(tmp_path):
    folder = tmp_path / "empty"
    folder.mkdir()
    return folder


def test_batch_exit_codes_table_json_and_csv(tmp_path):
    good = tmp_path / "good.yaml"
    good.write_text(f"- {ONE}\n- {{start: [1.15, 0.25, 90], goal: [0.15, 0.95]}}\n")
    r = runner.invoke(app, ["batch", str(good)])
    assert r.exit_code == 0, r.output
    assert "good-0" in r.stdout and "reached: 2" in r.stdout

    mixed = tmp_path / "mixed.yaml"
    mixed.write_text(f"- {ONE}\n- {TRAP}\n")
    out = tmp_path / "rows.csv"
    r = runner.invoke(app, ["batch", str(mixed), "--json", "--csv", str(out)])
    assert r.exit_code == 1
    data = json.loads(r.stdout)
    assert data["count"] == 2 and data["outcomes"] == {"reached": 1, "local_minimum": 1}
    assert [d["scenario"] for d in data["results"]] == ["mixed-0", "mixed-1"]
    assert "path" not in data["results"][0]
    rows = out.read_text().splitlines()
    assert rows[0] == "scenario,outcome,steps,length_m,min_clearance_m" and len(rows) == 3


def test_batch_bad_input_is_one_line_naming_file_and_key(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps([{"start": [1.1, 0.1, 100], "goal": [0.1, 1.2]},
                               {"start": [1.1, 0.1], "goal": [0.1, 1.2]}]))
    r = runner.invoke(app, ["batch", str(bad)])
    assert r.exit_code == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and f"{bad}[1]: start:" in lines[0]
    assert runner.invoke(app, ["batch", str(tmp_path / "nothing")]).exit_code == 2


def test_plan_many_from_two_threads_at_once(monkeypatch):
    from concurrent.futures import ThreadPoolExecutor

    monkeypatch.setattr(batch, "PARALLEL_FROM", 1)
    scenes = random_soccer_scenes(40, seed=44)
    expected = [pfnav.plan(s) for s in scenes]
    with ThreadPoolExecutor(2) as pool:
        runs = list(pool.map(pfnav.plan_many, [scenes, scenes[::-1]]))
    for a, b in zip(runs[0], expected):
        same(a, b)
    for a, b in zip(runs[1], expected[::-1]):
        same(a, b)


def test_batch_method_applies_to_every_scenario():
    from pathlib import Path

    from typer.testing import CliRunner

    from pfnav.cli import app

    examples = str(Path(__file__).parents[2] / "examples")
    runner = CliRunner()
    paper = json.loads(runner.invoke(app, ["batch", examples, "--json"]).stdout)
    r = runner.invoke(app, ["batch", examples, "--json", "--method", "navfn"])
    data = json.loads(r.stdout)
    assert {x["method"] for x in data["results"]} == {"navfn"}
    assert {x["method"] for x in paper["results"]} == {"paper"}
    assert r.exit_code == (0 if data["outcomes"] == {"reached": data["count"]} else 1)
    bad = runner.invoke(app, ["batch", examples, "--method", "nav"])
    assert bad.exit_code == 2 and "unknown method 'nav'" in bad.stderr


FORK_SCRIPT = """
import multiprocessing as mp, pfnav
from pfnav.scenarios.random import random_soccer_scenes
scenes = random_soccer_scenes(40, seed=1)
first = [r.steps for r in pfnav.plan_many(scenes)]  # the parallel kernel, in the parent
def work(k):
    return [r.steps for r in pfnav.plan_many(scenes)]
if __name__ == "__main__":
    with mp.get_context("fork").Pool(2) as pool:
        print(all(steps == first for steps in pool.map(work, range(2))))
"""


@pytest.mark.slow
def test_a_pool_forked_after_plan_many_plans_and_does_not_hang(tmp_path):
    # GNU OpenMP ends a forked child that enters a parallel region; the Pool then waited
    # forever. A forked child now plans one scenario after another: the same results.
    import subprocess
    import sys

    script = tmp_path / "fork.py"
    script.write_text(FORK_SCRIPT)
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "True"


def test_batch_keep_going_plans_the_good_files_and_names_the_bad(tmp_path):
    (tmp_path / "a.yaml").write_text("start: [0.2, 0.2, 0]\ngoal: [1.2, 1.0]\n")
    (tmp_path / "b.yaml").write_text("start: [0.2\n")
    (tmp_path / "c.json").write_text('[{"start": [0.2, 0.2, 0], "goal": [1, 1]}, '
                                     '{"start": [0.2, 0.2, 0], "goal": [9, 1]}]')
    r = runner.invoke(app, ["batch", str(tmp_path), "--keep-going", "--json"])
    assert r.exit_code == 2
    data = json.loads(r.stdout)
    assert data["count"] == 2 and data["outcomes"] == {"reached": 2}
    errors = r.stderr.strip().splitlines()
    assert len(errors) == 2 and "b.yaml: malformed YAML" in errors[0]
    assert "c.json[1]: goal: (9, 1) is outside the field" in errors[1]
    # Without it, the first bad file stops everything, before any plan.
    r = runner.invoke(app, ["batch", str(tmp_path), "--json"])
    assert r.exit_code == 2 and r.stdout == "" and "b.yaml" in r.stderr
    # Every file bad: nothing to plan, still one line each and exit 2.
    (tmp_path / "a.yaml").write_text("nope: 1\n")
    (tmp_path / "c.json").unlink()
    r = runner.invoke(app, ["batch", str(tmp_path), "--keep-going", "--json"])
    assert r.exit_code == 2 and json.loads(r.stdout)["count"] == 0
