"""The Navigator's settings groups: their tables, their flat names, the old keywords, the
shortcuts, and a scenario file's ``navigator:`` section end to end."""

import dataclasses
import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

import pfnav
from pfnav.cli import app
from pfnav.errors import ScenarioError
from pfnav.robot import Navigator, simulate
from pfnav.robot import settings as st
from pfnav.robot.settings import (
    FLAT,
    GROUPS,
    Approach,
    Control,
    Escape,
    Potential,
    Prediction,
    Safety,
    Settings,
)
from pfnav.robot.simulate import navigator_settings

DOCS = Path(__file__).parents[2] / "docs" / "settings.md"
#: The Navigator's keywords before the groups (issue 28: 42 with robot, rate_hz, method,
#: field_size and engine), each of which now lives in one group.
OLD_KEYWORDS = [
    "xi", "eta", "d0", "walls", "horizon", "cruise", "turn_gain", "stuck_s", "brake",
    "lookahead", "lookahead_step", "barrier", "spiral_radius", "spiral_gain",
    "avoid_distance", "avoid_width", "approach_speed", "approach_method", "ditch_gain",
    "relative_velocity", "escape", "escape_speed", "dodge", "dodge_s", "dodge_margin",
    "safety", "safety_s", "safety_steps", "safety_margin", "safety_walls_s", "approach_fit",
    "approach_run_up", "approach_retry", "stage_distance", "stage_clear", "line_width",
]


@pytest.mark.parametrize("name", list(GROUPS))
def test_every_setting_has_a_row_in_its_groups_table_with_its_real_default(name):
    cls = GROUPS[name]
    rows = st.table(cls)
    fields = {f.name: f.default for f in dataclasses.fields(cls)}
    assert set(rows) == set(fields), (name, set(rows) ^ set(fields))
    for field, default in fields.items():
        unit, written, what = rows[field]
        assert written == st._show(default), (name, field, written, default)
        assert unit and what


def test_a_changed_default_or_a_new_field_without_a_row_fails_the_table_check():
    @dataclasses.dataclass(frozen=True)
    class Bent:
        """| setting | unit | default | what it does |
        |---|---|---|---|
        | `a` | m | 0.1 | a |
        """

        a: float = 0.2
        b: float = 1.0

    rows = st.table(Bent)
    assert rows["a"][1] != st._show(0.2) and "b" not in rows


def test_the_docs_page_is_the_generated_reference():
    text = st.reference()
    for cls in GROUPS.values():
        for f in dataclasses.fields(cls):
            assert f"| `{f.name}` |" in text
    assert DOCS.read_text(encoding="utf-8") == text + "\n", \
        "regenerate docs/settings.md from pfnav.robot.settings.reference()"


def test_every_old_keyword_has_one_place_and_every_setting_one_flat_name():
    assert sorted(FLAT) == sorted(OLD_KEYWORDS)
    places = sorted(FLAT.values())
    assert places == sorted({(g, f.name) for g, cls in GROUPS.items()
                             for f in dataclasses.fields(cls)})
    assert len(set(places)) == len(places)


@pytest.mark.parametrize("old", OLD_KEYWORDS)
def test_an_old_flat_keyword_is_a_type_error_naming_its_group(old):
    if old in ("escape", "safety"):  # now the group's keyword, a switch its shortcut
        return
    group, field = FLAT[old]
    with pytest.raises(TypeError, match=rf"'{old}' is a setting of the {group} group: "
                                        rf"Navigator\({group}={GROUPS[group].__name__}"
                                        rf"\({field}=\.\.\.\)\)"):
        Navigator(**{old: 1.0})
    with pytest.raises(TypeError, match="unexpected keyword argument 'colour'"):
        Navigator(colour=1)


def test_the_shortcuts_are_the_groups_they_stand_for():
    assert Navigator(approach="univector").settings.approach == Approach(method="univector")
    assert Navigator(safety=False).settings.safety == Safety(enabled=False)
    assert Navigator(escape=False).settings.escape == Escape(plan=False)
    assert Navigator().settings == Settings()


