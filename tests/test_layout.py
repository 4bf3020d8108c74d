"""The house's shape, checked: the import graph, the layers, the modules' sizes."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).parents[1] / "src"
MODULES = {
    ".".join(p.relative_to(SRC).with_suffix("").parts).removesuffix(".__init__"): p
    for p in sorted((SRC / "pfnav").rglob("*.py"))
}
PACKAGES = {name for name, p in MODULES.items() if p.name == "__init__.py"}
#: Where a pfnav import inside a function is allowed, and why: the CLI loads only what a
#: command needs (start-up time), and pfnav.paper loads matplotlib only to draw.
LAZY_OK = {"pfnav.cli", "pfnav.benchcli", "pfnav.soccercli", "pfnav.tunecli", "pfnav.paper",
           # an environment draws itself (matplotlib) only when asked to render
           "pfnav.envs.render", "pfnav.envs.reach", "pfnav.envs.match"}


def _resolve(node, here: str) -> list[str]:
    """The pfnav modules an import statement loads (a package's submodule by name)."""
    if isinstance(node, ast.Import):
        return [a.name for a in node.names if a.name.split(".")[0] == "pfnav"]
    base = node.module or ""
    if node.level:
        parts = here.split(".")
        keep = parts if here in PACKAGES else parts[:-1]
        base = ".".join(keep[: len(keep) - node.level + 1] + ([base] if base else []))
    if base.split(".")[0] != "pfnav":
        return []
    out = []
    for a in node.names:
        sub = f"{base}.{a.name}"
        out.append(sub if sub in MODULES else base)
    return out


def _imports(name: str):
    """(module-level imports, imports inside functions) of one module."""
    tree = ast.parse(MODULES[name].read_text(encoding="utf-8"))
    top, inner = set(), set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            inner.update(_resolve(node, name))
    for node in tree.body:
        for sub in ast.walk(node):
            if isinstance(sub, (ast.FunctionDef, ast.AsyncFunctionDef)):
                break
            if isinstance(sub, (ast.Import, ast.ImportFrom)):
                top.update(_resolve(sub, name))
    return top, inner - top


GRAPH = {name: _imports(name) for name in MODULES}


def test_the_module_level_import_graph_has_no_cycle():
    state: dict[str, int] = {}

    def visit(name, trail):
        if state.get(name) == 1:
            pytest.fail("import cycle: " + " -> ".join(trail + [name]))
        if state.get(name) == 2:
            return
        state[name] = 1
        for dep in sorted(GRAPH[name][0]):
            if dep in MODULES and dep != name:
                visit(dep, trail + [name])
        state[name] = 2

    for name in MODULES:
        visit(name, [])


def test_no_module_imports_a_package_it_is_inside():
    for name, (top, inner) in GRAPH.items():
        inside = {".".join(name.split(".")[:k]) for k in range(1, name.count(".") + 1)}
        if name in PACKAGES:
            inside.discard(name)
        assert not (top | inner) & inside, (name, (top | inner) & inside)


def test_imports_inside_functions_only_where_start_up_needs_them():
    for name, (_, inner) in GRAPH.items():
        if name not in LAZY_OK:
            assert not inner, (name, inner)
    stale = {name for name in LAZY_OK if not GRAPH[name][1]}
    assert not stale, f"allowed a lazy import it no longer has: {sorted(stale)}"


#: The utilities every room may use; they use nothing above them.
BASE = frozenset({"pfnav.errors", "pfnav.checks", "pfnav.units", "pfnav.files", "pfnav.net",
                  "pfnav.version"})
#: The library's layers, lowest first (DESIGN.md: data flows one way): each may use the
#: layers before it, and none of them anything outside the library.
LAYERS = ("pfnav.geometry", "pfnav.fields", "pfnav.scenarios", "pfnav.planners",
          "pfnav.robot", "pfnav.soccer")
LIBRARY = BASE | set(LAYERS)
#: The command line's modules: they may import anything, and only they import each other.
CLI = frozenset({"pfnav.cli", "pfnav.benchcli", "pfnav.soccercli", "pfnav.tunecli",
                 "pfnav.cliutil", "pfnav.clihelpers", "pfnav.options"})
#: What each room (a top-level module or package of pfnav) may import, besides itself.
#: A new room needs a line here; a room that reaches past its line is a layering bug.
ALLOWED: dict[str, frozenset[str]] = {
    "pfnav.errors": frozenset(),
    "pfnav.checks": frozenset({"pfnav.errors"}),
    "pfnav.units": frozenset(),
    "pfnav.files": frozenset(),
    "pfnav.net": frozenset(),
    "pfnav.version": frozenset(),
    "pfnav.progress": frozenset(),
    **{room: BASE | set(LAYERS[:k]) for k, room in enumerate(LAYERS)},
    "pfnav": LIBRARY,  # the public API; the rest it loads by name, on first use
    # viz draws what it is given: it plans nothing and drives nothing.
    "pfnav.viz": BASE | {"pfnav.geometry", "pfnav.fields", "pfnav.scenarios",
                         "pfnav.soccer"},
    # a world step beside soccer/physics: the match on the league simulator's protocol
    "pfnav.vss": LIBRARY,
    # the match and the Navigator as Gymnasium worlds, drawn by viz when asked to render
    "pfnav.envs": LIBRARY | {"pfnav.viz"},
    # thin: parse, call the library, answer (report: the JSON the CLI writes, NaN as null)
    "pfnav.server": LIBRARY | {"pfnav.report"},
    # numbers of the library's parts, the protocol client's latency among them
    "pfnav.bench": LIBRARY | {"pfnav.vss", "pfnav.progress"},
    # a setting is scored by the benchmarks' own runs
    "pfnav.tune": LIBRARY | {"pfnav.bench", "pfnav.progress"},
    "pfnav.paper": LIBRARY | {"pfnav.viz"},
    "pfnav.report": BASE,
}
#: The rooms no layer of the library may import: the five above it, the pictures, the
#: command line and its helpers.
HIGHER = frozenset({"pfnav.envs", "pfnav.server", "pfnav.vss", "pfnav.tune", "pfnav.bench",
                    "pfnav.viz", "pfnav.paper", "pfnav.report"}) | CLI
#: The robot's compiled kernels, kept in planners/compiled (not moved to a robot/compiled
#: package): the engine's loader, numba's compile notice and the on-disk cache (keyed on
#: the file's path) are that package's, and the kernels import nothing of pfnav, so the
#: planners do not depend on the robot by holding them. Only robot/ loads them.
ROBOT_KERNELS = frozenset({"pfnav.planners.compiled.window",
                           "pfnav.planners.compiled.lookahead"})


def _room(name: str) -> str:
    """The room a module lives in: its top-level module or package under pfnav."""
    return ".".join(name.split(".")[:2])


def _rooms_imported(room: str) -> set[str]:
    """The other rooms the modules of ``room`` import, at module level or inside functions."""
    used = {_room(d) for name, (top, inner) in GRAPH.items() if _room(name) == room
            for d in top | inner}
    return used - {room}


def _kernels_by_name(name: str) -> set[str]:
    """The compiled modules a module loads through the engine, by name:
    ``compiled("window")`` and ``twin(reference, "geometry:pose_gaps")``."""
    out = set()
    for node in ast.walk(ast.parse(MODULES[name].read_text(encoding="utf-8"))):
        if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)):
            continue
        args = [a.value for a in node.args
                if isinstance(a, ast.Constant) and isinstance(a.value, str)]
        if node.func.id == "compiled" and args:
            out.add(f"pfnav.planners.compiled.{args[0]}")
        elif node.func.id == "twin" and args:
            out.add(f"pfnav.planners.compiled.{args[-1].split(':')[0]}")
    return out


