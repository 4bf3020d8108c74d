"""Bad files are refused at once with one line and exit 2: never a traceback, a hang or a
blown memory. Each limit is tested at its bound and just past it."""

import json
import string

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

import pfnav
from pfnav.cli import app
from pfnav.scenarios import limits
from pfnav.scenarios.io import load_scenarios

runner = CliRunner()
HEAD = "start: [0.2, 0.2, 0]\ngoal: [1.2, 1.0]\n"


def plan_file(tmp_path, name, text):
    f = tmp_path / name
    f.write_bytes(text if isinstance(text, bytes) else text.encode())
    return f, runner.invoke(app, ["plan", str(f)])


def one_line_exit_2(result):
    assert result.exit_code == 2, result.output
    assert result.stdout == ""
    assert len(result.stderr.strip().splitlines()) == 1
    assert "Traceback" not in result.output


@pytest.mark.parametrize("key,named", [
    ("Start", "Start"), ("Obstacles", "Obstacles"), ("Params", "Params"), ("É", "É"),
    ("bool", "bool"), ("WallsModel", "WallsModel"),
])
def test_any_unknown_top_level_key_is_named(key, named):
    with pytest.raises(pfnav.ScenarioError) as info:
        pfnav.load_scenario({"start": [0.2, 0.2, 0], "goal": [1.2, 1.0], key: 1})
    assert info.value.key == named and "unknown key" in info.value.message


def test_unknown_keys_are_named_at_their_own_level():
    with pytest.raises(pfnav.ScenarioError, match="did you mean 'xi'") as info:
        pfnav.load_scenario({"start": [0.2, 0.2, 0], "goal": [1.2, 1.0],
                             "params": {"Xi": 1.0}})
    assert info.value.key == "params.Xi"
    with pytest.raises(pfnav.ScenarioError) as info:
        pfnav.load_scenario({"start": [0.2, 0.2, 0], "goal": [1.2, 1.0],
                             "obstacles": [{"Center": 1}]})
    assert info.value.key == "obstacles.0.Center"
    with pytest.raises(pfnav.ScenarioError) as info:
        pfnav.load_scenario({"start": [0.2, 0.2, 0], "goal": [1.2, 1.0],
                             "field": {"walls": {"Eta": 1}}})
    assert info.value.key == "field.walls.Eta"


@pytest.mark.parametrize("name,text,words", [
    ("deep.json", '{"start": [0.2, 0.2, 0], "goal": [1, 1], "a": ' + "[" * 500 + "]" * 500
     + "}", "nested"),
    ("deep.yaml", HEAD + "a: " + "[" * 500 + "]" * 500 + "\n", "nested"),
    ("self.yaml", HEAD + "obstacles: &x [*x]\n", "holds itself"),
    ("bomb.yaml", HEAD + "a0: &a0 [lol]\n" + "".join(
        f"a{n}: &a{n} [{', '.join([f'*a{n - 1}'] * 9)}]\n" for n in range(1, 9)),
     "more than 1,000,000 values"),
    ("bigint.json", '{"start": [0.2, 0.2, 0], "goal": [1, ' + "9" * 5000 + "]}",
     "malformed JSON"),
    ("bigint.toml", 'start = [0.2, 0.2, 0]\ngoal = [1, ' + "9" * 5000 + "]\n", "malformed TOML"),
    ("utf16.yaml", HEAD.encode("utf-16"), "not UTF-8"),
    ("newline.yaml", HEAD + 'method: "a\\nb"\n', "unknown method 'a\\nb'"),
])
def test_hostile_files_are_one_line_and_exit_2(tmp_path, name, text, words):
    f, r = plan_file(tmp_path, name, text)
    one_line_exit_2(r)
    assert words in r.stderr and str(f) in r.stderr


def test_a_huge_key_is_not_echoed_whole(tmp_path):
    f, r = plan_file(tmp_path, "key.json", json.dumps({"start": [0.2, 0.2, 0], "goal": [1, 1],
                                                       "k" * 10**6: 1}))
    one_line_exit_2(r)
    assert len(r.stderr) < 1000


