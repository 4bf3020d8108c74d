"""Code written once: each shared helper defined in its home and nowhere else, so that a
copy added later fails here (issue 28, item 5)."""

import ast
import importlib.metadata
import math
import re
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).parents[1]
SRC = ROOT / "src" / "pfnav"
FILES = sorted(SRC.rglob("*.py")) + sorted((ROOT / "tests").rglob("*.py"))
TREES = {p: ast.parse(p.read_text(encoding="utf-8")) for p in FILES}
#: A helper's name (any leading underscores dropped) and the one file that defines it.
HOMES = {
    "wrap": "src/pfnav/units.py", "wrap_array": "src/pfnav/units.py",
    "finite": "src/pfnav/report.py", "json_safe": None,
    "flat": "src/pfnav/geometry.py", "free_port": "src/pfnav/net.py",
    "barrier_slope": "src/pfnav/fields/repulsive.py",
    "barrier_excess": "src/pfnav/fields/repulsive.py", "slope": None,
}


def _where(p: Path) -> str:
    return str(p.relative_to(ROOT))


def _functions():
    for p, tree in TREES.items():
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                yield _where(p), node.name.lstrip("_"), node


def test_each_shared_helper_is_defined_in_its_home_only():
    found: dict[str, list[str]] = {name: [] for name in HOMES}
    for where, name, _ in _functions():
        if name in found:
            found[name].append(where)
    assert found == {name: [home] if home else [] for name, home in HOMES.items()}


def _is_angle_wrap(node: ast.AST) -> bool:
    """``atan2(sin(e), cos(e))`` with the same ``e``, or ``angle(exp(1j * e))``, or
    ``(e + pi) % (2 * pi)``: an angle wrap written out."""
    if not isinstance(node, ast.Call) or not node.args:
        return False
    name = getattr(node.func, "attr", getattr(node.func, "id", ""))
    args = node.args
    if name in ("atan2", "arctan2") and len(args) == 2 and all(
            isinstance(a, ast.Call) for a in args):
        sin, cos = args
        return (getattr(sin.func, "attr", getattr(sin.func, "id", "")) == "sin"
                and getattr(cos.func, "attr", getattr(cos.func, "id", "")) == "cos"
                and ast.dump(ast.Module(sin.args, [])) == ast.dump(ast.Module(cos.args, [])))
    if name == "angle" and isinstance(args[0], ast.Call):
        return getattr(args[0].func, "attr", "") == "exp"
    return False


def _is_modulo_wrap(node: ast.AST) -> bool:
    return (isinstance(node, ast.BinOp) and isinstance(node.op, ast.Mod)
            and re.search(r"pi|tau", ast.unparse(node.right), re.I) is not None)


def test_no_angle_wrap_is_written_out_outside_units():
    written = [f"{_where(p)}:{node.lineno}" for p, tree in TREES.items()
               if p.is_relative_to(SRC) and p != SRC / "units.py"
               for node in ast.walk(tree) if _is_angle_wrap(node) or _is_modulo_wrap(node)]
    assert written == []


def test_the_checker_finds_the_wraps_it_is_meant_to():
    # The walk above would pass on anything if it matched nothing.
    hits = [ast.parse(code).body[0].value for code in (
        "math.atan2(math.sin(a - b), math.cos(a - b))", "np.angle(np.exp(1j * a))",
        "(a + math.pi) % (2 * math.pi) - math.pi")]
    assert _is_angle_wrap(hits[0]) and _is_angle_wrap(hits[1])
    assert _is_modulo_wrap(hits[2].left)
    assert not _is_angle_wrap(ast.parse("math.atan2(math.sin(a), math.cos(b))").body[0].value)


def test_the_wraps_give_the_bits_the_copies_gave():
    from pfnav.units import to_degrees, wrap, wrap_array

    rng = np.random.default_rng(28)
    angles = [*rng.uniform(-50.0, 50.0, 2000), math.pi, -math.pi, 3.0 * math.pi, 0.0, -0.0,
              1e-300, 2.5 * math.pi]
    for a in angles:
        assert wrap(a) == math.atan2(math.sin(a), math.cos(a))
        assert math.copysign(1.0, wrap(a)) == math.copysign(1.0, math.atan2(math.sin(a),
                                                                             math.cos(a)))
    a = np.array(angles)
    assert np.array_equal(wrap_array(a), np.angle(np.exp(1j * a)))
    assert to_degrees(-math.pi) == 180.0 and to_degrees(0.5 * math.pi) == 90.0