KERNELS = {name: _kernels_by_name(name) for name in MODULES}


def test_every_room_has_a_rule():
    rooms = {_room(name) for name in MODULES}
    assert rooms - set(ALLOWED) - CLI == set(), "a room without a line in ALLOWED"
    assert set(ALLOWED) | CLI <= rooms, "a rule for a room that is gone"


@pytest.mark.parametrize("room", sorted(ALLOWED))
def test_each_room_imports_only_what_its_rule_allows(room):
    assert _rooms_imported(room) <= ALLOWED[room], (room, _rooms_imported(room) -
                                                     ALLOWED[room])


@pytest.mark.parametrize("lower", sorted(LIBRARY))
def test_a_lower_layer_never_imports_a_higher_one(lower):
    assert not _rooms_imported(lower) & HIGHER, (lower, _rooms_imported(lower) & HIGHER)


def test_only_the_command_line_imports_the_command_line():
    for name, (top, inner) in GRAPH.items():
        if _room(name) not in CLI:
            assert not {_room(d) for d in top | inner} & CLI, name


def test_only_the_engine_reaches_into_the_compiled_package():
    # The rest of the planners go through engine.compiled()/twin(), on first use; the
    # speed benchmark times the compiled loop itself.
    for name, (top, inner) in GRAPH.items():
        if name.startswith("pfnav.planners.compiled") or name == "pfnav.bench.speed":
            continue
        assert not {d for d in top | inner if d.startswith("pfnav.planners.compiled")}, name


