"""What the ``pfnav`` command's ``main()`` does around every command (``guarded``: each
error its exit code and one line, the line of a missing extra, the hint of an internal
error, the kernel's compile notice), the help's layout (``tidy_help``), and the layout of
``pfnav scenarios``, ``methods`` and ``show``: kept out of ``cli.py``, which holds the
commands."""

from __future__ import annotations

import inspect
import logging
import os
import shlex
import textwrap
import warnings
from collections.abc import Callable
from typing import NoReturn

import typer
from typer.core import TyperCommand, TyperGroup

from pfnav.cliutil import EXIT_BAD_INPUT, EXIT_INTERNAL, wide_console
from pfnav.options import HIDDEN_ALIASES
from pfnav.units import to_degrees

#: The extras' modules (pyproject.toml's optional dependencies, by the name they are
#: imported as): a command that needs one that is not installed says which extra brings it.
EXTRAS = {"optuna": "tune", "distributed": "tune", "dask": "tune",
          "google": "vss",
          "gymnasium": "envs",
          "fastapi": "viewer", "uvicorn": "viewer", "websockets": "viewer",
          "starlette": "viewer"}


def missing_extra(exc: BaseException) -> tuple[str, str] | None:
    """The missing module and the extra that brings it, when ``exc`` (or what it was
    raised from) is the ModuleNotFoundError of one of the extras' modules."""
    for _ in range(10):  # a chain of causes, not a cycle
        if isinstance(exc, ModuleNotFoundError) and exc.name:
            top = exc.name.split(".")[0]
            return (exc.name, EXTRAS[top]) if top in EXTRAS else None
        if exc.__cause__ is None and exc.__context__ is None:
            return None
        exc = exc.__cause__ or exc.__context__  # type: ignore[assignment]
    return None


def typed(argv: list[str]) -> str:
    """The command line as typed, for the hint of an internal error (cut when long)."""
    line = shlex.join(argv)
    return line if len(line) <= 100 else line[:96] + " ..."


def command_of(argv: list[str]) -> str:
    """The command's name in ``argv`` (``tune``, ``bench scale``), its options left out."""
    words = [a for a in argv if not a.startswith("-")]
    if words and words[0] in ("bench",):
        return " ".join(words[:2])
    return words[0] if words else "pfnav"


class KernelNotice(logging.Handler):
    """The ``pfnav.kernel`` logger's notice (the kernel compiles, once) on standard error,
    from this process only (a forked worker compiling too stays quiet)."""

    def __init__(self) -> None:
        super().__init__(logging.INFO)
        self.pid = os.getpid()

    def emit(self, record: logging.LogRecord) -> None:
        """Print ``pfnav: MESSAGE`` on standard error."""
        if os.getpid() == self.pid:
            typer.echo(f"pfnav: {record.getMessage()}", err=True)


def kernel_notice() -> None:
    """Let the compiled package's notice through to standard error (it says nothing for a
    library's caller): the first run after an install is not ten silent seconds."""
    log = logging.getLogger("pfnav.kernel")
    if not any(isinstance(h, KernelNotice) for h in log.handlers):
        log.addHandler(KernelNotice())
    log.setLevel(logging.INFO)
    log.propagate = False


def listing(rows: list[tuple[str, str]], name_width: int) -> None:
    """A name, then what it is, a line each; a description wider than the terminal (or
    ``COLUMNS``) goes on in lines under itself."""
    width = max(wide_console().width, name_width + 21)
    indent = " " * (name_width + 1)
    for name, text in rows:
        typer.echo(textwrap.fill(f"{name:<{name_width}} {text}", width, subsequent_indent=indent,
                                 break_on_hyphens=False, break_long_words=False))


def every_key(scenario) -> dict:
    """``scenario.to_mapping()`` with each obstacle as a mapping of every key an obstacle
    takes (``to_mapping`` leaves out the ones at their defaults): ``velocity``,
    ``waypoints`` and ``speed`` null where the scenario has none, as a file that leaves
    them out reads."""
    mapping = scenario.to_mapping()
    n = len(scenario.obstacles)
    velocities = scenario.obstacle_velocities or [None] * n
    routes = scenario.obstacle_routes or [None] * n
    mapping["obstacles"] = [
        {"center": list(o.center), "shape": o.shape, "size": o.size,
         "angle_deg": to_degrees(o.angle),
         "velocity": None if v is None else list(v),
         "waypoints": None if r is None else [list(p) for p in r[0]],
         "speed": None if r is None else r[1]}
        for o, v, r in zip(scenario.obstacles, velocities, routes)]
    return mapping


# The help's layout: typer.core's command and group classes subclassed, and a Typer app's
# registered commands and groups read (pyproject.toml pins typer below its next release
# for them).


