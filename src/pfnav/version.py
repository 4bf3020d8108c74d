"""pfnav's version, said once: the installed package's metadata (``pyproject.toml``'s
``version``, as pip recorded it), or, in a source checkout that was never installed,
``pyproject.toml`` itself; ``pfnav.__version__``, ``pfnav --version`` and the benchmarks'
records all read it here."""

from __future__ import annotations

import re
from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as _installed
from pathlib import Path

#: Where a source checkout keeps the version: ``src/pfnav/`` → the repository's root.
PYPROJECT = Path(__file__).resolve().parents[2] / "pyproject.toml"
#: What the version is when neither the metadata nor ``pyproject.toml`` says.
UNKNOWN = "0+unknown"


def read(pyproject: Path = PYPROJECT) -> str:
    """The version: the metadata's, else ``pyproject``'s ``version = "..."`` line, else
    :data:`UNKNOWN`."""
    try:
        return _installed("pfnav")
    except PackageNotFoundError:
        pass
    try:
        text = pyproject.read_text(encoding="utf-8")
    except OSError:
        return UNKNOWN
    found = re.search(r'^version\s*=\s*"([^"]+)"', text, re.MULTILINE)
    return found.group(1) if found else UNKNOWN


__version__ = read()
