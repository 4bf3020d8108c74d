"""What the tools' tests share: where the tools are, importing one, running one as a user
would (the checkout's source first on the path), and the numbers in a JSON result."""

import importlib
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).parents[2]
TOOLS = ROOT / "tools"


def load(name: str):
    """The tool ``tools/<name>.py`` as a module (tools/ is no package)."""
    if str(TOOLS) not in sys.path:
        sys.path.insert(0, str(TOOLS))
    return importlib.import_module(name)


def run(script: str, *args: str, timeout: float = 120) -> subprocess.CompletedProcess:
    """``python tools/<script> ARGS`` from the checkout, its output captured."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(ROOT / "src"), os.environ.get("PYTHONPATH", "")]))
    return subprocess.run([sys.executable, f"tools/{script}", *args], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=timeout)


def numbers(x):
    """Every number in a JSON value, depth first (bools are not numbers)."""
    if isinstance(x, dict):
        for v in x.values():
            yield from numbers(v)
    elif isinstance(x, list):
        for v in x:
            yield from numbers(v)
    elif isinstance(x, (int, float)) and not isinstance(x, bool):
        yield x
