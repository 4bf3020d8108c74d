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
    navigator:                          # pfnav simulate's Navigator (docs/settings.md)
      approach: {method: univector}     #   a group, and the settings it changes
      safety: {margin: 0.02}

A mapping obstacle's ``shape`` defaults to ``square`` and its ``size`` to the robot's, so
``{center: [x, y]}`` is another robot.
"""

from __future__ import annotations

from typing import Annotated, Any, Union

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from pfnav.checks import MAX_COORDINATE
from pfnav.errors import ScenarioError, cut, suggest
from pfnav.fields.repulsive import Distance
from pfnav.geometry import (
    Obstacle,
    ObstacleArrays,
    Shape,
    body_distance,
    footprint_gaps,
    wall_gap,
)
from pfnav.scenarios import limits
from pfnav.scenarios import model as m
from pfnav.units import to_radians

# The schema checks a file's structure and types; the values' bounds are checked by the
# dataclasses it builds (``pfnav/checks.py``), for a file and for Python alike. A float
# may be any number here (NaN and infinity too: the dataclasses refuse them by name).
Number = Annotated[float, Field(allow_inf_nan=True)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)


class ParamsModel(_Strict):
    """``params``: Table I's gains, influence distance and step."""

    xi: Number = m.PAPER_XI
    eta: Number = m.PAPER_ETA
    d0: Number = m.PAPER_D0
    delta: Number = m.PAPER_DELTA


class WallsModel(_Strict):
    """``field.walls`` as a mapping: the walls' own gain and influence distance."""

    eta: Number = m.PAPER_ETA
    d0: Number = m.PAPER_D0


class FieldModel(_Strict):
    """``field``: the field's size and whether its walls repel."""

    size: Annotated[list[Number], Field(min_length=2, max_length=2)] = list(m.FIELD_SIZE)
    walls: Union[bool, WallsModel] = False


class ObstacleModel(_Strict):
    """One mapping of ``obstacles``."""

    center: Annotated[list[Number], Field(min_length=2, max_length=2)]
    shape: Shape = "square"
    size: Number | None = None
    #: m/s; the robot moves at it in ``pfnav simulate``, bouncing off the field's edges.
    velocity: Annotated[list[Number], Field(min_length=2, max_length=2)] | None = None
    #: ... or a route: it drives through these points, and back to its centre, at speed.
    waypoints: list[Annotated[list[Number], Field(min_length=2, max_length=2)]] | None = None
    speed: Number | None = None
    # Degrees, at the edge: bounded here, in the unit the file uses.
    angle_deg: Annotated[float, Field(ge=-MAX_COORDINATE, le=MAX_COORDINATE,
                                      allow_inf_nan=False)] = 0.0


class RobotModel(_Strict):
    """``robot``: the footprint's side, and the drive of the robot in motion."""

    size: Number = m.ROBOT_SIZE
    wheel_track: Number = m.WHEEL_TRACK
    max_speed: Number = m.MAX_WHEEL_SPEED
    max_accel: Number = m.MAX_WHEEL_ACCEL


class SimModel(_Strict):
    """``sim``: the closed loop's rate, time limit, camera noise and delay."""

    rate_hz: Number = 60.0
    time_limit_s: Number = 20.0
    noise_m: Number = 0.0
    delay_ticks: int = 0


class ScenarioModel(_Strict):
    """A scenario file's top level."""

    name: str | None = None
    description: str = ""
    start: Annotated[list[Number], Field(min_length=3, max_length=3)]
    goal: Annotated[list[Number], Field(min_length=2, max_length=2)]
    obstacles: list[ObstacleModel] = []
    params: ParamsModel = ParamsModel()
    field: FieldModel = FieldModel()
    distance: Distance = "center"
    robot: RobotModel = RobotModel()
    max_steps: int = m.DEFAULT_MAX_STEPS
    goal_tolerance: Number | None = None
    method: str = "paper"
    seed: int = 0
    goal_velocity: Annotated[list[Number], Field(min_length=2, max_length=2)] | None = None
    goal_deceleration: Number = 0.0
    sim: SimModel = SimModel()
    barrier: m.Barrier = "paper"
    approach_deg: Number | None = None
    #: The Navigator's groups (``robot/settings.py``), which check the names and values.
    navigator: dict[str, Any] | None = None


