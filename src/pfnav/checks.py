"""Value checks for the frozen dataclasses, with the one-line messages of a file's.

A Scenario, an Obstacle or a set of Params built in Python is checked as strictly as one
read from a file: the schema (``scenarios/schema.py``) checks a file's structure and
types, and these checks, run in the dataclasses' ``__post_init__``, check the values for
both. They are cheap (plain comparisons, no pydantic), and run once, at construction.
Each raises a ScenarioError naming the key and what is allowed.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from numbers import Integral, Real

import numpy as np

from pfnav.errors import ScenarioError, cut

#: Bounds far beyond any use keep every product in the planner finite (no input may make
#: it produce NaN or inf): gains up to 1e6, lengths up to 1 km, coordinates within ±1e4.
MAX_GAIN = 1e6
MAX_LENGTH = 1e3
MAX_COORDINATE = 1e4
#: A step below a micron (the paper's is 0.8 mm) would only make every walk, leg and
#: back-out millions of poses long.
MIN_STEP = 1e-6
MAX_STEPS_LIMIT = 10_000_000


def show(value: object) -> str:
    """A value as a message quotes it: numbers plainly (5000, 1e-09, nan), else repr."""
    if isinstance(value, bool) or not isinstance(value, Real):
        return cut(repr(value))
    v = float(value)
    if math.isfinite(v) and v.is_integer() and abs(v) < 1e16:
        return str(int(v))
    return repr(v)


def _bound(b: float) -> str:
    """A bound as pydantic writes one: plain decimals (0.000001, 1000000)."""
    text = f"{b:f}".rstrip("0").rstrip(".")
    return text or "0"


def number(value: object, key: str, *, gt: float | None = None, ge: float | None = None,
           le: float | None = None, source: str | None = None) -> float:
    """``value`` as a finite float within the bounds, or a ScenarioError for ``key``."""
    kind = type(value)
    if kind is not float and kind is not int:  # (the common case skips the ABC checks)
        if isinstance(value, bool) or not isinstance(value, Real):
            raise ScenarioError(f"input should be a valid number (got {show(value)})",
                                source=source, key=key)
    v = float(value)  # type: ignore[arg-type]  # a Real, by the checks above
    if not math.isfinite(v):
        raise ScenarioError(f"input should be a finite number (got {show(value)})",
                            source=source, key=key)
    if gt is not None and not v > gt:
        raise ScenarioError(f"input should be greater than {_bound(gt)} (got {show(value)})",
                            source=source, key=key)
    if ge is not None and not v >= ge:
        raise ScenarioError(f"input should be greater than or equal to {_bound(ge)} "
                            f"(got {show(value)})", source=source, key=key)
    if le is not None and not v <= le:
        raise ScenarioError(f"input should be less than or equal to {_bound(le)} "
                            f"(got {show(value)})", source=source, key=key)
    return v


def integer(value: object, key: str, *, ge: int | None = None, le: int | None = None,
            source: str | None = None) -> int:
    """``value`` as an int within the bounds, or a ScenarioError for ``key``."""
    if isinstance(value, bool) or not isinstance(value, Integral):
        raise ScenarioError(f"input should be a valid integer (got {show(value)})",
                            source=source, key=key)
    v = int(value)
    if ge is not None and v < ge:
        raise ScenarioError(f"input should be greater than or equal to {ge} (got {v})",
                            source=source, key=key)
    if le is not None and v > le:
        raise ScenarioError(f"input should be less than or equal to {le} (got {v})",
                            source=source, key=key)
    return v


def one_of(value: object, allowed: tuple[str, ...], key: str, *,
           source: str | None = None) -> str:
    """``value`` if it is one of ``allowed`` (a Literal's values), else a ScenarioError."""
    if value in allowed and isinstance(value, str):
        return value
    names = [f"'{a}'" for a in allowed]
    listed = names[0] if len(names) == 1 else ", ".join(names[:-1]) + " or " + names[-1]
    raise ScenarioError(f"input should be {listed} (got {show(value)})", source=source, key=key)


def flag(value: object, key: str, *, source: str | None = None) -> bool:
    """``value`` as a bool: True, False (numpy's too) or the numbers 1 and 0 (as a
    strategy's ``[key=number]`` settings give them), else a ScenarioError."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, Real) and value in (0, 1):
        return bool(value)
    raise ScenarioError(f"input should be true or false (got {show(value)})", source=source,
                        key=key)


def text(value: object, key: str, *, source: str | None = None) -> str:
    """``value`` if it is a string, else a ScenarioError."""
    if not isinstance(value, str):
        raise ScenarioError(f"input should be a valid string (got {show(value)})",
                            source=source, key=key)
    return value


def point(value: object, key: str, size: int, *, bound: float = MAX_COORDINATE,
          source: str | None = None) -> tuple[float, ...]:
    """``value`` as a tuple of ``size`` finite floats within ±bound."""
    items: tuple = ()
    if type(value) is tuple or type(value) is list:
        items = tuple(value)
    elif isinstance(value, Iterable) and not isinstance(value, (str, bytes)):
        items = tuple(value)
    if len(items) != size:
        raise ScenarioError(f"expected {size} numbers (got {show(value)})", source=source,
                            key=key)
    return tuple(number(v, f"{key}.{k}", ge=-bound, le=bound, source=source)
                 for k, v in enumerate(items))
