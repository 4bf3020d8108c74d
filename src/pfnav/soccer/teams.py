"""Strategies by name: the registered ones (``strategy.STRATEGIES``: ``pfnav``,
``chaser``, ``idle``) or any importable ``module:Class``."""

from __future__ import annotations

import importlib
from collections.abc import Callable

import pfnav.soccer.roles  # noqa: F401 - registers "pfnav"
from pfnav.errors import PfnavError, unknown
from pfnav.robot.drive import DiffDrive
from pfnav.soccer.strategy import STRATEGIES, Strategy


def make(spec: str, rate_hz: float = 60.0, robot: DiffDrive | None = None,
         option: str = "strategy") -> Strategy:
    """A strategy by registered name or ``module:Class``; a PfnavError naming ``option``
    when there is none such."""
    cls: Callable[..., Strategy]
    if ":" in spec:
        module, _, name = spec.partition(":")
        try:
            found = importlib.import_module(module)
        except ImportError as exc:
            raise PfnavError(f"{option}: cannot import module '{module}' ({exc})") from None
        if not hasattr(found, name):
            raise PfnavError(f"{option}: module '{module}' has no '{name}'")
        cls = getattr(found, name)
    elif spec in STRATEGIES:
        cls = STRATEGIES[spec]
    else:
        raise unknown("strategy", spec, [*sorted(STRATEGIES), "module:Class"], key=option)
    try:
        made = cls(rate_hz=rate_hz, robot=robot)
    except TypeError as exc:
        raise PfnavError(f"{option}: '{spec}' cannot be made as a strategy: {exc}") from None
    if not callable(getattr(made, "act", None)):
        raise PfnavError(f"{option}: '{spec}' has no act(frame) method")
    if not callable(getattr(made, "reset", None)):
        raise PfnavError(f"{option}: '{spec}' has no reset() method")
    return made
