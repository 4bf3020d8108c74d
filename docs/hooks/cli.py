"""The command-line reference (``docs/cli.md``), rendered from the typer app itself: every
command and subcommand, its help, its usage, each argument and option with its help, its
default and its range. A new command or option is on the page without a hand edit.

Two ways in, one renderer:

- an mkdocs hook (``hooks:`` in mkdocs.yml): the site's ``cli.md`` is rendered at each
  build, and a committed ``docs/cli.md`` that is not what the app renders now is a warning,
  so ``mkdocs build --strict`` fails on it;
- a script, ``python docs/hooks/cli.py`` (with ``src`` on the path, or pfnav installed),
  which writes ``docs/cli.md``; ``--check`` exits 1 when the file is not current
  (tests/docs/test_site.py runs the same comparison).
"""

from __future__ import annotations

import enum
import logging
import sys
import typing
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "cli.md"
#: The page's name in the site (its path under docs/).
SRC_URI = "cli.md"

log = logging.getLogger("mkdocs.hooks.cli")

HEADER = """\
# Command line

<!-- Generated from the typer app by docs/hooks/cli.py: `python docs/hooks/cli.py` writes
this file; the site renders it anew at each build. Do not edit by hand. -->

Every command and subcommand of `pfnav`, as `pfnav COMMAND -h` describes it, with its
options' defaults and ranges. Every command takes `-h`/`--help`. Exit codes: 0 the goal
was reached (or the command did what it was asked), 1 planned but not reached, 2 bad input
(one line on standard error, `pfnav: error: ...`, nothing written), 3 an internal error
(`--debug` shows its traceback).
"""


def _app():
    """The click command tree of pfnav, imported from this checkout's ``src`` first."""
    src = str(ROOT / "src")
    if src not in sys.path:
        sys.path.insert(0, src)
    import typer

    from pfnav.cli import app

    return typer.main.get_command(app)


def _walk(command, path: list[str]):
    """(path, command) for the command and each of its subcommands, in the help's order."""
    yield path, command
    for name, sub in getattr(command, "commands", {}).items():
        yield from _walk(sub, [*path, name])


def _anchor(path: list[str]) -> str:
    """A command's stable anchor: ``plan``, ``bench-quality``; the root's ``pfnav``."""
    return "-".join(path[1:]) or "pfnav"


def _cell(text: str) -> str:
    """Text for a Markdown table cell: one line, pipes escaped."""
    return " ".join(str(text).split()).replace("|", "\\|")


def _metavar(param) -> str:
    """An argument as the usage line shows it: ``SCENARIO``, ``[PATH]``, ``FILE...``."""
    name = (param.metavar or param.name).upper()
    if param.nargs == -1:
        name += "..."
    return name if param.required else f"[{name}]"


def _usage(path: list[str], command) -> str:
    """The usage line: the command, ``[OPTIONS]``, its arguments, ``COMMAND`` for a group."""
    pieces = [*path, "[OPTIONS]"]
    pieces += [_metavar(p) for p in command.params if p.param_type_name == "argument"]
    if getattr(command, "commands", None):
        pieces.append("COMMAND [ARGS]...")
    return " ".join(pieces)


def _names(param) -> str:
    """An option's names as typed, the hidden old spellings left out."""
    from pfnav.options import HIDDEN_ALIASES

    names = [n for n in [*param.opts, *param.secondary_opts] if n not in HIDDEN_ALIASES]
    return ", ".join(f"`{n}`" for n in sorted(names, key=lambda n: (n.startswith("--"), n)))


def _choices(annotation) -> list[str]:
    """The values an option's type allows, where it is an enum or a Literal."""
    if isinstance(annotation, type) and issubclass(annotation, enum.Enum):
        return [str(m.value) for m in annotation]
    if typing.get_origin(annotation) is typing.Literal:
        return [str(a) for a in typing.get_args(annotation)]
    return []


def _allowed(param) -> str:
    """An option's range (``1 to 100000``, ``≥ 0``) or choices; empty where any value goes."""
    low, high = getattr(param, "min", None), getattr(param, "max", None)
    if low is not None and high is not None:
        return f"{low} to {high}"
    if low is not None:
        return f"≥ {low}"
    if high is not None:
        return f"≤ {high}"
    choices = _choices(param.type_descriptor.annotation)
    return ", ".join(f"`{c}`" for c in choices)


def _default(param) -> str:
    """An option's default as a reader would type it; a dash where there is none."""
    if getattr(param, "is_flag", False):
        return "off" if not param.default else "on"
    if param.default is None or param.default == [] or param.required:
        return "required" if param.required else "—"
    value = param.default.value if isinstance(param.default, enum.Enum) else param.default
    return f"`{value}`"


def _section(path: list[str], command) -> list[str]:
    """One command's part of the page."""
    level = "#" * min(len(path) + 1, 4)
    out = [f"{level} `{' '.join(path)}` {{#{_anchor(path)}}}", ""]
    if command.help:
        out += [command.help.strip(), ""]
    out += ["```", _usage(path, command), "```", ""]
    arguments = [p for p in command.params if p.param_type_name == "argument"]
    if arguments:
        out += ["| argument | what it is |", "|---|---|"]
        out += [f"| `{_metavar(p)}` | {_cell(getattr(p, 'help', '') or '')} |"
                for p in arguments]
        out.append("")
    options = [p for p in command.params
               if p.param_type_name == "option" and not p.hidden and "--help" not in p.opts]
    if options:
        out += ["| option | what it does | default | allowed |", "|---|---|---|---|"]
        for p in options:
            repeat = " Repeatable." if p.multiple else ""
            out.append(f"| {_names(p)} | {_cell((p.help or '') + repeat)} | {_default(p)} | "
                       f"{_allowed(p)} |")
        out.append("")
    subs = getattr(command, "commands", {})
    if subs:
        out += ["| command | what it does |", "|---|---|"]
        for name, sub in subs.items():
            summary = sub.short_help or (sub.help or "").split("\n\n")[0]
            out.append(f"| [`{name}`](#{_anchor([*path, name])}) | {_cell(summary)} |")
        out.append("")
    return out


def render() -> str:
    """The whole page, as Markdown."""
    lines = [HEADER]
    for path, command in _walk(_app(), ["pfnav"]):
        lines += _section(path, command)
    return "\n".join(lines).rstrip() + "\n"


def on_page_markdown(markdown: str, page, config, files) -> str:
    """The mkdocs hook: ``cli.md`` rendered now; a stale committed file is a warning."""
    if page.file.src_uri != SRC_URI:
        return markdown
    fresh = render()
    if markdown != fresh:
        log.warning("docs/cli.md is not what the typer app renders now: run "
                    "`python docs/hooks/cli.py` to write it")
    return fresh


def main(argv: list[str]) -> int:
    """``python docs/hooks/cli.py [--check]``: write docs/cli.md, or check it is current."""
    fresh = render()
    if "--check" in argv:
        current = PAGE.read_text(encoding="utf-8") if PAGE.exists() else ""
        if current != fresh:
            print("docs/cli.md is stale: run python docs/hooks/cli.py", file=sys.stderr)
            return 1
        return 0
    PAGE.write_text(fresh, encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
