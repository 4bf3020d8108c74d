"""``teams.make``: every bad strategy spec is a PfnavError (exit 2 from the command line),
and a spec from outside the process (``allow_import=False``, the viewer) never imports."""

import sys
import textwrap

import pytest

from pfnav.errors import PfnavError
from pfnav.soccer.teams import make


@pytest.fixture
def mods(tmp_path, monkeypatch):
    """A folder on sys.path with modules that misbehave on import; each writes a file (its
    name and '.ran') when its code runs."""
    def module(name: str, body: str) -> None:
        (tmp_path / f"{name}.py").write_text(textwrap.dedent(f"""\
            import pathlib
            pathlib.Path({str(tmp_path)!r}, {name!r} + ".ran").write_text("ran")
            """) + textwrap.dedent(body))

    module("pfx_side", "class Team:\n    pass\n")
    module("pfx_raises", "raise RuntimeError('boom at import')\n")
    module("pfx_exits", "raise SystemExit(4)\n")
    module("pfx_func", "def team(**kw):\n    raise AssertionError('called')\n")
    (tmp_path / "pfx_syntax.py").write_text("def (:\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    yield tmp_path
    for name in ("pfx_side", "pfx_raises", "pfx_exits", "pfx_func", "pfx_syntax"):
        sys.modules.pop(name, None)


@pytest.mark.parametrize("spec,words", [
    (".x:Y", "expected module:Class"),  # relative: a TypeError from importlib before
    (":X", "expected module:Class"),    # empty module name: a ValueError before
    ("::", "expected module:Class"),
    ("a:", "expected module:Class"),
    ("os.:X", "expected module:Class"),
    ("os path:X", "expected module:Class"),
    ("logging:basicConfig", "not a class"),  # was called with rate_hz= and robot=
    ("math:pi", "not a class"),
    ("os:system", "not a class"),
    ("pfx_syntax:Team", "pfx_syntax' failed while imported \\(SyntaxError"),
    ("pfx_raises:Team", "failed while imported \\(RuntimeError: boom at import"),
    ("pfx_exits:Team", "failed while imported \\(SystemExit"),
    ("pfx_func:team", "not a class"),
    ("pfx_side:Team", "cannot be made as a strategy"),  # a class that takes no settings
    ("x" * 10_000 + ":Y", "cannot import module"),
])
def test_every_bad_spec_is_a_pfnav_error_of_one_short_line(mods, spec, words):
    with pytest.raises(PfnavError, match=words) as info:
        make(spec, option="--blue")
    line = str(info.value)
    assert line.startswith("--blue: ") and "\n" not in line and len(line) < 400


def test_a_function_named_as_a_strategy_is_never_called(mods):
    with pytest.raises(PfnavError, match="not a class"):
        make("pfx_func:team")  # the function raises AssertionError if called


@pytest.mark.parametrize("spec", ["pfx_side:Team", "pfx_raises:Team", "logging:basicConfig",
                                  "no_such_module_x:Team", "os:system", ".x:Y", "::",
                                  "pfx_side:Team[far=1]", "pfnav:Nope"])
def test_outside_the_process_module_class_is_refused_before_any_import(mods, spec):
    before = set(sys.modules)
    with pytest.raises(PfnavError) as info:
        make(spec, option="blue", allow_import=False)
    line = str(info.value)
    assert "only a registered strategy" in line and "chaser, idle, pfnav" in line
    # The same words whether the module exists or not: nothing tells which are installed.
    assert "cannot import" not in line and "has no" not in line and "failed" not in line
    assert not (mods / "pfx_side.ran").exists() and not (mods / "pfx_raises.ran").exists()
    assert set(sys.modules) - before == set()


def test_outside_the_process_registered_names_and_settings_are_taken():
    assert callable(make("pfnav[far=0.5,contest=0.1]", allow_import=False).act)
    assert callable(make("chaser", allow_import=False).act)
    assert callable(make("idle", allow_import=False).act)
    with pytest.raises(PfnavError, match="did you mean 'chaser'") as info:
        make("chasr", option="yellow", allow_import=False)
    assert "module:Class" not in str(info.value)
    with pytest.raises(PfnavError, match="far"):
        make("pfnav[far=nan]", allow_import=False)


def test_in_its_own_process_module_class_still_works(mods):
    (mods / "pfx_good.py").write_text(textwrap.dedent("""\
        class Team:
            def __init__(self, rate_hz, robot=None, lead=1.0):
                self.lead = lead
            def reset(self):
                pass
            def act(self, frame):
                return [(0.0, 0.0)] * 3
        """))
    try:
        assert make("pfx_good:Team[lead=2]").lead == 2.0
    finally:
        sys.modules.pop("pfx_good", None)


@pytest.mark.parametrize("spec", [".x:Y", ":X", "::", "logging:basicConfig"])
def test_pfnav_match_exits_2_with_one_line_for_a_bad_spec(spec):
    from typer.testing import CliRunner

    from pfnav.cli import app

    r = CliRunner().invoke(app, ["match", "--seconds", "1", "--blue", spec])
    assert r.exit_code == 2, r.output
    assert r.stderr.startswith("pfnav: error: --blue: ") and r.stderr.count("\n") == 1
