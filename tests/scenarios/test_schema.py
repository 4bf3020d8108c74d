import json
import math

import numpy as np
import pytest

import pfnav
from pfnav import ScenarioError
from pfnav.scenarios import BUILTINS

YAML = """\
name: demo
start: [1.1, 0.1, 100]
goal: [0.1, 1.2]
obstacles:
  - [0.2, 0.2]
  - {center: [0.4, 0.4], shape: square, size: 0.075}
  - {center: [0.6, 0.6], shape: disc, size: 0.075}
  - {center: [0.8, 0.8], shape: square, angle_deg: 30}
params: {xi: 1.0, eta: 2.82, d0: 0.14, delta: 0.0008}
field: {size: [1.5, 1.3], walls: true}
max_steps: 5000
"""

TOML = """\
name = "demo"
start = [1.1, 0.1, 100]
goal = [0.1, 1.2]
obstacles = [
  [0.2, 0.2],
  {center = [0.4, 0.4], shape = "square", size = 0.075},
  {center = [0.6, 0.6], shape = "disc", size = 0.075},
  {center = [0.8, 0.8], shape = "square", angle_deg = 30},
]
max_steps = 5000
[params]
xi = 1.0
eta = 2.82
d0 = 0.14
delta = 0.0008
[field]
size = [1.5, 1.3]
walls = true
"""

MAPPING = {
    "name": "demo", "start": (1.1, 0.1, 100), "goal": np.array([0.1, 1.2]),
    "obstacles": [[0.2, 0.2], {"center": [0.4, 0.4], "shape": "square", "size": 0.075},
                  {"center": [0.6, 0.6], "shape": "disc", "size": 0.075},
                  {"center": [0.8, 0.8], "shape": "square", "angle_deg": 30}],
    "params": {"xi": 1.0, "eta": 2.82, "d0": 0.14, "delta": 0.0008},
    "field": {"size": [1.5, 1.3], "walls": True}, "max_steps": 5000,
}


def test_yaml_toml_json_and_mapping_give_the_same_plan(tmp_path):
    (tmp_path / "demo.yaml").write_text(YAML)
    (tmp_path / "demo.toml").write_text(TOML)
    (tmp_path / "demo.json").write_text(json.dumps({**MAPPING, "start": [1.1, 0.1, 100],
                                                   "goal": [0.1, 1.2]}))
    plans = [pfnav.plan(tmp_path / f"demo.{ext}") for ext in ("yaml", "toml", "json")]
    plans.append(pfnav.plan(MAPPING))
    for other in plans[1:]:
        assert other.outcome == plans[0].outcome
        np.testing.assert_array_equal(other.path, plans[0].path)
    s = pfnav.load_scenario(tmp_path / "demo.toml")
    assert [o.shape for o in s.obstacles] == ["point", "square", "disc", "square"]
    assert s.obstacles[3].size == 0.075 and s.obstacles[3].angle == pytest.approx(math.pi / 6)
    assert s.walls is not None and s.walls.d0 == 0.14


def test_defaults_are_the_papers():
    s = pfnav.load_scenario({"start": [0.2, 0.2, 0], "goal": [1, 1]})
    assert (s.params.xi, s.params.eta, s.params.d0, s.params.delta) == (1.0, 2.82, 0.14, 0.0008)
    assert s.field_size == (1.5, 1.3) and s.obstacles == () and s.walls is None
    assert s.distance == "center" and s.tolerance == s.params.delta
    assert s.max_steps > 0


def test_builtins_are_the_papers_experiments():
    assert set(BUILTINS) == {"paper-1", "paper-2", "paper-3"}
    s = pfnav.load_scenario("paper-2")
    assert s.start[:2] == (1.15, 0.25) and s.goal == (0.15, 0.95)
    assert [o.center for o in s.obstacles] == [(0.95, 0.30), (1.00, 0.75), (0.75, 0.65),
                                               (0.40, 0.60), (0.40, 0.95)]
    assert all(o.shape == "square" and o.size == 0.075 for o in s.obstacles)


def test_round_trip_through_a_mapping():
    s = pfnav.load_scenario("paper-1")
    again = pfnav.load_scenario(s.to_mapping())
    assert again.obstacles == s.obstacles and again.goal == s.goal
    assert again.start == pytest.approx(s.start)


