"""What a planner returns: an outcome and the path, as data."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum

import numpy as np

from pfnav.units import to_degrees


class Outcome(str, Enum):
    """How a plan ended. Only ``reached`` is a success; none of them is an error."""

    REACHED = "reached"
    LOCAL_MINIMUM = "local_minimum"
    COLLISION = "collision"
    STEP_LIMIT = "step_limit"
    #: The method's own model of the free space (a grid, a graph) holds no path.
    NO_PATH = "no_path"

    def __str__(self) -> str:
        return self.value


@dataclass(frozen=True, eq=False)
class PlanResult:
    """A plan: ``path`` is ``(N, 3)`` poses x, y, θ (radians), ``steps`` = N − 1.

    ``min_clearance`` is the smallest gap between the robot's footprint and an obstacle
    body over the path (None without obstacles). ``minimum`` is where a local minimum
    holds the robot, and ``hit`` what a collision hit (an obstacle's index, or -1 for the
    field's boundary).
    """

    outcome: Outcome
    path: np.ndarray
    length: float
    min_clearance: float | None
    scenario: str = "scenario"
    method: str = "paper"
    minimum: tuple[float, float] | None = None
    hit: int | None = None
    diagnostics: dict = field(default_factory=dict)

    @property
    def steps(self) -> int:
        """Steps taken: the poses less the start."""
        return len(self.path) - 1

    @property
    def reached(self) -> bool:
        """Whether the outcome is ``reached``."""
        return self.outcome is Outcome.REACHED

    @property
    def final(self) -> np.ndarray:
        """The last pose (x, y, θ)."""
        return self.path[-1]

    def summary(self) -> str:
        """One line for a person."""
        head = f"{self.scenario}: {self.outcome.value.replace('_', ' ')} after {self.steps} steps"
        parts = [f"path {self.length:.3f} m"]
        if self.min_clearance is not None:
            parts.append(f"min clearance {self.min_clearance:.3f} m")
        x, y, th = self.final
        parts.append(f"final ({x:.4f}, {y:.4f}, {to_degrees(th):.1f}°)")
        if self.minimum is not None:
            parts.append(f"trapped at ({self.minimum[0]:.4f}, {self.minimum[1]:.4f})")
        if self.hit is not None:
            parts.append("hit the field's boundary" if self.hit < 0 else f"hit obstacle {self.hit}")
        inside = self.diagnostics.get("goal_in_barrier")
        if inside is not None:
            what = "a wall" if inside < 0 else f"obstacle {inside}"
            parts.append(f"the ball lies within d0 of {what}, where the paper's barrier "
                         "holds the robot away")
        return f"{head}; " + ", ".join(parts)

    def to_dict(self, include_path: bool = True) -> dict:
        """JSON-ready, angles in degrees."""
        x, y, th = (float(v) for v in self.final)
        out: dict[str, object] = {
            "scenario": self.scenario,
            "method": self.method,
            "outcome": self.outcome.value,
            "steps": self.steps,
            "length_m": self.length,
            "min_clearance_m": self.min_clearance,
            "final": [x, y, to_degrees(th)],
            "minimum": None if self.minimum is None else list(self.minimum),
            "hit": self.hit,
        }
        if self.diagnostics:
            out["diagnostics"] = self.diagnostics
        if include_path:
            out["path"] = [[float(px), float(py), to_degrees(float(pt))]
                           for px, py, pt in self.path]
        return out


@dataclass(frozen=True, eq=False)
class Descent:
    """The raw result of one descent: poses, how it ended, where.

    ``length`` and ``clearance`` (the smallest footprint-to-obstacle gap, inf without
    obstacles) are filled in by a planner that measured them on the way (the compiled
    kernel); None means "not measured", and :func:`result_from` measures them from the
    path.
    """

    path: np.ndarray  # (N, 3)
    outcome: Outcome
    minimum: tuple[float, float] | None = None
    hit: int | None = None
    length: float | None = None
    clearance: float | None = None


_new = object.__new__


def frozen(cls, values: dict):
    """An instance of the frozen dataclass ``cls`` (no ``__post_init__``, no slots) whose
    fields are ``values`` (every field, in the class's order): what its generated
    ``__init__`` makes, in one dictionary update instead of one ``object.__setattr__`` a
    field (a plan builds a Descent and a PlanResult: about 1.5 µs of paper-1's Python).
    A test holds the two together."""
    made = _new(cls)
    made.__dict__.update(values)
    return made


def make_descent(path, outcome, minimum, hit, length, clearance) -> Descent:
    """``Descent(path, outcome, minimum, hit, length, clearance)``, built by ``frozen``."""
    return frozen(Descent, {"path": path, "outcome": outcome, "minimum": minimum,
                            "hit": hit, "length": length, "clearance": clearance})


def result_from(scenario, descent: Descent, method_name: str, **diagnostics) -> PlanResult:
    """A PlanResult with the path's length and clearance (measured here unless the
    descent measured them already)."""
    if descent.clearance is None:
        clearance = min_clearance(scenario.world(), descent.path)
    else:
        clearance = None if math.isinf(descent.clearance) else float(descent.clearance)
    return frozen(PlanResult, {
        "outcome": descent.outcome,
        "path": descent.path,
        "length": (path_length(descent.path) if descent.length is None
                   else float(descent.length)),
        "min_clearance": clearance,
        "scenario": scenario.name,
        "method": method_name,
        "minimum": descent.minimum,
        "hit": descent.hit,
        "diagnostics": diagnostics,
    })


def path_length(path: np.ndarray) -> float:
    """The length of the path's polyline (metres)."""
    return float(np.linalg.norm(np.diff(path[:, :2], axis=0), axis=1).sum())


def min_clearance(world, path: np.ndarray) -> float | None:
    """The smallest footprint-to-body gap along ``path``; None without obstacles."""
    gaps = world.clearance(path)
    value = float(gaps.min()) if gaps.size else math.inf
    return None if math.isinf(value) else value