def _tuple_assigns():
    for p, tree in TREES.items():
        for node in ast.walk(tree):
            if isinstance(node, ast.Assign) and isinstance(node.value, ast.Tuple):
                names = [e.value for e in node.value.elts if isinstance(e, ast.Constant)]
                yield _where(p), names


def test_the_window_slot_names_are_said_once():
    from pfnav.planners import window_slots

    homes = [where for where, names in _tuple_assigns() if "room_cap" in names]
    assert homes == ["src/pfnav/planners/window_slots.py"]
    for k, name in enumerate(window_slots.PARAMS):
        assert getattr(window_slots, name.upper()) == k


def test_the_window_reads_its_params_by_slot_name_not_by_number():
    for path in ("robot/safety.py", "planners/window_core.py", "planners/compiled/window.py"):
        text = (SRC / path).read_text(encoding="utf-8")
        assert not re.search(r"params\[\d+\]", text), path
        # Nor all sixteen unpacked by position (``horizon, steps, ... = params``).
        unpacked = [node.lineno for node in ast.walk(ast.parse(text))
                    if isinstance(node, ast.Assign) and isinstance(node.targets[0], ast.Tuple)
                    and ast.unparse(node.value) == "params"]
        assert unpacked == [], (path, unpacked)


def test_the_window_packs_its_params_in_the_slots_order():
    from pfnav.planners import window_slots as slot
    from pfnav.robot.drive import DiffDrive
    from pfnav.robot.safety import ROOM_CAP, Window

    robot = DiffDrive()
    window = Window(robot, (1.5, 1.3), horizon=0.5, steps=20, walls=0.3)
    p = window.params
    assert len(p) == len(slot.PARAMS)
    assert (p[slot.HORIZON], p[slot.STEPS], p[slot.WALLS], p[slot.ROOM_CAP]) == (
        0.5, 20.0, 0.3, ROOM_CAP)
    assert (p[slot.ACCEL], p[slot.TRACK], p[slot.TOP], p[slot.HALF]) == (
        robot.max_accel, robot.track, robot.max_speed, robot.half)
    assert (p[slot.LENGTH], p[slot.WIDTH], p[slot.X_HI], p[slot.Y_HI]) == (
        1.5, 1.3, 1.5 - robot.half, 1.3 - robot.half)


def test_the_version_is_the_package_metadata_and_said_nowhere_else():
    import pfnav
    from pfnav import version

    assert pfnav.__version__ == importlib.metadata.version("pfnav") == version.__version__
    literal = []
    for p, tree in TREES.items():
        for node in ast.walk(tree):
            if isinstance(node, ast.Assign) and any(
                    getattr(t, "id", "") == "__version__" for t in node.targets):
                if isinstance(node.value, ast.Constant):
                    literal.append(_where(p))
    assert literal == []


def test_a_checkout_without_metadata_reads_pyproject(monkeypatch, tmp_path):
    from pfnav import version

    def missing(name):
        raise importlib.metadata.PackageNotFoundError(name)

    monkeypatch.setattr(version, "_installed", missing)
    pyproject = ROOT / "pyproject.toml"
    said = re.search(r'^version = "(.+)"', pyproject.read_text(encoding="utf-8"), re.M)
    assert said and version.read(pyproject) == said.group(1)
    assert version.read(tmp_path / "none.toml") == version.UNKNOWN


@pytest.mark.parametrize("kind", ["SOCK_DGRAM", "SOCK_STREAM"])
def test_the_free_port_can_be_bound(kind):
    import socket

    from pfnav.net import free_port

    s = socket.socket(socket.AF_INET, getattr(socket, kind))
    try:
        s.bind(("127.0.0.1", free_port(getattr(socket, kind))))
    finally:
        s.close()