BAD = [
    ({"goal": [1, 1]}, "start", "is required"),
    ({"start": [0.2, 0.2, 0], "goal": [1, 1], "obstacle": []}, "obstacle",
     "did you mean 'obstacles'"),
    ({"start": [0.2, 0.2, 0], "goal": [1, 1], "params": {"d_0": 0.1}}, "params.d_0",
     "did you mean 'd0'"),
    ({"start": [0.2, 0.2, 0], "goal": [1, 1], "params": {"d0": 0}}, "params.d0",
     "greater than 0"),
    ({"start": [0.2, 0.2, 0], "goal": [1, 1], "params": {"eta": -1}}, "params.eta",
     "greater than or equal to 0"),
    ({"start": [0.2, 0.2, 0], "goal": [1, 1], "params": {"delta": -0.1}}, "params.delta",
     "greater than or equal to 0.000001"),
    ({"start": [0.2, 0.2, 0], "goal": [1, 1], "params": {"delta": 1e-9}}, "params.delta",
     "greater than or equal to 0.000001"),
    ({"start": [0.2, float("nan"), 0], "goal": [1, 1]}, "start.1", "finite"),
    ({"start": [0.2, 0.2, 0], "goal": [1, float("inf")]}, "goal.1", "finite"),
    ({"start": [0.2, 0.2], "goal": [1, 1]}, "start", "expected [x, y, theta_deg]"),
    ({"start": [0.2, 0.2, 0], "goal": ["a", 1]}, "goal.0", "valid number"),
    ({"start": [0.2, 0.2, 0], "goal": [1, 1], "max_steps": 1.5}, "max_steps", "integer"),
    ({"start": [0.2, 0.2, 0], "goal": [1, 1], "distance": "edge"}, "distance", "'center'"),
    ({"start": [2.0, 0.2, 0], "goal": [1, 1]}, "start", "outside the field"),
    ({"start": [0.2, 0.2, 0], "goal": [1, -0.1]}, "goal", "outside the field"),
    ({"start": [0.2, 0.2, 0], "goal": [1, 1], "obstacles": [{"center": [1, 1]}]}, "goal",
     "inside obstacle 0"),
    ({"start": [0.2, 0.2, 0], "goal": [1, 1], "obstacles": [[0.21, 0.2]]}, "start",
     "overlaps obstacle 0"),
    ({"start": [0.01, 0.2, 0], "goal": [1, 1]}, "start", "leaves the field"),
    ({"start": [0.2, 0.2, 0], "goal": [1, 1], "obstacles": [5]}, "obstacles.0",
     "an obstacle is [x, y]"),
    ({"start": [0.2, 0.2, 0], "goal": [1, 1], "field": {"walls": "yes"}}, "field.walls",
     "expected true, false or a mapping"),
]


@pytest.mark.parametrize("raw,key,message", BAD, ids=[b[1] + ":" + b[2] for b in BAD])
def test_bad_input_names_the_key_and_what_is_allowed(raw, key, message):
    with pytest.raises(ScenarioError) as info:
        pfnav.load_scenario(raw)
    assert info.value.key == key
    assert message in info.value.message
    assert "\n" not in str(info.value)


