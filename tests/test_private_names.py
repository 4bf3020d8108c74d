"""No module reaches into another's private names: ``other._name`` is read only where
``other`` is ``self`` or ``cls`` (a class's own), across every module of the package."""

from __future__ import annotations

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src" / "pfnav"
#: A NamedTuple's public API, spelt with a leading underscore so as not to clash with its
#: fields (``typing.NamedTuple``).
NAMEDTUPLE_API = frozenset({"_replace", "_asdict", "_fields", "_make"})
#: Whose private names a method may read: its own object and its own class.
OWN = frozenset({"self", "cls"})
#: A third party's handles that have no public accessor, read only where named: pymunk's
#: Chipmunk pointers, through which the match physics reads, sets and steps its bodies
#: (issue 31: pymunk's Python properties and ``Space.step`` were a third of its tick;
#: ``tests/soccer/test_tick_speed.py`` holds the two paths to the same bits).
FOREIGN = {"soccer/physics.py": frozenset({"b._body", "c._body", "self.ball._body",
                                           "space._space"})}


def private_reaches(tree: ast.AST) -> list[tuple[int, str]]:
    """(line, ``owner._name``) for each private attribute read or set on anything but
    ``self`` or ``cls`` (dunders and a NamedTuple's API are public)."""
    out = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Attribute):
            continue
        name = node.attr
        if not name.startswith("_") or (name.startswith("__") and name.endswith("__")):
            continue
        if name in NAMEDTUPLE_API:
            continue
        if isinstance(node.value, ast.Name) and node.value.id in OWN:
            continue
        out.append((node.lineno, f"{ast.unparse(node.value)}.{name}"))
    return out


def test_no_module_reaches_into_anothers_private_names():
    found = {}
    for path in sorted(SRC.rglob("*.py")):
        where = str(path.relative_to(SRC))
        hits = [hit for hit in private_reaches(ast.parse(path.read_text(encoding="utf-8")))
                if hit[1] not in FOREIGN.get(where, ())]
        if hits:
            found[where] = hits
    assert found == {}


def test_the_walk_finds_what_it_is_meant_to():
    def reaches(code):
        return [what for _, what in private_reaches(ast.parse(code))]

    assert reaches("nav._predicted(x)") == ["nav._predicted"]
    assert reaches("nav.lined_up = nav._field") == ["nav._field"]
    assert reaches("a.b._c = 1") == ["a.b._c"]
    assert reaches("self._x; cls._y; frame._replace(a=1); t._asdict(); o.__class__") == []
    assert reaches("self.robot._half") == ["self.robot._half"]