def test_every_kernel_loaded_by_name_exists():
    for name, kernels in KERNELS.items():
        assert kernels <= set(MODULES), (name, kernels - set(MODULES))


def test_the_robots_kernels_are_loaded_by_the_robot_alone():
    by_robot = set().union(*(k for name, k in KERNELS.items()
                             if _room(name) == "pfnav.robot"))
    assert by_robot == ROBOT_KERNELS, "the robot's kernels, listed above, have changed"
    for name, kernels in KERNELS.items():
        if _room(name) != "pfnav.robot":
            assert not kernels & ROBOT_KERNELS, (name, kernels & ROBOT_KERNELS)
        if name in ROBOT_KERNELS:
            # planners/compiled holds them without depending on the robot: they use the
            # planners' own modules (the window's slot names) and the utilities at most
            used = GRAPH[name][0] | GRAPH[name][1]
            assert {_room(m) for m in used} <= BASE | {"pfnav.planners"}, (name, used)


def test_the_architecture_page_says_where_the_robots_kernels_are():
    rows = {line.split()[0]: line for line in _tree_block().splitlines() if line.strip()}
    for kernel in ROBOT_KERNELS:
        assert "robot/" in rows[kernel.rsplit(".", 1)[1] + ".py"], kernel


#: The most lines any module of the package may hold (robot/ and soccer/ hold theirs to
#: fewer: tests/robot/test_sizes.py, tests/soccer/test_shape.py).
MAX_LINES = 500


def test_no_module_is_over_500_lines():
    sizes = {name: len(p.read_text(encoding="utf-8").splitlines())
             for name, p in MODULES.items()}
    assert max(sizes.values()) <= MAX_LINES, sorted(sizes.items(), key=lambda kv: -kv[1])[:3]


