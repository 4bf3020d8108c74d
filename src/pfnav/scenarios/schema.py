"""The scenario file schema and its checks.

Keys (all lengths in metres, angles in degrees)::

    name: paper-1                       # optional, defaults to the file's stem
    description: a line of robots       # optional
    start: [1.1, 0.1, 100]              # required: x, y, heading θ in degrees
    goal: [0.1, 1.2]                    # required: x, y (the ball)
    obstacles:                          # optional, default none
      - [0.2, 0.2]                      #   a point obstacle
      - {center: [0.4, 0.4], shape: square, size: 0.075, angle_deg: 0}
      - {center: [0.6, 0.6], shape: disc, size: 0.05}      # size = diameter
    params: {xi: 1.0, eta: 2.82, d0: 0.14, delta: 0.0008}  # Table I by default
    field: {size: [1.5, 1.3], walls: false}  # walls: true, or {eta: .., d0: ..}
    distance: center                    # center (the paper's) or body
    robot: {size: 0.075}                # the robot's square footprint, side in metres
    max_steps: 20000
    goal_tolerance: 0.0008              # default: params.delta
    method: paper
    seed: 0                             # for methods that draw random numbers

A mapping obstacle's ``shape`` defaults to ``square`` and its ``size`` to the robot's, so
``{center: [x, y]}`` is another robot.
"""

from __future__ import annotations

import difflib
from typing import Annotated, Any, Literal, Union

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from pfnav.errors import ScenarioError
from pfnav.geometry import Obstacle, ObstacleArrays, body_distance, footprint_gaps, wall_gap
from pfnav.scenarios import model as m
from pfnav.units import to_radians

# Upper bounds far beyond any use keep every product in the planner finite (no input may
# make it produce NaN or inf): gains up to 1e6, lengths up to 1 km, coordinates within ±1e4.
Finite = Annotated[float, Field(ge=-1e4, le=1e4, allow_inf_nan=False)]
Positive = Annotated[float, Field(gt=0, le=1e3, allow_inf_nan=False)]
#: A step below a micron (the paper's is 0.8 mm) would only make every walk, leg and
#: back-out millions of poses long.
Step = Annotated[float, Field(ge=1e-6, le=1e3, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0, le=1e3, allow_inf_nan=False)]
Gain = Annotated[float, Field(gt=0, le=1e6, allow_inf_nan=False)]
NonNegativeGain = Annotated[float, Field(ge=0, le=1e6, allow_inf_nan=False)]
MAX_STEPS_LIMIT = 10_000_000


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)


class ParamsModel(_Strict):
    xi: Gain = m.PAPER_XI
    eta: NonNegativeGain = m.PAPER_ETA
    d0: Positive = m.PAPER_D0
    delta: Step = m.PAPER_DELTA


class WallsModel(_Strict):
    eta: NonNegativeGain = m.PAPER_ETA
    d0: Positive = m.PAPER_D0


class FieldModel(_Strict):
    size: Annotated[list[Positive], Field(min_length=2, max_length=2)] = list(m.FIELD_SIZE)
    walls: Union[bool, WallsModel] = False


class ObstacleModel(_Strict):
    center: Annotated[list[Finite], Field(min_length=2, max_length=2)]
    shape: Literal["point", "disc", "square"] = "square"
    size: NonNegative | None = None
    angle_deg: Finite = 0.0


class RobotModel(_Strict):
    size: Positive = m.ROBOT_SIZE


class ScenarioModel(_Strict):
    name: str | None = None
    description: str = ""
    start: Annotated[list[Finite], Field(min_length=3, max_length=3)]
    goal: Annotated[list[Finite], Field(min_length=2, max_length=2)]
    obstacles: list[ObstacleModel] = []
    params: ParamsModel = ParamsModel()
    field: FieldModel = FieldModel()
    distance: Literal["center", "body"] = "center"
    robot: RobotModel = RobotModel()
    max_steps: Annotated[int, Field(ge=1, le=MAX_STEPS_LIMIT)] = m.DEFAULT_MAX_STEPS
    goal_tolerance: Positive | None = None
    method: str = "paper"
    seed: Annotated[int, Field(ge=0)] = 0


#: Which keys are allowed where, for the "did you mean" of an unknown key.
_KEYS = {
    (): ScenarioModel,
    ("params",): ParamsModel,
    ("field",): FieldModel,
    ("field", "walls"): WallsModel,
    ("robot",): RobotModel,
    ("obstacles",): ObstacleModel,
}


_SHAPES = {
    ("start",): "[x, y, theta_deg]",
    ("goal",): "[x, y]",
    ("field", "size"): "[length_x, width_y]",
}


