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
LAZY_OK = {"pfnav.cli", "pfnav.benchcli", "pfnav.cliutil", "pfnav.soccercli", "pfnav.tunecli",
           "pfnav.paper",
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


@pytest.mark.parametrize("lower,higher", [
    ("pfnav.fields", ("pfnav.planners", "pfnav.scenarios", "pfnav.viz", "pfnav.bench",
                      "pfnav.cli", "pfnav.report", "pfnav.paper")),
    ("pfnav.geometry", ("pfnav.fields", "pfnav.planners", "pfnav.scenarios", "pfnav.viz")),
    ("pfnav.scenarios", ("pfnav.planners", "pfnav.viz", "pfnav.bench", "pfnav.cli")),
    ("pfnav.planners", ("pfnav.viz", "pfnav.bench", "pfnav.cli", "pfnav.report",
                        "pfnav.paper", "pfnav.robot")),
    ("pfnav.robot", ("pfnav.viz", "pfnav.bench", "pfnav.cli", "pfnav.report",
                     "pfnav.paper", "pfnav.soccer")),
    ("pfnav.soccer", ("pfnav.viz", "pfnav.bench", "pfnav.cli", "pfnav.report",
                      "pfnav.paper")),
    # viz draws what it is given: it plans nothing.
    ("pfnav.viz", ("pfnav.planners", "pfnav.paper", "pfnav.bench", "pfnav.cli")),
])
def test_a_lower_layer_never_imports_a_higher_one(lower, higher):
    for name, (top, inner) in GRAPH.items():
        if name == lower or name.startswith(lower + "."):
            bad = {d for d in top | inner if d.startswith(higher)}
            assert not bad, (name, bad)


def test_only_the_engine_reaches_into_the_compiled_package():
    # The rest of the planners go through engine.compiled()/twin(), on first use; the
    # speed benchmark times the compiled loop itself.
    for name, (top, inner) in GRAPH.items():
        if name.startswith("pfnav.planners.compiled") or name == "pfnav.bench.speed":
            continue
        assert not {d for d in top | inner if d.startswith("pfnav.planners.compiled")}, name


def test_no_module_is_over_500_lines():
    sizes = {name: len(p.read_text(encoding="utf-8").splitlines())
             for name, p in MODULES.items()}
    assert max(sizes.values()) <= 500, sorted(sizes.items(), key=lambda kv: -kv[1])[:3]


def test_importing_pfnav_loads_neither_numba_nor_matplotlib():
    code = ("import sys, pfnav\n"
            "pfnav.load_scenario('paper-1'); list(pfnav.METHODS)\n"
            "print(sorted(m for m in ('numba', 'matplotlib', 'scipy') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"


def _readme_layout() -> set[str]:
    """The files the README's "How it is built" tree lists, as paths under src/pfnav."""
    readme = (SRC.parent / "README.md").read_text(encoding="utf-8")
    block = readme.split("## How it is built", 1)[1].split("```", 2)[1]
    listed, stack = set(), []
    for line in block.splitlines()[1:]:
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


def test_the_readme_layout_lists_every_module_and_nothing_else():
    actual = {str(p.relative_to(SRC / "pfnav")) for p in MODULES.values()}
    listed = _readme_layout()
    assert listed == actual, (sorted(actual - listed), sorted(listed - actual))