def test_importing_pfnav_loads_neither_numba_nor_matplotlib():
    code = ("import sys, pfnav\n"
            "pfnav.load_scenario('paper-1'); list(pfnav.METHODS)\n"
            "print(sorted(m for m in ('numba', 'matplotlib', 'scipy') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"


#: The page that holds the module tree and the rules (it was the README's "How it is
#: built"); its sections' anchors are stable: ``#modules``, ``#rules-imports``.
ARCHITECTURE = SRC.parent / "docs" / "architecture.md"


def _section(anchor: str) -> str:
    """The architecture page's section whose heading ends in ``{#anchor}``, to the next
    heading of its level or above."""
    text = ARCHITECTURE.read_text(encoding="utf-8")
    lines = text.splitlines()
    starts = [i for i, line in enumerate(lines)
              if line.startswith("#") and line.rstrip().endswith(f"{{#{anchor}}}")]
    assert len(starts) == 1, f"docs/architecture.md has no one heading {{#{anchor}}}"
    level = len(lines[starts[0]]) - len(lines[starts[0]].lstrip("#"))
    body = []
    for line in lines[starts[0] + 1:]:
        if line.startswith("#") and len(line) - len(line.lstrip("#")) <= level:
            break
        body.append(line)
    return "\n".join(body)


def _tree_block() -> str:
    """The architecture page's module tree (its ``#modules`` section's code block), as text."""
    return _section("modules").split("```", 2)[1]


def _tree_layout() -> set[str]:
    """The files the architecture page's tree lists, as paths under src/pfnav."""
    listed: set[str] = set()
    stack: list[str] = []
    for line in _tree_block().splitlines()[1:]:
        if not line.strip() or line.strip().startswith("#"):
            continue
        if not line.startswith("  "):
            continue  # the root line, src/pfnav/
        depth = (len(line) - len(line.lstrip(" "))) // 2 - 1
        name = line.split()[0]
        if depth > len(stack):
            continue  # a description's second line
        del stack[depth:]
        if name.endswith("/"):
            stack.append(name.rstrip("/"))
        elif name.endswith(".py"):
            listed.add("/".join(stack + [name]))
    return listed


def test_the_architecture_page_lists_every_module_and_nothing_else():
    actual = {str(p.relative_to(SRC / "pfnav")) for p in MODULES.values()}
    listed = _tree_layout()
    assert listed == actual, (sorted(actual - listed), sorted(listed - actual))


#: The words of the page's rules table that stand for a set of rooms.
WORDS = {"nothing": frozenset(), "the utilities": BASE, "the library": LIBRARY}


def _page_rules() -> dict[str, frozenset[str]]:
    """The architecture page's imports table: each room and what it may import."""
    rules: dict[str, frozenset[str]] = {}
    for line in _section("rules-imports").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 2 or not cells[0].startswith("`pfnav"):
            continue
        allowed: set[str] = set()
        for word in cells[1].split(", "):
            if word in WORDS:
                allowed |= WORDS[word]
            else:
                assert word.startswith("`") and word.endswith("`"), (cells[0], word)
                allowed.add(word.strip("`"))
        assert cells[0] not in rules, f"{cells[0]} has two rows"
        rules[cells[0].strip("`")] = frozenset(allowed)
    return rules


def test_the_architecture_page_states_the_rules_this_file_enforces():
    assert _page_rules() == ALLOWED


def test_the_page_rules_reader_finds_what_it_is_meant_to(monkeypatch, tmp_path):
    page = tmp_path / "architecture.md"
    page.write_text("# A\n\n## Imports {#rules-imports}\n\n| room | may | why |\n|---|---|---|\n"
                    "| `pfnav.x` | the utilities, `pfnav.geometry` | |\n| `pfnav.y` | nothing | |\n"
                    "\n## Next {#next}\n\n| `pfnav.z` | nothing | |\n", encoding="utf-8")
    monkeypatch.setattr(sys.modules[__name__], "ARCHITECTURE", page)
    assert _page_rules() == {"pfnav.x": BASE | {"pfnav.geometry"}, "pfnav.y": frozenset()}


def test_the_architecture_page_states_the_size_rules_the_tests_hold():
    import importlib.util

    spec = importlib.util.spec_from_file_location(
        "robot_sizes", Path(__file__).parent / "robot" / "test_sizes.py")
    sizes = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(sizes)
    page = " ".join(_section("rules").split())
    assert f"No module is over {MAX_LINES} lines." in page
    robot = " ".join(_section("rules-sizes").split()).split("`soccer/`")[0]
    assert f"a module at most {sizes.MODULE_LINES} lines and a function at most " \
        f"{sizes.FUNCTION_LINES}," in robot, robot
