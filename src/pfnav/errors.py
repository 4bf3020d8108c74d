"""Errors for bad input. Failing to reach a goal is never one of these: it is an outcome."""

from __future__ import annotations

import difflib


class PfnavError(ValueError):
    """Bad input of any kind. ``str()`` is one line: ``SOURCE: KEY: what is wrong and what
    is allowed``, with SOURCE (a file, a name) and KEY left out where they do not apply.
    """

    def __init__(self, message: str, *, source: str | None = None, key: str | None = None):
        super().__init__(message)
        self.message = message
        self.source = source
        self.key = key

    def __str__(self) -> str:
        parts = [p for p in (self.source, self.key) if p]
        return cut(": ".join(parts + [self.message]), MAX_LINE)


#: An error's line at most (characters): a 10 MB key is not echoed whole.
MAX_LINE = 500


def cut(text: str, limit: int = 80) -> str:
    r"""``text`` on one line (newlines shown as ``\n``) and at most ``limit`` characters."""
    text = text.replace("\r", "\\r").replace("\n", "\\n")
    return text if len(text) <= limit else text[: limit - 1] + "…"


class ScenarioError(PfnavError):
    """A scenario (file, mapping or override) that cannot be planned."""


class PfnavWarning(UserWarning):
    """Input that is allowed but probably not what was meant (an angle in radians)."""


class OutputError(PfnavError):
    """An output that cannot be written as asked (a file type, a missing writer)."""


def suggest(name: object, allowed) -> str:
    """``"did you mean 'x'? "`` for the allowed name nearest to ``name``, or ``""``.

    The one "did you mean" of the package: unknown keys, methods, engines and options
    all go through it, so they read alike.
    """
    names = [str(a) for a in allowed]
    by_lower = {n.lower(): n for n in reversed(names)}  # case does not count: Xi is xi
    close = difflib.get_close_matches(str(name).lower(), list(by_lower), n=1, cutoff=0.6)
    return f"did you mean '{by_lower[close[0]]}'? " if close else ""


def unknown(what: str, name: object, allowed, **where) -> PfnavError:
    """The one-line error for an unknown name: ``unknown WHAT 'NAME'; did you mean ...?
    allowed: ...`` (a ScenarioError, so that a caller maps it to exit code 2)."""
    allowed = list(allowed)
    return ScenarioError(f"unknown {what} '{name}'; {suggest(name, allowed)}allowed: "
                         f"{', '.join(map(str, allowed))}", **where)