def test_errors_from_files_name_the_file(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("start: [0.2, 0.2, 0]\ngoal: [1, 1]\nparams: {d0: -1}\n")
    with pytest.raises(ScenarioError, match=r"bad\.yaml: params\.d0: "):
        pfnav.load_scenario(bad)
    broken = tmp_path / "broken.yaml"
    broken.write_text("start: [0.2, 0.2, 0\ngoal: [1, 1]\n")
    with pytest.raises(ScenarioError, match=r"broken\.yaml: malformed YAML at line \d"):
        pfnav.load_scenario(broken)
    (tmp_path / "broken.toml").write_text("start = [0.2, \n")
    with pytest.raises(ScenarioError, match="malformed TOML"):
        pfnav.load_scenario(tmp_path / "broken.toml")
    (tmp_path / "broken.json").write_text("{\"start\": }")
    with pytest.raises(ScenarioError, match="malformed JSON at line 1"):
        pfnav.load_scenario(tmp_path / "broken.json")
    (tmp_path / "list.yaml").write_text("- 1\n- 2\n")
    with pytest.raises(ScenarioError, match="a scenario is a mapping"):
        pfnav.load_scenario(tmp_path / "list.yaml")
    (tmp_path / "s.txt").write_text("x")
    with pytest.raises(ScenarioError, match="unknown file type '.txt'"):
        pfnav.load_scenario(tmp_path / "s.txt")
    with pytest.raises(ScenarioError, match="no such file, and not a built-in"):
        pfnav.load_scenario(tmp_path / "missing.yaml")


def test_overrides_are_checked_like_a_file():
    r = pfnav.plan("paper-1", d0=0.2, max_steps=300)
    assert r.outcome.value == "step_limit" and r.steps == 300
    with pytest.raises(ScenarioError, match="paper-1: params.d0: "):
        pfnav.plan("paper-1", d0=-1)
    with pytest.raises(ScenarioError, match="did you mean 'delta'"):
        pfnav.plan("paper-1", detla=0.001)
    with pytest.raises(ScenarioError, match="method: unknown method 'papr'; did you mean 'paper'"):
        pfnav.plan("paper-1", method="papr")


#: The example scenario files (examples/ also holds a strategy, my_team.py).
EXAMPLES = sorted(p for p in (__import__("pathlib").Path(__file__).parents[2] / "examples")
                  .iterdir() if p.suffix in (".yaml", ".yml", ".toml", ".json"))


#: What each example does: the corridor is run straight down, the other two hold the
#: robot in the minimum their robots' barriers make (a README example of the paper's trap).
EXAMPLE_OUTCOMES = {"corridor": "reached", "mixed-shapes": "local_minimum",
                    "penalty-area": "local_minimum", "moving-robots": "reached"}


def test_every_example_has_an_expected_outcome():
    assert sorted(p.stem for p in EXAMPLES) == sorted(EXAMPLE_OUTCOMES)


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_examples_load_and_plan(path, consistent):
    s = pfnav.load_scenario(path)
    assert s.name == path.stem and s.description
    r = pfnav.plan(s)
    assert r.outcome.value == EXAMPLE_OUTCOMES[path.stem]
    consistent(s, r)


@pytest.mark.parametrize("text,warns", [
    ("start: [0.2, 0.2, 1.745]\ngoal: [1.2, 1.0]\n", True),
    ("start: [0.2, 0.2, 0]\ngoal: [1.2, 1.0]\nobstacles: [{center: [0.6, 0.6], angle_deg: 0.5}]\n",
     True),
    ("start: [0.2, 0.2, 0]\ngoal: [1.2, 1.0]\n", False),          # 0 is a multiple of 15
    ("start: [0.2, 0.2, 100]\ngoal: [1.2, 1.0]\n", False),        # past 2π: degrees
    ("start: [0.2, 0.2, 1.745]\ngoal: [1.2, 1.0]\nobstacles: [{center: [0.6, 0.6], "
     "angle_deg: 30}]\n", False),                                  # one angle past 2π
])
def test_angles_that_look_like_radians_get_one_warning(tmp_path, text, warns):
    import warnings

    from pfnav.errors import PfnavWarning

    f = tmp_path / "s.yaml"
    f.write_text(text)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        pfnav.load_scenario(f)
    mine = [w for w in caught if issubclass(w.category, PfnavWarning)]
    assert len(mine) == (1 if warns else 0)
    if warns:
        assert str(f) in str(mine[0].message) and "radians" in str(mine[0].message)


def test_the_radians_warning_is_one_line_on_stderr_from_the_command(tmp_path, monkeypatch,
                                                                   capsys):
    from pfnav import cli

    f = tmp_path / "s.yaml"
    f.write_text("start: [0.2, 0.2, 1.745]\ngoal: [1.2, 1.0]\n")
    monkeypatch.setattr("sys.argv", ["pfnav", "plan", str(f), "--json"])
    with pytest.raises(SystemExit) as info:
        cli.main()
    out = capsys.readouterr()
    assert info.value.code == 0 and json.loads(out.out)["outcome"] == "reached"
    assert out.err.startswith("pfnav: warning: ") and len(out.err.strip().splitlines()) == 1
