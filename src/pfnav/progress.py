"""Progress of a long job on standard error: rich's bar on a terminal, nothing elsewhere.

``progress(total, what)`` is a context manager whose ``advance(k=1)`` counts k more units
done; the library's long functions take that callable as an optional ``progress`` argument
(``Callable[[int], None]``, called with the number of units just done) and know nothing of
rich. Where standard error is not a terminal (a pipe, a log file, a test) the helper is a
no-op that imports nothing and prints nothing, so ``--json`` output, scripts and tests pay
nothing. The bar is transient: it is gone once the job is done, and it never takes over
standard output (what a command prints there goes where it always went).
"""

from __future__ import annotations

import sys
from typing import Any


def _console() -> Any:
    """A rich Console on standard error where it is a terminal; None otherwise."""
    try:
        if not sys.stderr.isatty():
            return None
    except (AttributeError, ValueError):  # no stderr, or a closed one
        return None
    from rich.console import Console

    return Console(stderr=True)


class Quiet:
    """What ``progress`` gives where standard error is not a terminal: does nothing."""

    def __enter__(self) -> Quiet:
        return self

    def __exit__(self, *exc) -> None:
        return None

    def advance(self, k: int = 1) -> None:
        """Nothing."""

    def more(self, k: int) -> None:
        """Nothing."""


QUIET = Quiet()


class Bar(Quiet):
    """A rich progress bar on ``console`` for ``total`` units (None: not known) of ``what``."""

    def __init__(self, total: int | None, what: str, console: Any):
        self.total, self.what, self.console = total, what, console
        self._bar: Any = None
        self._task: Any = None

    def __enter__(self) -> Bar:
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            TimeElapsedColumn,
            TimeRemainingColumn,
        )

        self._bar = Progress("[progress.description]{task.description}", BarColumn(),
                             MofNCompleteColumn(), TimeElapsedColumn(), TimeRemainingColumn(),
                             console=self.console, transient=True, redirect_stdout=False,
                             redirect_stderr=False)
        self._bar.start()
        self._task = self._bar.add_task(self.what, total=self.total)
        return self

    def __exit__(self, *exc) -> None:
        self._bar.stop()

    def advance(self, k: int = 1) -> None:
        """Count ``k`` more units done."""
        self._bar.advance(self._task, k)

    def more(self, k: int) -> None:
        """Add ``k`` units to the total (work found on the way, e.g. settings to check)."""
        task = self._bar.tasks[0]
        if task.total is not None:
            self._bar.update(self._task, total=task.total + k)


def progress(total: int | None, what: str) -> Quiet:
    """A bar of ``total`` units of ``what`` on standard error where it is a terminal (use
    ``with progress(n, "scenes") as bar: run(..., progress=bar.advance)``); a no-op where
    it is not."""
    console = _console()
    return QUIET if console is None else Bar(total, what, console)