def test_the_file_size_limit_is_checked_before_reading(tmp_path):
    pad = "#" * 100 + "\n"
    at = HEAD + pad * ((limits.MAX_FILE_BYTES - len(HEAD)) // len(pad))
    f, r = plan_file(tmp_path, "at.yaml", at)
    assert r.exit_code == 0, r.output  # at the bound: planned
    f, r = plan_file(tmp_path, "past.yaml", at + pad * 2)
    one_line_exit_2(r)
    assert "a scenario file may be at most 8 MiB" in r.stderr


def test_the_nesting_limit_at_and_past_its_bound():
    ok = {"start": [0.2, 0.2, 0], "goal": [1, 1], "description": ""}
    deep: list = []
    inner = deep
    for _ in range(limits.MAX_DEPTH - 2):
        inner.append([])
        inner = inner[0]
    limits.check_structure({"a": deep}, "x")  # the mapping and 31 lists: 32 levels
    with pytest.raises(pfnav.ScenarioError, match="nested more than 32"):
        limits.check_structure({"a": [deep]}, "x")
    with pytest.raises(pfnav.ScenarioError, match="nested more than 32"):
        pfnav.load_scenario({**ok, "x": [deep]})


@pytest.mark.slow
def test_the_value_limit_at_and_past_its_bound():
    limits.check_structure([0] * (limits.MAX_VALUES - 1), "x")
    with pytest.raises(pfnav.ScenarioError, match="more than 1,000,000 values"):
        limits.check_structure([0] * limits.MAX_VALUES, "x")


def test_a_mapping_that_holds_itself_is_refused():
    raw = {"start": [0.2, 0.2, 0], "goal": [1, 1], "obstacles": []}
    raw["obstacles"].append(raw["obstacles"])
    with pytest.raises(pfnav.ScenarioError, match="holds itself"):
        pfnav.load_scenario(raw)


def test_the_obstacle_limit_is_checked_before_any_obstacle_is_built():
    too_many = [[5.0, 5.0]] * (limits.MAX_OBSTACLES + 1)
    raw = {"start": [0.2, 0.2, 0], "goal": [1, 1], "field": {"size": [10, 10]},
           "obstacles": too_many}
    with pytest.raises(pfnav.ScenarioError, match="at most 100,000") as info:
        pfnav.load_scenario(raw)
    assert info.value.key == "obstacles"
    from pfnav.geometry import Obstacle
    from pfnav.scenarios.model import Scenario

    with pytest.raises(pfnav.ScenarioError, match="at most 100,000"):
        Scenario(start=(0.2, 0.2, 0.0), goal=(1.0, 1.0), field_size=(10.0, 10.0),
                 obstacles=(Obstacle((5.0, 5.0)),) * (limits.MAX_OBSTACLES + 1))


def test_a_file_of_many_with_one_hostile_entry_names_it(tmp_path):
    f = tmp_path / "many.yaml"
    f.write_text("- {start: [0.2, 0.2, 0], goal: [1, 1]}\n- &x [*x]\n")
    with pytest.raises(pfnav.ScenarioError, match="holds itself"):
        load_scenarios(f)


YAML_TEXT = st.text(alphabet=string.printable + "éÉ&*!|>%@`{}[]:,-#\"'", max_size=300)


@pytest.mark.slow
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(body=YAML_TEXT, suffix=st.sampled_from([".yaml", ".json", ".toml"]),
       head=st.booleans())
def test_fuzzed_files_give_a_result_or_one_line_and_exit_2(tmp_path_factory, body, suffix,
                                                           head):
    folder = tmp_path_factory.mktemp("fuzz")
    f = folder / f"s{suffix}"
    prefix = {".yaml": HEAD, ".json": "", ".toml": 'start = [0.2, 0.2, 0]\ngoal = [1, 1]\n'}
    f.write_text((prefix[suffix] if head else "") + body, encoding="utf-8")
    r = runner.invoke(app, ["plan", str(f), "--json"])
    assert r.exit_code in (0, 1, 2), r.output
    assert "Traceback" not in r.output
    if r.exit_code == 2:
        assert r.stdout == "" and len(r.stderr.strip().splitlines()) == 1
    else:
        json.loads(r.stdout)