def test_finite_is_nan_to_null_all_the_way_down():
    from pfnav.report import finite

    assert finite({"a": [math.nan, (1.0, math.inf)], "b": -math.inf, "c": np.float64("nan"),
                   "d": 2, "e": "x"}) == {"a": [None, [1.0, None]], "b": None, "c": None,
                                          "d": 2, "e": "x"}


def _one_over(node: ast.AST) -> bool:
    return (isinstance(node, ast.BinOp) and isinstance(node.op, ast.Div)
            and isinstance(node.left, ast.Constant) and node.left.value == 1)


def _is_barrier_excess(node: ast.AST) -> bool:
    """Eq. (3)'s ``1/d − 1/d0`` written out: ``1.0 / d - 1.0 / d0`` or ``1.0 / d - inv_d0``."""
    return (isinstance(node, ast.BinOp) and isinstance(node.op, ast.Sub)
            and _one_over(node.left)
            and (_one_over(node.right) or "inv" in ast.unparse(node.right)))


#: Where eq. (3)'s excess is written, and how often. repulsive.py is its home (the scalar
#: ``barrier_slope``, compiled from the same source, and the vectorised ``barrier_excess``).
#: The rest is the Navigator's look-ahead (one source now, the ditch's barrier in it): there
#: the push is folded with ∇r = v/r into one division by d²·r (and Ge & Cui's excess beside
#: it), which ``barrier_slope(d) / r`` would round differently: merging those changes bits.
#: (The descent kernel's centre case calls ``barrier_slope`` now: the same bits, no slower.)
BARRIER_SITES = {
    "src/pfnav/fields/repulsive.py": 2,
    "src/pfnav/planners/compiled/lookahead.py": 3,
}


def test_eq3s_barrier_is_written_in_its_home_and_the_listed_twins_only():
    sites: dict[str, int] = {}
    for p, tree in TREES.items():
        if p.is_relative_to(SRC):
            for node in ast.walk(tree):
                if _is_barrier_excess(node):
                    sites[_where(p)] = sites.get(_where(p), 0) + 1
    assert sites == BARRIER_SITES


def test_the_barrier_checker_finds_the_forms_it_is_meant_to():
    def first(code):
        return ast.parse(code).body[0].value

    assert _is_barrier_excess(first("1.0 / d - 1.0 / d0"))
    assert _is_barrier_excess(first("1 / d - inv_d0"))
    assert _is_barrier_excess(first("1.0 / d - 1.0 / self.d0"))
    assert not _is_barrier_excess(first("1.0 / d - d0"))
    assert not _is_barrier_excess(first("2.0 / d - 1.0 / d0"))


def test_the_kernels_centre_case_gives_the_bits_its_own_copy_gave():
    # repulse's centre distance wrote −η (1/d − inv_d0)/(d·d) with 1/d0 taken once per
    # term, and (0, 0) past d0; it calls barrier_slope now. The same bits, but for the
    # sign of a zero force within 1e-12 of d0 (a sum's ±0, which moves no robot).
    from pfnav.fields.repulsive import MIN_DISTANCE
    from pfnav.planners.compiled.fields import repulse

    rng = np.random.default_rng(5)
    near = 0
    for eta, d0 in ((2.82, 0.14), (1.0, 0.05)):
        inv_d0 = 1.0 / d0
        for qx, qy in [*rng.uniform(0.5, 0.9, (3000, 2)), (0.7, 0.6), (0.7 + 1e-7, 0.6)]:
            qx, qy = float(qx), float(qy)
            vx, vy = qx - 0.7, qy - 0.6
            r = math.sqrt(vx * vx + vy * vy)
            d = max(r, MIN_DISTANCE)
            old = (0.0, 0.0)
            if r * r <= d0 * d0 * (1.0 + 1e-12) and d <= d0:
                gx, gy = (vx / r, vy / r) if r > 0.0 else (0.0, 0.0)
                slope = -eta * (1.0 / d - inv_d0) / (d * d)
                old = (slope * gx, slope * gy)
            new = repulse(qx, qy, 0.7, 0.6, 0, 0.0, 1.0, 0.0, 0.0, eta, d0, False, 0.0)
            assert new == old, (qx, qy)
            near += old != (0.0, 0.0)
    assert near > 1000


