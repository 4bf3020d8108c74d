"""The robot layer's modules are sized by what they hold (issue 28, item 6): at most
``MODULE_LINES`` lines a module and ``FUNCTION_LINES`` a function, but for the few named
below, each held under a ceiling of its own with its reason."""

from __future__ import annotations

import ast
from pathlib import Path

ROBOT = Path(__file__).resolve().parents[2] / "src" / "pfnav" / "robot"
MODULE_LINES = 350
FUNCTION_LINES = 60
#: Modules over the limit, each under its ceiling (lines), and why.
LONG_MODULES = {
    # about 90 of them are __init__'s: its settings checked (or, with item 1's groups,
    # unpacked) into the plain attributes a tick reads, one line each
    "navigator.py": 410,
    # item 1's settings groups (beside this branch, not on it): six frozen dataclasses,
    # each with the table of its settings that the docs' reference is made from
    "settings.py": 440,
}
#: Functions over the limit, each under its ceiling (lines), and why.
LONG_FUNCTIONS = {
    "navigator.py:Navigator.__init__": 95,  # its settings, as above
    # the closed loop: its checks, the camera's late and noisy frames, the judge and the
    # record are a dozen locals a tick (the other robots and the ball are helpers now);
    # split further, each piece would take them all as arguments
    "simulate.py:simulate": 120,
    # a frame's fast path: one function so that no call is made per argument a tick
    "frame.py:inputs": 85,
}


def _functions(tree: ast.Module):
    """(qualified name, lines) of every function and method in a module."""
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            yield node.name, node.end_lineno - node.lineno + 1
        elif isinstance(node, ast.ClassDef):
            for item in node.body:
                if isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    yield f"{node.name}.{item.name}", item.end_lineno - item.lineno + 1


def test_robot_modules_are_at_most_350_lines_but_the_named_few():
    for path in sorted(ROBOT.glob("*.py")):
        lines = len(path.read_text(encoding="utf-8").splitlines())
        assert lines <= LONG_MODULES.get(path.name, MODULE_LINES), (path.name, lines)


def test_robot_functions_are_at_most_60_lines_but_the_named_few():
    for path in sorted(ROBOT.glob("*.py")):
        for name, lines in _functions(ast.parse(path.read_text(encoding="utf-8"))):
            where = f"{path.name}:{name}"
            assert lines <= LONG_FUNCTIONS.get(where, FUNCTION_LINES), (where, lines)


def test_the_exceptions_name_what_is_there():
    names = {f"{p.name}:{n}" for p in ROBOT.glob("*.py")
             for n, _ in _functions(ast.parse(p.read_text(encoding="utf-8")))}
    assert set(LONG_FUNCTIONS) <= names
    assert set(LONG_MODULES) - {"settings.py"} <= {p.name for p in ROBOT.glob("*.py")}
