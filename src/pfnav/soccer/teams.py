"""Strategies by name: the registered ones (``strategy.STRATEGIES``: ``pfnav``,
``chaser``, ``idle``, ``univector``) or, for a caller in its own process (the command line, Python), any
importable ``module:Class``.

A spec from outside the process (the viewer's WebSocket) is made with
``allow_import=False``: only a registered name is taken, and ``module:Class`` is refused
before anything is imported, with a message that says nothing of which modules exist.
"""

from __future__ import annotations

import importlib
import inspect
import math
import re
from collections.abc import Callable
from typing import cast

import pfnav.soccer.roles  # noqa: F401 - registers "pfnav"
import pfnav.soccer.univector  # noqa: F401 - registers "univector"
from pfnav.errors import PfnavError, cut, unknown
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


def _dotted(name: str) -> bool:
    """Whether ``name`` is a module's absolute dotted name (``pkg.mod``): no relative,
    empty or non-identifier part."""
    return bool(name) and all(part.isidentifier() for part in name.split("."))


def _imported(spec: str, given: str, option: str) -> Callable[..., Strategy]:
    """The class ``module:Class`` names, the module imported (its own process's code); a
    PfnavError naming ``option`` for a malformed spec, a module that cannot be imported
    (missing, a syntax error, anything raised at import) or a name that is not a class."""
    module, _, name = spec.partition(":")
    if not _dotted(module) or not name.isidentifier():
        raise PfnavError(f"{option}: '{cut(given)}': expected module:Class, an absolute "
                         "dotted module name and a class in it (pkg.mod:MyTeam)")
    try:
        found = importlib.import_module(module)
    except ImportError as exc:
        raise PfnavError(f"{option}: cannot import module '{cut(module)}' ({cut(str(exc))})") \
            from None
    except (Exception, SystemExit) as exc:  # a syntax error, anything raised at import
        raise PfnavError(f"{option}: module '{cut(module)}' failed while imported "
                         f"({type(exc).__name__}: {cut(str(exc))})") from None
    if not hasattr(found, name):
        raise PfnavError(f"{option}: module '{cut(module)}' has no '{cut(name)}'")
    cls = getattr(found, name)
    if not inspect.isclass(cls):  # a function (logging:basicConfig) is never called
        raise PfnavError(f"{option}: '{cut(module)}:{cut(name)}' cannot be made as a strategy: not a "
                         "class (a strategy is a class with act(frame) and reset())")
    return cast("Callable[..., Strategy]", cls)


def make(spec: str, rate_hz: float = 60.0, robot: DiffDrive | None = None,
         option: str = "strategy", allow_import: bool = True) -> Strategy:
    """A strategy by registered name or ``module:Class``, with keyword settings as
    ``NAME[key=number,...]`` (``pfnav[far=0.5,contest=0.1]``); a PfnavError naming
    ``option`` when there is none such. Without ``allow_import`` (a spec from outside the
    process), only a registered name is taken: nothing is imported."""
    cls: Callable[..., Strategy]
    kwargs: dict[str, float] = {}
    given = spec
    bracket = re.fullmatch(r"(.+)\[(.*)\]", spec, flags=re.DOTALL)
    if bracket:
        spec = bracket.group(1)
    registered = sorted(STRATEGIES)
    if ":" in spec and not allow_import:
        raise PfnavError(f"{option}: '{cut(given)}': only a registered strategy is taken "
                         f"here ({', '.join(registered)}, with [key=number,...] settings); "
                         "module:Class only from the command line or Python")
    if bracket:
        kwargs = settings(bracket.group(2), given, option)
    if ":" in spec:
        cls = _imported(spec, given, option)
    elif spec in STRATEGIES:
        cls = STRATEGIES[spec]
    else:
        raise unknown("strategy", cut(spec), [*registered, "module:Class"] if allow_import
                      else registered, key=option)
    try:
        made = cls(rate_hz=rate_hz, robot=robot, **kwargs)
    except PfnavError as exc:  # a setting out of bounds, named by the strategy
        raise PfnavError(f"{option}: '{cut(given)}': {exc}") from None
    except Exception as exc:  # TypeError: a setting it does not take; anything else
        raise PfnavError(f"{option}: '{cut(given)}' cannot be made as a strategy: "
                         f"{type(exc).__name__}: {cut(str(exc))}") from None
    if not callable(getattr(made, "act", None)):
        raise PfnavError(f"{option}: '{cut(spec)}' has no act(frame) method")
    if not callable(getattr(made, "reset", None)):
        raise PfnavError(f"{option}: '{cut(spec)}' has no reset() method")
    return made
