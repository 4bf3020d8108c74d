"""Reading scenarios: built-in names, YAML / TOML / JSON files, and mappings."""

from __future__ import annotations

import copy
import json
import math
import os
import sys
import warnings
from collections.abc import Mapping
from pathlib import Path

from pfnav.errors import PfnavWarning, ScenarioError
from pfnav.scenarios import limits
from pfnav.scenarios.builtin import BUILTINS
from pfnav.scenarios.model import Scenario
from pfnav.scenarios.schema import validate

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

SUFFIXES = {".yaml": "YAML", ".yml": "YAML", ".toml": "TOML", ".json": "JSON"}


def read_file(path: Path) -> object:
    """The file's contents as plain data, or a one-line ScenarioError."""
    source = str(path)
    kind = SUFFIXES.get(path.suffix.lower())
    if kind is None:
        raise ScenarioError(
            f"unknown file type '{path.suffix}'; allowed: {', '.join(SUFFIXES)}", source=source)
    try:
        limits.check_file_size(path.stat().st_size, source)
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise ScenarioError(f"not UTF-8 text (byte {exc.start}: {exc.reason}); save the "
                            "file as UTF-8", source=source) from None
    except OSError as exc:
        raise ScenarioError(f"cannot read: {exc.strerror or exc}", source=source) from None
    data = _parse(kind, text, source)
    limits.check_structure(data, source)
    return data


def _parse(kind: str, text: str, source: str) -> object:
    """The text as plain data; each format's own errors named as that format's."""
    try:
        if kind == "JSON":
            try:
                return json.loads(text)
            except json.JSONDecodeError as exc:
                raise ScenarioError(f"malformed JSON at line {exc.lineno}: {exc.msg}",
                                    source=source) from None
            except ValueError as exc:  # a number past Python's digit limit, say
                raise ScenarioError(f"malformed JSON: {exc}", source=source) from None
        if kind == "TOML":
            try:
                return tomllib.loads(text)
            except (tomllib.TOMLDecodeError, ValueError) as exc:
                raise ScenarioError(f"malformed TOML: {exc}", source=source) from None
        import yaml

        # libyaml's loader where PyYAML has it (ten times faster), the same documents.
        loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
        try:
            return yaml.load(text, Loader=loader)  # noqa: S506 - a safe loader
        except yaml.YAMLError as exc:
            mark = getattr(exc, "problem_mark", None)
            where = f" at line {mark.line + 1}" if mark is not None else ""
            problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
            raise ScenarioError(f"malformed {kind}{where}: {problem}", source=source) from None
        except ValueError as exc:  # an integer past Python's digit limit
            raise ScenarioError(f"malformed YAML: {exc}", source=source) from None
    except RecursionError:
        raise ScenarioError(f"nested too deeply to read (at most {limits.MAX_DEPTH} levels)",
                            source=source) from None


def read_text(text: str, source: str, kind: str = "YAML") -> object:
    """A file's text (YAML, which JSON is too, or TOML) as plain data, as a file is read;
    a ScenarioError naming ``source`` where it is malformed."""
    return _parse(kind, text, source)


def _angles(raw) -> list[float]:
    """The angles a scenario mapping gives in degrees: the start's heading, the obstacles'."""
    if not isinstance(raw, dict):
        return []
    out = []
    start = raw.get("start")
    if isinstance(start, list) and len(start) == 3:
        out.append(start[2])
    for o in raw.get("obstacles") or []:
        if isinstance(o, dict) and "angle_deg" in o:
            out.append(o["angle_deg"])
    return [float(a) for a in out if isinstance(a, (int, float)) and not isinstance(a, bool)
            and math.isfinite(a)]


def warn_radians(raw, source: str) -> None:
    """Warn when a file's angles look like radians: every one within ±2π, and one of them
    not a multiple of 15° (degrees as people write them: 0, 45, 90, 100 ...)."""
    angles = _angles(raw)
    odd = [a for a in angles if a % 15.0 != 0.0]
    if odd and all(abs(a) <= 2.0 * math.pi for a in angles):
        warnings.warn(f"{source}: every angle is within ±2π and {odd[0]:g} is not a "
                      "multiple of 15: angles are in degrees (start: [x, y, theta_deg], "
                      "angle_deg); were they meant in radians?", PfnavWarning, stacklevel=3)


