"""Every example of the user pages runs, so that the docs cannot drift from the code.

Each fenced block of README.md and the user pages of docs/ is collected with the HTML
comments written just above it (between the block before it and its fence):

- a ``python`` block is run whole, in a fresh namespace, in a scratch folder;
- a ``console`` block's ``$ pfnav ...`` lines are run in order (in one scratch folder
  that holds a link to ``examples/``), each through the CLI in this process, with the
  counts cut to tiny ones (``TINY``, ``AT_MOST``); each must exit 0 or 1 (planned, not
  reached), and the lines written under it are its output, compared line by line;
- a ``sh`` block's lines are commands, run the same way;
- a ``yaml`` block that holds ``start`` is a scenario and is loaded (a list: each item),
  its ``navigator:`` section checked as ``pfnav simulate`` checks it;
- ``bash`` blocks are the install and test commands that ``.ci/run`` runs as written.

``<!-- not-run: why -->`` above a block skips it, saying why (the skip is in the test
report); ``<!-- slow -->`` marks it slow (``-m "not slow"`` leaves it out);
``<!-- example: name -->`` names it, an anchor that other tests find it by.
"""

from __future__ import annotations

import os
import re
import shlex
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

import pfnav
from pfnav.cli import app

ROOT = Path(__file__).parents[2]
#: The pages whose examples are run: the README and the user pages (not the generated,
#: API or benchmark pages, nor the development notes).
PAGES = ["README.md", *(f"docs/{name}.md" for name in (
    "index", "quickstart", "scenarios", "paper", "methods", "navigator", "simulate",
    "match", "viewer", "tuning", "firasim", "envs"))]
#: Options whose counts are cut to these, so that a documented sweep runs in a moment.
TINY = {"--n": "2", "-n": "2", "--count": "2", "--trials": "2", "--check-n": "2",
        "--episodes": "1", "--batch": "2", "--jobs": "1", "-j": "1", "--budget": "2"}
#: Options cut to at most this.
AT_MOST = {"--seconds": 2.0}
#: The extras' packages: an example that needs one this install lacks is skipped.
EXTRAS = ("gymnasium", "optuna", "distributed", "fastapi", "uvicorn", "google")

FENCE = re.compile(r"^```(\w*)\s*$")
COMMENT = re.compile(r"<!--\s*([\w-]+)\s*:?\s*(.*?)\s*-->")


@dataclass
class Block:
    """One fenced block of a page: where it starts, its language, its text and the marker
    comments above it (``{"not-run": why, "slow": "", "example": name}``)."""

    page: str
    line: int
    lang: str
    text: str
    marks: dict[str, str]

    @property
    def id(self) -> str:
        return f"{self.page}:{self.line}"


def blocks(page: str) -> list[Block]:
    """The fenced blocks of ``page``, in order, each with the markers just above it."""
    out: list[Block] = []
    marks: dict[str, str] = {}
    lang, start, body = None, 0, []
    for number, line in enumerate((ROOT / page).read_text(encoding="utf-8").splitlines(), 1):
        fence = FENCE.match(line)
        if lang is None:
            if fence:
                lang, start, body = fence.group(1), number, []
            else:
                for key, value in COMMENT.findall(line):
                    marks[key] = value
        elif line.strip() == "```":
            out.append(Block(page, start, lang, "\n".join(body), marks))
            lang, marks = None, {}
        else:
            body.append(line)
    assert lang is None, f"{page}:{start}: a block that is never closed"
    return out


def example(page: str, name: str) -> str:
    """The text of the block that ``<!-- example: name -->`` names on ``page``: the stable
    anchor by which a test finds a page's example."""
    found = [b for b in blocks(page) if b.marks.get("example") == name]
    assert len(found) == 1, f"{page}: {len(found)} blocks named {name!r}"
    return found[0].text


ALL = [b for page in PAGES for b in blocks(page)]


def _param(block: Block):
    marks = [pytest.mark.slow] if "slow" in block.marks else []
    return pytest.param(block, id=block.id, marks=marks)


def _runnable(lang: str) -> list:
    return [_param(b) for b in ALL if b.lang == lang]


def _skip_if_not_run(block: Block) -> None:
    if "not-run" in block.marks:
        pytest.skip(f"marked not-run: {block.marks['not-run']}")


@pytest.fixture
def scratch(tmp_path, monkeypatch):
    """A scratch folder as the working directory, holding a link to ``examples/``; the
    registries of methods and strategies as they were, afterwards."""
    (tmp_path / "examples").symlink_to(ROOT / "examples")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    from pfnav.planners.registry import METHODS
    from pfnav.soccer.strategy import STRATEGIES
    methods, strategies = dict(METHODS), dict(STRATEGIES)
    yield tmp_path
    METHODS.clear()
    METHODS.update(methods)
    STRATEGIES.clear()
    STRATEGIES.update(strategies)


