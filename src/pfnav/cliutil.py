"""What every command shares: one-line errors, exit codes, writable outputs, wide tables."""

from __future__ import annotations

import json
import os
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path

import typer

from pfnav import report
from pfnav.errors import PfnavError

EXIT_REACHED, EXIT_NOT_REACHED, EXIT_BAD_INPUT, EXIT_INTERNAL = 0, 1, 2, 3


def fail(message: str) -> typer.Exit:
    """Print ``pfnav: error: MESSAGE`` on standard error; the Exit for bad input."""
    typer.echo(f"pfnav: error: {message}", err=True)
    return typer.Exit(EXIT_BAD_INPUT)


@contextmanager
def user_errors():
    """Bad input becomes one line and exit code 2."""
    try:
        yield
    except PfnavError as exc:
        raise fail(str(exc)) from None


@contextmanager
def writing(path: Path, option: str):
    """A file or folder that cannot be written (no permission, a read-only or virtual file
    system, a full disk) is bad input: one line, exit code 2."""
    try:
        yield
    except OSError as exc:
        where = Path(exc.filename) if exc.filename else path
        if where.parent == path.parent and where.name.startswith(f".{path.name}."):
            where = path  # files.atomic_path's temporary file: the name the user gave
        raise fail(f"{where}: {option}: cannot write: {exc.strerror or exc}") from None


#: The width of standard output where no terminal says one: whole tables.
WHOLE_WIDTH = 200


def wide_console():
    """A rich Console for standard output, as wide as the terminal the output is read on.

    ``COLUMNS`` where it is set; else the terminal's width (standard output's, or standard
    error's when standard output is a pipe, as in ``pfnav ... | tee out.txt``); else, with
    no terminal at all (a file, CI), whole tables, up to WHOLE_WIDTH columns, rather than
    tables squeezed into 80 columns.
    """
    from rich.console import Console

    columns = os.environ.get("COLUMNS", "").strip()
    if columns.isdigit() and int(columns) > 0:
        return Console(width=int(columns))
    out = Console()
    if out.is_terminal:
        return out
    if sys.stderr is sys.__stderr__ and sys.stderr is not None and sys.stderr.isatty():
        try:
            return Console(width=os.get_terminal_size(sys.stderr.fileno()).columns)
        except (OSError, ValueError):
            pass
    return Console(width=WHOLE_WIDTH)


def check_writable(path: Path, suffixes: tuple[str, ...], option: str) -> None:
    """Refuse an output before any work is done, so a mistake loses nothing."""
    if path.suffix.lower() not in suffixes:
        raise fail(f"{path}: {option}: unknown file type '{path.suffix}'; allowed: "
                   f"{', '.join(suffixes)}")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise fail(f"{path}: {option}: folder '{parent}' does not exist")
    if path.is_dir():
        raise fail(f"{path}: {option}: is a folder")


def check_output(path: Path, suffixes: tuple[str, ...], option: str) -> None:
    """``check_writable``, and a file really made and removed in the folder, so that a
    folder that cannot be written (``/proc``, read-only, no permission; ``os.access`` says
    yes to root everywhere) is refused before the study runs, not after."""
    check_writable(path, suffixes, option)
    parent = path.parent if str(path.parent) else Path(".")
    try:
        fd, probe = tempfile.mkstemp(dir=parent, prefix=f".{path.name}.", suffix=".probe")
    except OSError as exc:
        raise fail(f"{path}: {option}: cannot write in '{parent}': "
                   f"{exc.strerror or exc}") from None
    os.close(fd)
    os.unlink(probe)


def overrides_from(sets: list[str]) -> dict:
    """``--set KEY=VALUE`` options as plan's keyword overrides (values read as YAML)."""
    import yaml

    out = {}
    for item in sets:
        key, sep, text = item.partition("=")
        if not sep or not key.strip():
            raise fail(f"--set: expected KEY=VALUE (got '{item}')")
        try:
            out[key.strip()] = yaml.safe_load(text)
        except yaml.YAMLError:
            raise fail(f"--set: {key.strip()}: cannot read the value '{text}'") from None
    return out


def bound_socket(host: str, port: int):
    """A TCP socket bound to ``host:port`` (resolved here), with the name and the address
    family: a bad host or a port in use is bad input, one line and exit code 2. Bound
    before the server starts (uvicorn logs and exits on its own) and handed to it, so no
    other program can take the port in between."""
    import ipaddress
    import socket

    shown = host[:80] + ("…" if len(host) > 80 else "")
    name = host.strip("[]")
    if name.replace(".", "").isdigit():  # dotted digits: an IPv4 address or nothing
        try:
            ipaddress.IPv4Address(name)
        except ValueError:
            raise fail(f"--host: '{shown}' is not an IPv4 address") from None
    try:
        family, kind, proto, _, address = socket.getaddrinfo(
            name, port, type=socket.SOCK_STREAM, flags=socket.AI_PASSIVE)[0]
    except (socket.gaierror, UnicodeError, ValueError) as exc:
        why = getattr(exc, "strerror", None) or exc
        raise fail(f"--host: cannot resolve '{shown}' ({why})") from None
    sock = socket.socket(family, kind, proto)
    try:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind(address)
    except OSError as exc:
        sock.close()
        raise fail(f"--port: cannot listen on {shown}:{port} ({exc.strerror or exc})") \
            from None
    return sock, name, family


def emit_json(data) -> None:
    """What every ``--json`` prints: DATA as one JSON object and a newline on standard
    output, NaN and infinity as null (``report.finite``: JSON has no words for them)."""
    sys.stdout.write(json.dumps(report.finite(data), allow_nan=False) + "\n")