#: Each built-in validated once: its name -> (a deep copy of the mapping it was validated
#: from, the Scenario). A Scenario is frozen all the way down (its parts are frozen
#: dataclasses and tuples), so the one returned each time cannot be changed through it;
#: the copy catches a change to ``BUILTINS`` itself, which is validated anew, as before.
_BUILTIN_CACHE: dict[str, tuple[dict, Scenario]] = {}


def builtin_scenario(name: str) -> Scenario:
    """The built-in ``name`` as a Scenario, validated on first use and then shared (about
    2 µs against the 400 µs of a validation; ``pfnav bench speed`` measures the two)."""
    raw = BUILTINS[name]
    cached = _BUILTIN_CACHE.get(name)
    if cached is not None and cached[0] == raw:
        return cached[1]
    scenario = validate(dict(raw), source=name)
    _BUILTIN_CACHE[name] = (copy.deepcopy(raw), scenario)
    return scenario


def load_scenario(x: Scenario | Mapping | str | os.PathLike) -> Scenario:
    """A Scenario from a built-in name, a file path, or a mapping of the file's keys."""
    if isinstance(x, Scenario):
        return x
    if isinstance(x, Mapping):
        limits.check_structure(dict(x), "<mapping>")  # a mapping may nest or loop too
        return validate(dict(x), source="<mapping>")
    if not isinstance(x, (str, os.PathLike)):
        raise ScenarioError(
            f"expected a built-in name, a path or a mapping, got {type(x).__name__}")
    text = os.fspath(x)
    if text in BUILTINS:
        return builtin_scenario(text)
    path = Path(text)
    if not path.is_file():
        what = "no such file" if not path.exists() else "not a file"
        raise ScenarioError(
            f"{what}, and not a built-in scenario (built-ins: {', '.join(BUILTINS)})",
            source=text)
    raw = read_file(path)
    warn_radians(raw, text)
    return validate(raw, source=text, name=path.stem)


def _entries(data, source: str) -> list:
    """The scenario mappings of one file: a list of them, a mapping with a ``scenarios``
    list (TOML's ``[[scenarios]]``), or one scenario."""
    if isinstance(data, list):
        return data
    if isinstance(data, dict) and "scenarios" in data:
        entries = data["scenarios"]
        if not isinstance(entries, list):
            raise ScenarioError(
                f"expected a list of scenario mappings, got {type(entries).__name__}",
                source=source, key="scenarios")
        return entries
    return [data]


def load_scenarios(path: str | os.PathLike, errors: list | None = None) -> list[Scenario]:
    """Every scenario in a folder (each .yaml, .yml, .toml and .json file in it, sorted by
    name) or in one file holding many (YAML / JSON: a top-level list of scenario mappings,
    or a mapping with a ``scenarios:`` list; TOML: ``[[scenarios]]`` tables). A file with
    one scenario counts as one. A nameless scenario is named after its file, with its
    position in the file where the file holds more than one.

    A bad file or entry raises its ScenarioError; with ``errors`` (a list), it is
    appended there instead and the rest are loaded.
    """
    root = Path(path)
    if root.is_dir():
        files = sorted(p for p in root.iterdir()
                       if p.is_file() and p.suffix.lower() in SUFFIXES)
        if not files:
            raise ScenarioError(
                f"no scenario files in the folder (looked for {', '.join(SUFFIXES)})",
                source=str(root))
    elif root.is_file():
        files = [root]
    else:
        raise ScenarioError("no such file or folder", source=str(root))
    out: list[Scenario] = []
    for file in files:
        source = str(file)
        try:
            entries = _entries(read_file(file), source)
        except ScenarioError as exc:
            if errors is None:
                raise
            errors.append(exc)
            continue
        for k, raw in enumerate(entries):
            where = f"{source}[{k}]" if len(entries) > 1 else source
            name = f"{file.stem}-{k}" if len(entries) > 1 else file.stem
            try:
                warn_radians(raw, where)
                out.append(validate(raw, source=where, name=name))
            except ScenarioError as exc:
                if errors is None:
                    raise
                errors.append(exc)
    return out
