"""Strategies by name: the registered ones (``strategy.STRATEGIES``: ``pfnav``,
``chaser``, ``idle``) or any importable ``module:Class``."""

from __future__ import annotations

import importlib
import math
import re
from collections.abc import Callable

import pfnav.soccer.roles  # noqa: F401 - registers "pfnav"
from pfnav.errors import PfnavError, unknown
from pfnav.robot.drive import DiffDrive
from pfnav.soccer.strategy import STRATEGIES, Strategy


def settings(text: str, spec: str, option: str) -> dict[str, float]:
    """``k=v,k=v`` as keyword numbers."""
    out: dict[str, float] = {}
    for item in filter(None, (t.strip() for t in text.split(","))):
        key, sep, value = item.partition("=")
        try:
            number = float(value)
        except ValueError:
            number = math.nan
        if not sep or not key.strip() or not math.isfinite(number):
            raise PfnavError(f"{option}: '{spec}': expected NAME[key=number,...] (got "
                             f"'{item}')")
        out[key.strip()] = number
    return out


def make(spec: str, rate_hz: float = 60.0, robot: DiffDrive | None = None,
         option: str = "strategy") -> Strategy:
    """A strategy by registered name or ``module:Class``, with keyword settings as
    ``NAME[key=number,...]`` (``pfnav[far=0.5,contest=0.1]``); a PfnavError naming
    ``option`` when there is none such."""
    cls: Callable[..., Strategy]
    kwargs: dict[str, float] = {}
    given = spec
    bracket = re.fullmatch(r"(.+)\[(.*)\]", spec)
    if bracket:
        spec, kwargs = bracket.group(1), settings(bracket.group(2), given, option)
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
        made = cls(rate_hz=rate_hz, robot=robot, **kwargs)
    except TypeError as exc:
        raise PfnavError(f"{option}: '{given}' cannot be made as a strategy: {exc}") from None
    except PfnavError as exc:  # a setting out of bounds, named by the strategy
        raise PfnavError(f"{option}: '{given}': {exc}") from None
    if not callable(getattr(made, "act", None)):
        raise PfnavError(f"{option}: '{spec}' has no act(frame) method")
    if not callable(getattr(made, "reset", None)):
        raise PfnavError(f"{option}: '{spec}' has no reset() method")
    return made
