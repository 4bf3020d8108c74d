"""tools/search_strategy.py: the joint search of the strategy's settings runs end to end
through pfnav.tune's run_study, scores the shipped settings in the same run, reads them from
Roles's signature, and refuses bad arguments in one line."""

import inspect
import json
import math

import pytest
from toolkit import load, numbers
from toolkit import run as run_tool

from pfnav.soccer.teams import make

pytest.importorskip("optuna")

def test_a_tiny_search_runs_end_to_end_and_scores_the_shipped_settings(tmp_path):
    out = tmp_path / "joint.json"
    run = run_tool("search_strategy.py", "--budget", "2", "--matches", "1",
         "--seconds", "1", "--check-n", "1", "--top", "1", "--json", str(out))
    assert run.returncode == 0, run.stderr
    assert "shipped (0)" in run.stdout
    result = json.loads(out.read_text())
    assert set(result) >= {"tool", "args", "space", "shipped", "shipped_score", "top", "study"}
    tool = load("search_strategy")
    assert result["shipped"]["params"] == tool.shipped()
    assert result["study"]["all"][0]["params"] == tool.shipped()  # trial 0: the defaults
    assert result["study"]["trials"] == 2 and len(result["top"]) == 1
    top = result["top"][0]
    assert top["trial"] == 1 and set(top["params"]) == set(tool.SPACE)
    for row in (top["held_out"], result["shipped"]["held_out"]):
        assert set(row) >= {"score", "goal_difference", "touches", "touch_ratio"}
        assert row["scenes"] == 1
    assert all(math.isfinite(v) for v in numbers(result))


def test_the_shipped_settings_are_roles_defaults_and_inside_the_space():
    tool = load("search_strategy")
    params = inspect.signature(type(make("pfnav")).__init__).parameters
    shipped = tool.shipped()
    assert set(shipped) == set(tool.SPACE) <= set(params)
    for k, (low, high, _) in tool.SPACE.items():
        assert shipped[k] == params[k].default and low <= shipped[k] <= high


def test_the_score_is_the_goal_difference_less_the_touch_penalty(monkeypatch):
    tool = load("search_strategy")
    rows = [{"a_goals": 3, "b_goals": 1, "a_contacts_per_min": 6.0,
             "b_contacts_per_min": 50.0},
            {"a_goals": 0, "b_goals": 1, "a_contacts_per_min": 4.0,
             "b_contacts_per_min": 50.0}]
    seen = {}

    def matches(n, seed, seconds, a, b, **kw):
        seen.update(n=n, seed=seed, seconds=seconds, a=a, b=b)
        return rows

    monkeypatch.setattr(tool, "run_matches", matches)
    scores = tool.scorer(60.0, 0.085, 10.0)(2, 7)({"far": 0.5, "push": 0.25})
    assert seen == {"n": 2, "seed": 7, "seconds": 60.0, "a": "pfnav[far=0.5,push=0.25]",
                    "b": "chaser"}
    assert scores["goal_difference"] == 0.5 and scores["touch_ratio"] == pytest.approx(0.1)
    assert scores["score"] == pytest.approx(0.5 - 10.0 * (0.1 - 0.085))
    assert tool.scorer(60.0, 0.2, 10.0)(2, 7)({})["score"] == 0.5  # under the limit


def test_the_spec_is_taken_by_the_strategy():
    tool = load("search_strategy")
    made = make(tool.spec({"far": 0.5, "hold_s": 0.25, "run_up": 0.05}))
    assert made.far == 0.5 and made.hold == 15


@pytest.mark.parametrize("argv, says", [
    (["--budget", "0"], "--budget"),
    (["--seconds", "inf"], "--seconds"),
    (["--matches", "two"], "--matches"),
    (["--storage", "sqlite:///a\x07.db"], "--storage"),
    (["--json", "/nonexistent/folder/out.json"], "--json"),
])
def test_a_bad_argument_is_one_line_and_exit_2(argv, says, capsys):
    tool = load("search_strategy")
    with pytest.raises(SystemExit) as exit_:
        tool.main(argv)
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("search_strategy: error:") and says in err