class _FlagHelp:
    """``--help`` shown with no value type (newer Typer shows ``<bool>``), and the hidden
    aliases (``options.HIDDEN_ALIASES``) left out of it: they still parse."""

    def get_help_option(self, ctx):
        """Click's help option, shown with no metavar."""
        option = super().get_help_option(ctx)  # type: ignore[misc]
        if option is not None:
            option.metavar = ""
        return option

    def format_help(self, ctx, formatter):
        """Click's help, the hidden aliases left out while it is written."""
        names = [(param, param.opts) for param in self.get_params(ctx)  # type: ignore[attr-defined]
                 if HIDDEN_ALIASES.intersection(param.opts)]
        for param, opts in names:  # only while the help is written: parsing reads opts anew
            param.opts = [name for name in opts if name not in HIDDEN_ALIASES]
        try:
            return super().format_help(ctx, formatter)  # type: ignore[misc]
        finally:
            for param, opts in names:
                param.opts = opts


class _Command(_FlagHelp, TyperCommand):
    """A command, its ``--help`` shown as a flag."""


class _Group(_FlagHelp, TyperGroup):
    """A group of commands, its ``--help`` shown as a flag."""


def tidy_help(app: typer.Typer) -> None:
    """Each command's summary (its docstring's first paragraph) as one line, since in the
    list of commands Typer's rich help keeps the source's line breaks; and ``--help``
    shown as the flag it is: in ``app`` and every app added to it."""
    if getattr(app.info.cls, "value", app.info.cls) in (None, TyperGroup):
        app.info.cls = _Group
    for info in app.registered_commands:
        doc = info.help or inspect.getdoc(info.callback) or ""
        if info.short_help is None and doc:
            info.short_help = " ".join(doc.split("\n\n")[0].split())
        if info.cls in (None, TyperCommand):
            info.cls = _Command
    for group in app.registered_groups:
        if group.typer_instance is not None:
            tidy_help(group.typer_instance)


def guarded(command: Callable[[], object], argv: list[str], *,
            debug: Callable[[], bool]) -> NoReturn:
    """Run ``command`` (the app, not standalone) as ``pfnav ARGV``, and exit with its code.

    A usage error is one line, exit 2; a missing extra the ``pip install`` line, exit 2;
    any other exception one line with the hint of ``--debug``, exit 3, unless ``debug()``
    (``--debug`` was given): then its traceback. Warnings are one line each.
    """
    shown = warnings.showwarning
    warnings.showwarning = _show_warning
    hint = f"run pfnav --debug {typed([a for a in argv if a != '--debug'])} for the traceback"
    kernel_notice()
    try:
        code = command()
        raise SystemExit(code if isinstance(code, int) else 0)
    except SystemExit:
        raise
    except KeyboardInterrupt:
        typer.echo("pfnav: interrupted", err=True)
        raise SystemExit(130) from None
    except MemoryError:
        if debug():
            raise
        typer.echo(f"pfnav: internal error: out of memory ({hint})", err=True)
        raise SystemExit(EXIT_INTERNAL) from None
    except Exception as exc:  # noqa: BLE001 - the one place every other error lands
        if _is(exc, "ClickException"):  # a usage error: one line, not typer's panel
            if not _is(exc, "NoArgsIsHelpError"):  # that one has shown the help
                typer.echo(f"pfnav: error: {_usage_line(exc)}", err=True)
            raise SystemExit(getattr(exc, "exit_code", 2)) from None
        if _is(exc, "Abort"):
            typer.echo("pfnav: aborted", err=True)
            raise SystemExit(1) from None
        missing = missing_extra(exc)
        if missing is not None:  # not installed: bad input, under --debug too
            module, extra = missing
            typer.echo(f"pfnav: error: {command_of(argv)} needs the {extra} extra ({module} is "
                       f'not installed): pip install ".[{extra}]"', err=True)
            raise SystemExit(EXIT_BAD_INPUT) from None
        if debug():
            raise
        what = str(exc).splitlines()[0][:300] if str(exc) else ""
        typer.echo(f"pfnav: internal error: {type(exc).__name__}: {what} ({hint})", err=True)
        raise SystemExit(EXIT_INTERNAL) from None
    finally:
        warnings.showwarning = shown


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """Warnings as one line on standard error: ``pfnav: warning: ...``."""
    typer.echo(f"pfnav: warning: {message}", err=True)


def _is(exc: BaseException, name: str) -> bool:
    """Whether ``exc`` is click's exception of that name (typer bundles its own click in
    newer releases, so the class is matched by name)."""
    return any(k.__name__ == name for k in type(exc).__mro__)


def _usage_line(exc) -> str:
    """A usage error as one line: the command, what was wrong (click's message, with its
    suggestion where it has one), and where the help is."""
    what = " ".join(exc.format_message().split())
    ctx = getattr(exc, "ctx", None)
    if ctx is None:
        return what
    path = ctx.command_path
    where = path.split(" ", 1)[1] + ": " if " " in path else ""
    return f"{where}{what} (see {path} --help)"
