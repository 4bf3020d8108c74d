"""Errors for bad input. Failing to reach a goal is never one of these: it is an outcome."""

from __future__ import annotations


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
        return ": ".join(parts + [self.message])


class ScenarioError(PfnavError):
    """A scenario (file, mapping or override) that cannot be planned."""


class OutputError(PfnavError):
    """An output that cannot be written as asked (a file type, a missing writer)."""
