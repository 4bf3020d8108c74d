"""The ``>>>`` examples in pfnav's docstrings run, so an example that lies fails.

Every module of the package whose source holds ``>>>`` is found by walking the files (an
example added later is run without listing it here) and imported alone: a module that
needs an extra this install lacks (``.[envs]``, ``.[viewer]``, ...) is skipped, naming the
extra's package, where pytest's ``--doctest-modules`` would fail the whole collection.
"""

import doctest
import importlib
import io
import types
from pathlib import Path

import pytest

import pfnav

#: Long floats and wrapped reprs: ``...`` stands for any text, runs of spaces are one.
FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE

ROOT = Path(pfnav.__file__).parent


def modules_with_examples() -> list[str]:
    """The dotted names of pfnav's modules whose source holds a ``>>>`` prompt."""
    names = []
    for path in sorted(ROOT.rglob("*.py")):
        if ">>>" not in path.read_text(encoding="utf-8"):
            continue
        parts = ("pfnav", *path.relative_to(ROOT).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        names.append(".".join(parts))
    return names


def run_examples(module: types.ModuleType) -> tuple[int, int, str]:
    """Run every docstring example of ``module``: (failed, attempted, the failures' report)."""
    out = io.StringIO()
    runner = doctest.DocTestRunner(optionflags=FLAGS)
    for test in doctest.DocTestFinder().find(module):
        runner.run(test, out=out.write)
    failed, attempted = runner.summarize(verbose=False)
    return failed, attempted, out.getvalue()


def test_examples_are_found():
    """The walk finds the package's examples (an empty walk would make every run pass)."""
    names = modules_with_examples()
    assert "pfnav" in names and "pfnav.soccer" in names


@pytest.mark.parametrize("name", modules_with_examples())
def test_examples_hold(name):
    """Each ``>>>`` example of the module prints what its docstring says."""
    try:
        module = importlib.import_module(name)
    except ModuleNotFoundError as exc:
        if exc.name is None or exc.name.split(".")[0] == "pfnav":
            raise
        pytest.skip(f"{name} needs {exc.name!r}, an optional extra not installed")
    failed, attempted, report = run_examples(module)
    assert attempted > 0, f"{name} holds '>>>' but doctest finds no example in its docstrings"
    assert failed == 0, f"{failed} of {attempted} examples of {name} fail:\n{report}"


def test_a_lying_example_fails():
    """The runner reports an example whose printed result differs from the docstring's."""
    module = types.ModuleType("liar", ">>> 1 + 1\n3\n>>> 0.1 + 0.2\n0.3000...\n")
    failed, attempted, report = run_examples(module)
    assert (failed, attempted) == (1, 2)
    assert "Expected:\n    3\nGot:\n    2" in report