@pytest.mark.parametrize("block", _runnable("python"))
def test_a_python_example_runs(block, scratch):
    _skip_if_not_run(block)
    try:
        exec(compile(block.text, block.id, "exec"), {"__name__": "__docs__"})  # noqa: S102
    except ModuleNotFoundError as exc:
        if exc.name and exc.name.split(".")[0] in EXTRAS:
            pytest.skip(f"needs an extra: {exc.name} is not installed")
        raise


def commands(block: Block) -> list[tuple[str, list[str]]]:
    """A console or sh block's commands, each with the output lines written under it (a
    console block's; none for sh). A line ending in ``\\`` goes on on the next."""
    out: list[tuple[str, list[str]]] = []
    lines = block.text.splitlines()
    k = 0
    while k < len(lines):
        line = lines[k]
        k += 1
        if block.lang == "console" and not line.startswith("$ "):
            assert out, f"{block.id}: output before any command: {line!r}"
            out[-1][1].append(line)
            continue
        command = line[2:] if line.startswith("$ ") else line
        while command.rstrip().endswith("\\") and k < len(lines):
            command = command.rstrip()[:-1] + " " + lines[k].strip()
            k += 1
        if command.strip() and not command.lstrip().startswith("#"):
            out.append((command, []))
    return out


def tiny(args: list[str]) -> list[str]:
    """The arguments with each count cut to a tiny one."""
    args = list(args)
    for k, arg in enumerate(args[:-1]):
        if arg in TINY:
            args[k + 1] = TINY[arg]
        elif arg in AT_MOST:
            args[k + 1] = f"{min(float(args[k + 1]), AT_MOST[arg]):g}"
    return args


def run_command(command: str, where: str) -> tuple[int, str]:
    """Run one documented command (``[VAR=value ...] pfnav ARGS [> FILE]``) through the
    CLI in this process: its exit code and standard output."""
    words = shlex.split(command, comments=True)
    env = {}
    while words and re.fullmatch(r"[A-Z_]+=\S*", words[0]):
        name, value = words.pop(0).split("=", 1)
        env[name] = value
    assert words and words[0] == "pfnav", f"{where}: not a pfnav command: {command!r}"
    target = None
    if ">" in words:
        k = words.index(">")
        words, target = words[:k], words[k + 1]
    added = [str(Path(p).resolve()) for p in env.pop("PYTHONPATH", "").split(os.pathsep) if p]
    assert not env, f"{where}: only PYTHONPATH may be set before a command: {command!r}"
    sys.path[:0] = added
    before = set(sys.modules)
    try:
        result = CliRunner().invoke(app, tiny(words[1:]), catch_exceptions=False)
    finally:
        del sys.path[:len(added)]
        if added:  # a strategy module found on that path is not kept for the next command
            for name in set(sys.modules) - before:
                module = sys.modules[name]
                if any(str(getattr(module, "__file__", "")).startswith(p) for p in added):
                    del sys.modules[name]
    if target is not None:
        Path(target).write_text(result.stdout, encoding="utf-8")
    return result.exit_code, result.output


@pytest.mark.parametrize("block", _runnable("console") + _runnable("sh"))
def test_a_documented_command_runs_and_prints_what_the_page_shows(block, scratch):
    _skip_if_not_run(block)
    listed = commands(block)
    assert listed, f"{block.id}: a command block without a command"
    for command, shown in listed:
        try:
            code, output = run_command(command, block.id)
        except ModuleNotFoundError as exc:
            if exc.name and exc.name.split(".")[0] in EXTRAS:
                pytest.skip(f"needs an extra: {exc.name} is not installed")
            raise
        assert code in (0, 1), f"{block.id}: `{command}` exited {code}:\n{output}"
        printed = [line for line in output.splitlines() if not line.startswith("pfnav: ")]
        for line in shown:
            assert line in printed, f"{block.id}: `{command}` no longer prints {line!r}:\n{output}"


@pytest.mark.parametrize("block", _runnable("yaml"))
def test_a_documented_scenario_file_loads(block, scratch):
    from pfnav.robot.simulate import navigator_settings
    from pfnav.scenarios.io import load_scenario

    _skip_if_not_run(block)
    data = yaml.safe_load(block.text)
    items = data if isinstance(data, list) else [data]
    scenes = [s for s in items if isinstance(s, dict) and "start" in s]
    if not scenes:
        pytest.skip("not a scenario (no start)")
    for scene in scenes:
        navigator_settings(load_scenario(scene))


def test_the_markers_name_what_the_tests_look_for():
    named = {(b.page, b.marks["example"]) for b in ALL if "example" in b.marks}
    for anchor in [("docs/navigator.md", "navigator-loop"), ("docs/envs.md", "envs"),
                   ("README.md", "readme-navigator"), ("README.md", "readme-plan")]:
        assert anchor in named
    # Every skipped block says why, and every block is one the tests know how to take.
    for b in ALL:
        assert b.lang in ("python", "console", "sh", "yaml", "bash", "bibtex", "text"), b.id
        if "not-run" in b.marks:
            assert b.marks["not-run"].strip(), f"{b.id}: not-run without a reason"


