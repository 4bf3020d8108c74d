"""Every per-tick threshold of the Navigator's steps is a named module constant with its
unit, said once (issue 28, item 3): the functions of these modules hold no other number
than the arithmetic's own (0, 1, 2, ½), and each constant is written in one place."""

from __future__ import annotations

import ast
from pathlib import Path

ROBOT = Path(__file__).resolve().parents[2] / "src" / "pfnav" / "robot"
#: The modules of the Navigator's steps.
STEPS = ("navigator.py", "approach.py", "control.py", "field.py", "dodge.py",
         "univector.py", "escape.py")
#: The arithmetic's own numbers.
PLAIN = frozenset({0, 1, 2, 0.5})
#: A function's own formula, by name: the quadratic formula's 4.
FORMULAS = {"approach.py:intercept": frozenset({4})}


def _numbers(path: Path) -> dict[str, set]:
    """Each function's numeric literals but the plain ones (``__init__`` aside: it checks
    the settings' bounds, once, not a tick's thresholds)."""
    out = {}
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and node.name != "__init__":
            found = {n.value for n in ast.walk(node) if isinstance(n, ast.Constant)
                     and isinstance(n.value, (int, float)) and not isinstance(n.value, bool)}
            left = found - PLAIN - FORMULAS.get(f"{path.name}:{node.name}", frozenset())
            if left:
                out[f"{path.name}:{node.name}"] = left
    return out


def test_the_steps_hold_no_unnamed_threshold():
    found = {}
    for name in STEPS:
        found.update(_numbers(ROBOT / name))
    assert found == {}


def test_the_faces_hysteresis_and_the_still_speed_are_said_once():
    from pfnav.robot import control, navigator

    text = "".join((ROBOT / name).read_text(encoding="utf-8") for name in STEPS)
    assert text.count("0.35") == 1 and control.FACE_HYSTERESIS == 0.35
    assert navigator.ROBOT_STILL == navigator.STILL == 0.05  # the old name still imports