def test_the_one_barrier_gives_the_bits_each_copy_gave():
    from pfnav.fields.repulsive import MIN_DISTANCE, barrier_excess, barrier_slope
    from pfnav.planners.compiled.fields import barrier_slope as compiled_slope

    rng = np.random.default_rng(3)
    ds = [*rng.uniform(-0.05, 0.3, 3000), 0.0, -0.0, MIN_DISTANCE, 0.14, 0.14 + 1e-17, 1e-9]
    for eta, d0 in ((2.82, 0.14), (1.0, 0.05), (0.3, 0.2)):
        for d in ds:
            floor = max(d, MIN_DISTANCE)
            # The copies as they were: the kernels' and the baseline's slope ...
            old = -eta * (1.0 / floor - 1.0 / d0) / (floor * floor) if floor <= d0 else 0.0
            new = barrier_slope(d, eta, d0)
            assert new == old and math.copysign(1.0, new) == math.copysign(1.0, old)
            assert compiled_slope(d, eta, d0) == new
            # ... and the walls' push, the slope's negation, where it is felt.
            if floor <= d0:
                assert -new == eta * (1.0 / floor - 1.0 / d0) / (floor * floor)
        d = np.array(ds)
        floored = np.maximum(d, MIN_DISTANCE)
        got_d, excess = barrier_excess(d, d0)
        assert np.array_equal(got_d, floored)
        assert np.array_equal(excess, np.where(floored <= d0, 1.0 / floored - 1.0 / d0, 0.0))


#: The two camera models, kept apart (issue 28 item 5, not merged): simulate's draws a
#: frame's noise when it is shown (a delayed frame is jittered anew each tick, its draws
#: ordered robot, ball, obstacles) and tells the true velocities; the soccer camera's draws
#: it once when captured (six robots, then the ball) and differences what it shows. One
#: rule for both changes every seeded run with noise and delay; one class with a switch for
#: each of the three would be the two models behind one name.
GAUSSIAN_DRAWS = {"src/pfnav/robot/simulate.py": 1, "src/pfnav/soccer/camera.py": 1}


def test_camera_noise_is_drawn_in_the_two_camera_models_only():
    draws: dict[str, int] = {}
    for p, tree in TREES.items():
        if p.is_relative_to(SRC):
            for node in ast.walk(tree):
                if isinstance(node, ast.Call) and getattr(node.func, "attr", "") in (
                        "normal", "standard_normal"):
                    draws[_where(p)] = draws.get(_where(p), 0) + 1
    assert draws == GAUSSIAN_DRAWS, "a new Gaussian draw: a third camera model?"


#: Functions that exist once, each in its one home (no twin in another idiom): run as
#: Python there, and compiled from that very source by the module named (whose function
#: of that name has it as ``py_func``).
ONE_SOURCE = {
    "rollout": ("src/pfnav/planners/window_core.py", "window"),
    "safe_wheels": ("src/pfnav/planners/window_core.py", "window"),
    "fold": ("src/pfnav/planners/window_core.py", None),
    "step": ("src/pfnav/planners/step.py", "step"),
    "grid_gradient": ("src/pfnav/planners/navfn.py", None),
}


def test_each_one_source_kernel_is_defined_once_and_compiled_from_it():
    homes: dict[str, list[str]] = {}
    for p, tree in TREES.items():
        if p.is_relative_to(SRC):
            for node in tree.body:  # module-level functions (methods may share a name)
                if isinstance(node, ast.FunctionDef) and node.name.lstrip("_") in ONE_SOURCE:
                    homes.setdefault(node.name.lstrip("_"), []).append(_where(p))
    assert homes == {name: [home] for name, (home, _) in ONE_SOURCE.items()}
    import importlib

    from pfnav.planners.engine import compiled

    for name, (home, kernel) in ONE_SOURCE.items():
        if kernel is not None:
            module = importlib.import_module(home[4:-3].replace("/", "."))
            assert getattr(compiled(kernel), name).py_func is getattr(module, name)
    assert compiled("gridfield").gradient.py_func is compiled("gridfield").grid_gradient