def test_the_navigator_reads_its_groups_into_the_attributes_a_step_uses():
    robot = pfnav.DiffDrive()
    nav = Navigator(robot, potential=Potential(d0=0.2, walls=True, lookahead=0.03),
                    control=Control(cruise=0.5, brake=0.25),
                    prediction=Prediction(horizon=0.3), safety=Safety(rollout_s=0.4),
                    approach=Approach(method="ditch", retry=None, ditch_gain=10.0),
                    escape=Escape(stuck_s=1.0, dodge=False))
    assert (nav.d0, nav.walls, nav.lookahead, nav._steps) == (0.2, True, 0.03, 6)
    assert nav.cruise == 0.5 * robot.max_speed and nav.brake == 0.25 * robot.max_accel
    assert nav.horizon == 0.3 and nav.window.horizon == 0.4
    assert (nav.approach_method, nav.approach_retry, nav.ditch_gain) == ("ditch", None, 10.0)
    assert nav.dodge is False and nav._window.window == 60
    assert nav.settings.potential.d0 == 0.2


def test_defaults_and_grouped_speak_flat_names():
    assert st.default("horizon") == 1.0 and st.default("safety_s") == 0.6
    assert st.grouped({"horizon": 0.5, "d0": 0.2, "dodge_s": 2.0}) == {
        "prediction": Prediction(horizon=0.5), "potential": Potential(d0=0.2),
        "escape": Escape(dodge_s=2.0)}
    with pytest.raises(ScenarioError, match="unknown Navigator setting 'horizn'; did you "
                                            "mean 'horizon'"):
        st.grouped({"horizn": 1.0})


def test_groups_are_frozen_and_values_normalised():
    s = Safety(steps=24.0, enabled=1)
    assert s.steps == 24 and type(s.steps) is int and s.enabled is True
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.steps = 3  # type: ignore[misc]
    with pytest.raises(ScenarioError) as e:
        Potential(lookahead=0.001)  # below its step
    assert e.value.key == "lookahead"


SCENE = {"start": [0.2, 0.65, 0], "goal": [1.3, 0.65], "obstacles": [[0.75, 0.62]]}


def _write(tmp_path, navigator) -> str:
    import yaml

    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump({**SCENE, "navigator": navigator}, sort_keys=False), encoding="utf-8")
    return str(path)


def test_a_scenarios_navigator_section_drives_simulate(tmp_path):
    plain = pfnav.load_scenario(SCENE)
    s = pfnav.load_scenario(_write(tmp_path, {"potential": {"lookahead": 0.02},
                                              "control": {"cruise": 0.5}}))
    assert s.navigator == (("potential", "lookahead", 0.02), ("control", "cruise", 0.5))
    nav = Navigator(potential=Potential(lookahead=0.02), control=Control(cruise=0.5))
    run, own, default = simulate(s), simulate(plain, nav), simulate(plain)
    assert (run.poses == own.poses).all() and run.time == own.time
    assert run.time != default.time  # the section is used, not ignored
    # A YAML 1.1 word (on, off, yes, no) is no setting's name: each is read as a bool.
    off = pfnav.load_scenario(_write(tmp_path, {"safety": {"enabled": False}}))
    assert navigator_settings(off).safety == Safety(enabled=False)
    assert pfnav.load_scenario(s.to_mapping()) == s.replace(source="<mapping>")
    r = CliRunner().invoke(app, ["simulate", _write(tmp_path, {"control": {"cruise": 0.5}}),
                                 "--json"])
    assert r.exit_code == 0, r.output
    assert json.loads(r.stdout)["time_s"] == pytest.approx(
        simulate(plain, Navigator(control=Control(cruise=0.5))).time)


@pytest.mark.parametrize("section,key,message", [
    ({"approach": {"methd": "stage"}}, "navigator.approach.methd",
     "unknown key; did you mean 'method'?"),
    ({"aproach": {"method": "stage"}}, "navigator.aproach",
     "unknown key; did you mean 'approach'? allowed: potential, control,"),
    ({"approach": {"method": "spiral"}}, "navigator.approach.method",
     "input should be 'univector', 'ditch' or 'stage'"),
    ({"safety": {"steps": 1.5}}, "navigator.safety.steps", "expected a whole number"),
    ({"escape": {"stuck_s": [1]}}, "navigator.escape.stuck_s", "expected a number"),
    ({"potential": {"d0": 0.2}}, "navigator.potential.d0", "set by the scenario's params.d0"),
    ({"control": 0.5}, "navigator.control", "expected a mapping of settings"),
])
def test_a_bad_navigator_section_is_one_line_naming_the_file_and_key(tmp_path, section, key,
                                                                      message):
    path = _write(tmp_path, section)
    r = CliRunner().invoke(app, ["simulate", path])
    assert r.exit_code == 2, r.output
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in r.output
    assert f"{path}: {key}: " in lines[0] and message in lines[0], lines[0]
