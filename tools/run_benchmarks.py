"""Run one benchmark and keep what it printed: ``pfnav bench BENCH [ARGS] --json``, its JSON
wrapped with what the run was (pfnav's version, the date, the command line, the machine's
cores and load at the start and at the end, the wall time), written whole to
``docs/benchmarks/data/BENCH.json``, from which ``tools/render_benchmarks.py`` renders the
benchmark's page::

    python tools/run_benchmarks.py quality --n 1000 --seed 0 --jobs 2
    python tools/run_benchmarks.py --data /tmp/runs speed --n 200

Everything after BENCH goes to ``pfnav bench BENCH`` as it is (``--json`` is added). The
benchmark runs in a child process (this Python, ``pfnav.cli``), so the record is of the
command a user types; a benchmark that fails writes nothing and gives its exit code.
"""

from __future__ import annotations

import datetime
import json
import os
import platform
import shlex
import subprocess
import sys
import time
from pathlib import Path

from toolargs import Parser, write_json

#: The repository's root (``tools/`` is beside ``src/``).
ROOT = Path(__file__).resolve().parents[1]
#: Where the records go, one file a benchmark, named by it.
DATA = ROOT / "docs" / "benchmarks" / "data"
#: How the record's format is named; a renderer refuses another.
FORMAT = "pfnav-bench-record/1"


def benches() -> list[str]:
    """The ``pfnav bench`` commands, by their names, as the CLI registers them."""
    from pfnav.benchcli import bench_app

    return [c.name for c in bench_app.registered_commands if c.name]


def load() -> list[float] | None:
    """The machine's load average over 1, 5 and 15 minutes (None where there is none)."""
    try:
        return [round(v, 2) for v in os.getloadavg()]
    except OSError:
        return None


def cpu() -> str:
    """The processor's model name, from /proc/cpuinfo where there is one."""
    try:
        for line in Path("/proc/cpuinfo").read_text(encoding="utf-8").splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def record(bench: str, args: list[str], run=subprocess.run) -> tuple[dict | None, int, str]:
    """``pfnav bench BENCH ARGS --json`` run once: (the record, 0, "") or (None, its exit
    code, its standard error) where it failed or printed no JSON object."""
    import pfnav

    argv = ["bench", bench, *args, "--json"]
    start, t0 = load(), time.perf_counter()
    date = datetime.datetime.now(datetime.timezone.utc).replace(microsecond=0)
    done = run([sys.executable, "-c", "from pfnav.cli import main; main()", *argv],
               capture_output=True, text=True)
    wall, end = time.perf_counter() - t0, load()
    if done.returncode != 0:
        return None, done.returncode, done.stderr
    try:
        data = json.loads(done.stdout)
    except json.JSONDecodeError as exc:
        return None, 3, f"the bench printed no JSON ({exc})\n"
    if not isinstance(data, dict):
        return None, 3, "the bench printed JSON that is not an object\n"
    return {
        "format": FORMAT,
        "bench": bench,
        "version": pfnav.__version__,
        "date": date.isoformat().replace("+00:00", "Z"),
        "command": shlex.join(["pfnav", *argv[:-1]]),
        "machine": {"cores": os.cpu_count(), "cpu": cpu(),
                    "python": platform.python_version(),
                    "load_start": start, "load_end": end},
        "wall_s": round(wall, 2),
        "data": data,
    }, 0, ""


def main(argv: list[str] | None = None) -> int:
    """The command: parse, run the benchmark, write its record."""
    names = benches()
    parser = Parser(prog="run_benchmarks.py", description=__doc__.split("\n\n")[0])
    parser.add_argument("--data", type=Path, default=DATA,
                        help="the folder of the records (default docs/benchmarks/data)")
    parser.add_argument("bench", help=f"one of {', '.join(names)}")
    parser.add_argument("args", nargs="...", help="pfnav bench BENCH's own options")
    opts = parser.parse_args(argv)
    if opts.bench not in names:
        parser.error(f"bench: unknown benchmark {opts.bench!r}; allowed: {', '.join(names)}")
    if not opts.data.is_dir():
        parser.error(f"--data: {str(opts.data)!r} is not a folder")
    rec, code, err = record(opts.bench, list(opts.args))
    if rec is None:
        sys.stderr.write(err)
        return code
    write_json(str(opts.data / f"{opts.bench}.json"), rec)
    return 0


if __name__ == "__main__":
    sys.exit(main())