def _plain(value: Any) -> Any:
    """Tuples and NumPy values as the plain lists and numbers a file would give."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):
        return _plain(value.tolist())
    return value


def _normalise(raw: dict) -> dict:
    """A bare ``[x, y]`` obstacle is a point."""
    raw = _plain(raw)
    obstacles = raw.get("obstacles")
    if isinstance(obstacles, list):
        raw["obstacles"] = [
            {"center": o, "shape": "point"} if isinstance(o, list) else o for o in obstacles
        ]
    return raw


def _key(loc) -> str:
    return ".".join(str(part) for part in loc) or "(top level)"


def _explain(error: dict) -> tuple[str, str]:
    loc = tuple(error["loc"])
    # A union's branch names (``bool``, ``WallsModel``) are noise to a user.
    loc = tuple(p for p in loc if not (isinstance(p, str) and (p[:1].isupper() or p == "bool")))
    kind = error["type"]
    if kind == "extra_forbidden":
        where = tuple(p for p in loc[:-1] if not isinstance(p, int))
        allowed = list(_KEYS.get(where, ScenarioModel).model_fields)
        name = str(loc[-1])
        close = difflib.get_close_matches(name, allowed, n=1, cutoff=0.5)
        hint = f"did you mean '{close[0]}'? " if close else ""
        return _key(loc), f"unknown key; {hint}allowed: {', '.join(allowed)}"
    if kind == "missing":
        return _key(loc), "is required"
    if loc and loc[0] == "obstacles" and len(loc) == 2 and kind in ("model_type", "dict_type"):
        return _key(loc), "an obstacle is [x, y] or a mapping with center, shape and size"
    got = error.get("input")
    if loc in _SHAPES and kind in ("too_short", "too_long", "list_type"):
        return _key(loc), f"expected {_SHAPES[loc]} (got {got!r})"
    if loc == ("field", "walls"):
        return _key(loc), f"expected true, false or a mapping {{eta, d0}} (got {got!r})"
    return _key(loc), f"{error['msg'][0].lower()}{error['msg'][1:]} (got {got!r})"


def validate(raw: Any, source: str | None = None, name: str | None = None) -> m.Scenario:
    """Check a mapping of scenario keys and build the Scenario, or raise ScenarioError."""
    if not isinstance(raw, dict):
        raise ScenarioError(
            f"a scenario is a mapping of keys (start, goal, ...), got {type(raw).__name__}",
            source=source,
        )
    try:
        model = ScenarioModel.model_validate(_normalise(raw))
    except ValidationError as exc:
        # A union reports every branch; the first error is the one that names the key.
        key, message = _explain(exc.errors()[0])
        raise ScenarioError(message, source=source, key=key) from None
    scenario = _build(model, source, name)
    check_placement(scenario)
    return scenario


def _build(model: ScenarioModel, source: str | None, name: str | None) -> m.Scenario:
    robot_size = model.robot.size
    obstacles = []
    for o in model.obstacles:
        size = 0.0 if o.shape == "point" else (robot_size if o.size is None else o.size)
        obstacles.append(Obstacle((o.center[0], o.center[1]), o.shape, size,
                                  to_radians(o.angle_deg)))
    walls = model.field.walls
    if walls is True:
        walls = m.WallParams(model.params.eta, model.params.d0)
    elif walls is False:
        walls = None
    else:
        walls = m.WallParams(walls.eta, walls.d0)
    p = model.params
    return m.Scenario(
        start=(model.start[0], model.start[1], to_radians(model.start[2])),
        goal=(model.goal[0], model.goal[1]),
        obstacles=tuple(obstacles),
        params=m.Params(p.xi, p.eta, p.d0, p.delta),
        field_size=(model.field.size[0], model.field.size[1]),
        walls=walls,
        distance=model.distance,
        robot_size=robot_size,
        max_steps=model.max_steps,
        goal_tolerance=model.goal_tolerance,
        method=model.method,
        seed=model.seed,
        name=model.name or name or "scenario",
        description=model.description,
        source=source,
    )


def check_placement(s: m.Scenario) -> None:
    """Start and goal inside the field and clear of every obstacle."""
    length, width = s.field_size
    for key, point in (("start", s.start[:2]), ("goal", s.goal)):
        x, y = point
        if not (0.0 < x < length and 0.0 < y < width):
            raise ScenarioError(
                f"({x:g}, {y:g}) is outside the field; allowed: 0 < x < {length:g}, "
                f"0 < y < {width:g}", source=s.source, key=key)
    half = 0.5 * s.robot_size
    if wall_gap(s.start, half, s.field_size) < 0.0:
        raise ScenarioError(
            f"the robot's {s.robot_size:g} m footprint at ({s.start[0]:g}, {s.start[1]:g}) "
            "leaves the field", source=s.source, key="start")
    if not s.obstacles:
        return
    arrays = ObstacleArrays.from_obstacles(s.obstacles)
    gaps = footprint_gaps(s.start, half, arrays)
    for i in map(int, (gaps < 0.0).nonzero()[0][:1]):
        raise ScenarioError(
            f"the robot's footprint at ({s.start[0]:g}, {s.start[1]:g}) overlaps obstacle "
            f"{i} at {tuple(s.obstacles[i].center)}", source=s.source, key="start")
    inside, _ = body_distance(arrays, s.goal)
    for i in map(int, (inside <= 1e-9).nonzero()[0][:1]):
        raise ScenarioError(
            f"({s.goal[0]:g}, {s.goal[1]:g}) is inside obstacle {i} at "
            f"{tuple(s.obstacles[i].center)}", source=s.source, key="goal")