def test_the_readme_opens_with_the_two_set_up_commands_of_ci():
    first = blocks("README.md")[:2]
    assert [b.text for b in first] == [
        "python3 -m venv .venv && . .venv/bin/activate && pip install . && "
        "pfnav plan paper-1 --plot paper-1.png",
        'pip install ".[test]" && python -m pytest']
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    assert 'pip install ".[test]" && python -m pytest' in ci
    assert "pip install . && pfnav plan paper-1 --plot" in ci


def test_the_readme_is_a_front_door_with_the_headline_markers():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    assert len(text.splitlines()) <= 250
    start, end = text.index("<!-- headline:start -->"), text.index("<!-- headline:end -->")
    assert start < end and "|" in text[start:end]
    assert not re.search(r"not kept|tried, not|/tmp/", text, re.IGNORECASE)
    for page in re.findall(r"\]\((docs/[^)#]+)", text):
        if page.startswith(("docs/benchmarks/", "docs/api/", "docs/cli.md",
                            "docs/architecture.md", "docs/references.md")):
            continue  # written by other parts of the docs
        assert (ROOT / page).exists(), page


def test_the_plan_example_gives_what_its_comment_says():
    result = pfnav.plan("paper-1")
    assert (result.outcome.value, result.steps, round(result.length, 3)) == (
        "reached", 2115, 1.692)


def test_the_scenario_page_has_a_row_for_every_key_the_schema_takes():
    from pfnav.scenarios import schema

    page = (ROOT / "docs" / "scenarios.md").read_text(encoding="utf-8")
    rows = set(re.findall(r"^\| `([\w.]+)` \|", page, re.M))
    for where, model in schema._KEYS.items():
        if where == ("field", "walls"):
            continue  # its eta and d0 are those of params, in field.walls's row
        prefix = "" if where in ((), ("obstacles",)) else ".".join(where) + "."
        for name in model.model_fields:
            assert prefix + name in rows, f"docs/scenarios.md: no row for {prefix + name}"
    # and each group the navigator section takes is named on the page
    from pfnav.robot.settings import GROUPS
    for group in GROUPS:
        assert f"`{group}`" in page


def _table_indices(table: str) -> list[int]:
    """The observation indices a ``Num | Observation`` table names: a row ``n`` is one, a
    row ``a + bk`` is a for each k of the range ``(k = 0…m`` its group's first row gives."""
    out: list[int] = []
    ranges: dict[str, int] = {}
    for num, what in re.findall(r"^\| ([^|]+?) \| ([^|]+?) \|", table, re.M):
        if num.isdigit():
            out.append(int(num))
            continue
        pattern = re.fullmatch(r"(\d+) \+ (\d+)([a-z])", num)
        if pattern is None:
            continue  # the header
        a, b, k = int(pattern.group(1)), int(pattern.group(2)), pattern.group(3)
        given = re.search(rf"\({k} = 0…(\d+)", what)
        if given:
            ranges[k] = int(given.group(1))
        out += [a + b * n for n in range(ranges[k] + 1)]
    return out


def test_the_envs_tables_name_every_observation_value_once():
    pytest.importorskip("gymnasium")
    import gymnasium

    import pfnav.envs  # noqa: F401 - registers the environments

    page = (ROOT / "docs" / "envs.md").read_text(encoding="utf-8")
    for env_id in ("pfnav/Reach-v0", "pfnav/Match-v0"):
        table = page.split(f"`{env_id}`, `Box(", 1)[1].split("\n\n", 2)[1]
        env = gymnasium.make(env_id)
        size = env.observation_space.shape[0]
        assert f"`{env_id}`, `Box(-1.2, 1.2, ({size},), float32)`" in page
        assert sorted(_table_indices(table)) == list(range(size)), env_id
        assert env.action_space.shape == (2,)
    actions = page.split("| Num | Action |", 1)[1].split("\n\n", 1)[0]
    assert _table_indices("| Num | Action |" + actions) == [0, 1]


def test_the_match_page_names_every_teamframe_field_and_record_key(tmp_path):
    import json

    from pfnav.soccer import MatchConfig, TeamFrame, play, write_record

    page = (ROOT / "docs" / "match.md").read_text(encoding="utf-8")
    rows = re.findall(r"^\| `(\w+)` \|", page, re.M)
    assert [f for f in TeamFrame._fields if f in rows] == list(TeamFrame._fields)
    lines = write_record(play(MatchConfig(seconds=0.1)), tmp_path / "m.jsonl").read_text(
        encoding="utf-8").splitlines()
    documented = {name: re.search(rf"^\| {name} \| (.*) \|$", page, re.M).group(1)
                  for name in ("the first: the header", "one a tick", "the last")}
    for line, name in [(lines[0], "the first: the header"), (lines[1], "one a tick"),
                       (lines[-1], "the last")]:
        for key in json.loads(line):
            assert f"`{key}`" in documented[name] or f'"{key}"' in documented[name], (name, key)