#: Which keys are allowed where, for the "did you mean" of an unknown key.
_KEYS: dict[tuple[str, ...], type[BaseModel]] = {
    (): ScenarioModel,
    ("params",): ParamsModel,
    ("field",): FieldModel,
    ("field", "walls"): WallsModel,
    ("robot",): RobotModel,
    ("sim",): SimModel,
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
    return cut(".".join(str(part) for part in loc), 100) or "(top level)"


def _explain(error: Any) -> tuple[str, str]:
    loc = tuple(error["loc"])
    # field.walls is a union: pydantic names its branch (``bool``, ``WallsModel``) next;
    # that is noise to a user. Only there: any other key is the user's own.
    if loc[:2] == ("field", "walls") and len(loc) > 2 and loc[2] in ("bool", "WallsModel"):
        loc = loc[:2] + loc[3:]
    kind = error["type"]
    if kind == "extra_forbidden":
        where = tuple(p for p in loc[:-1] if not isinstance(p, int))
        allowed = list(_KEYS.get(where, ScenarioModel).model_fields)
        name = str(loc[-1])
        return _key(loc), f"unknown key; {suggest(name, allowed)}allowed: {', '.join(allowed)}"
    if kind == "missing":
        return _key(loc), "is required"
    if loc and loc[0] == "obstacles" and len(loc) == 2 and kind in ("model_type", "dict_type"):
        return _key(loc), "an obstacle is [x, y] or a mapping with center, shape and size"
    got = cut(repr(error.get("input")))
    if loc in _SHAPES and kind in ("too_short", "too_long", "list_type"):
        return _key(loc), f"expected {_SHAPES[loc]} (got {got})"
    if loc == ("field", "walls"):
        return _key(loc), f"expected true, false or a mapping {{eta, d0}} (got {got})"
    return _key(loc), f"{error['msg'][0].lower()}{error['msg'][1:]} (got {got})"


def validate(raw: Any, source: str | None = None, name: str | None = None) -> m.Scenario:
    """Check a mapping of scenario keys and build the Scenario, or raise ScenarioError."""
    if not isinstance(raw, dict):
        raise ScenarioError(
            f"a scenario is a mapping of keys (start, goal, ...), got {type(raw).__name__}",
            source=source,
        )
    obstacles = raw.get("obstacles")
    if isinstance(obstacles, (list, tuple)):
        limits.check_obstacle_count(len(obstacles), source)
    try:
        model = ScenarioModel.model_validate(_normalise(raw))
    except ValidationError as exc:
        # A union reports every branch; the first error is the one that names the key. A
        # misspelt key comes first: its "did you mean" explains the missing one too.
        errors = exc.errors()
        first = next((e for e in errors if e["type"] == "extra_forbidden"), errors[0])
        key, message = _explain(first)
        raise ScenarioError(message, source=source, key=key) from None
    scenario = _build(model, source, name)
    check_placement(scenario)
    return scenario


def _build(model: ScenarioModel, source: str | None, name: str | None) -> m.Scenario:
    robot_size = model.robot.size
    obstacles = []
    for k, o in enumerate(model.obstacles):
        size = 0.0 if o.shape == "point" else (robot_size if o.size is None else o.size)
        try:
            obstacles.append(Obstacle((o.center[0], o.center[1]), o.shape, size,
                                      to_radians(o.angle_deg)))
        except ScenarioError as exc:  # its key, as the file names it
            key = (exc.key or "obstacle").replace("obstacle.", f"obstacles.{k}.", 1)
            raise ScenarioError(exc.message, source=source, key=key) from None
    try:
        walls = model.field.walls
        p = model.params
        params = m.Params(p.xi, p.eta, p.d0, p.delta)
        if walls is True:
            wall_params: m.WallParams | None = m.WallParams(params.eta, params.d0)
        elif walls is False:
            wall_params = None
        else:
            wall_params = m.WallParams(walls.eta, walls.d0)
        sim = m.SimParams(model.sim.rate_hz, model.sim.time_limit_s, model.sim.noise_m,
                          model.sim.delay_ticks)
    except ScenarioError as exc:
        raise ScenarioError(exc.message, source=source, key=exc.key) from None
    velocities: tuple = ()
    if any(o.velocity is not None for o in model.obstacles):
        velocities = tuple((0.0, 0.0) if o.velocity is None else tuple(o.velocity)
                           for o in model.obstacles)
    routes: tuple = ()
    for k, o in enumerate(model.obstacles):
        if (o.waypoints is None) != (o.speed is None):
            raise ScenarioError("a route takes waypoints and a speed", source=source,
                                key=f"obstacles.{k}.{'speed' if o.speed is None else 'waypoints'}")
    if any(o.waypoints is not None for o in model.obstacles):
        routes = tuple((tuple(tuple(p) for p in (o.waypoints or ())), o.speed or 0.0)
                       for o in model.obstacles)
    navigator = []
    for group, settings in (model.navigator or {}).items():
        if settings is None:  # a group named with nothing under it: its defaults
            continue
        if not isinstance(settings, dict):
            raise ScenarioError(f"expected a mapping of settings (got {cut(repr(settings))})",
                                source=source, key=f"navigator.{group}")
        navigator += [(group, str(k), v) for k, v in settings.items()]
    return m.Scenario(
        start=(model.start[0], model.start[1], to_radians(model.start[2])),
        goal=(model.goal[0], model.goal[1]),
        obstacles=tuple(obstacles),
        params=params,
        field_size=(model.field.size[0], model.field.size[1]),
        walls=wall_params,
        distance=model.distance,
        robot_size=robot_size,
        max_steps=model.max_steps,
        goal_tolerance=model.goal_tolerance,
        method=model.method,
        seed=model.seed,
        name=model.name or name or "scenario",
        description=model.description,
        source=source,
        wheel_track=model.robot.wheel_track,
        max_speed=model.robot.max_speed,
        max_accel=model.robot.max_accel,
        obstacle_velocities=velocities,
        obstacle_routes=routes,
        goal_velocity=(None if model.goal_velocity is None
                       else (model.goal_velocity[0], model.goal_velocity[1])),
        goal_deceleration=model.goal_deceleration,
        sim=sim,
        barrier=model.barrier,
        approach=None if model.approach_deg is None else to_radians(model.approach_deg),
        navigator=tuple(navigator),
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
