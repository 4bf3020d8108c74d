"""The Scenario: everything a plan needs, in SI units, frozen."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Literal, get_args

from pfnav import checks
from pfnav.checks import MAX_GAIN, MAX_LENGTH, MAX_STEPS_LIMIT, MIN_STEP
from pfnav.errors import ScenarioError
from pfnav.fields import Attractive, Field, GoalNearRepulsive, Repulsive, Sum, Walls
from pfnav.fields.repulsive import DISTANCES, Distance
from pfnav.geometry import Obstacle, ObstacleArrays, World
from pfnav.scenarios import limits
from pfnav.units import to_degrees

#: The paper's Table I.
PAPER_XI, PAPER_ETA, PAPER_D0, PAPER_DELTA = 1.00, 2.82, 0.14, 0.0008
#: FIRA / IEEE VSSS: 1.5 m along x by 1.3 m along y, 7.5 cm cube robots.
FIELD_SIZE = (1.5, 1.3)
ROBOT_SIZE = 0.075
DEFAULT_MAX_STEPS = 20_000
#: The robot in motion (IEEE VSSS; rSoccer's VSS robot): wheel track (m), a wheel's top
#: speed (m/s) and largest acceleration (m/s²).
WHEEL_TRACK, MAX_WHEEL_SPEED, MAX_WHEEL_ACCEL = 0.075, 1.2, 7.6
#: Speeds (m/s) of robots and balls at most: far past any in the league.
MAX_SPEED = 100.0
#: Waypoints of one obstacle's route at most.
MAX_WAYPOINTS = 1000
#: The obstacles' barrier: the paper's eq. (3), or Ge & Cui's, scaled by ‖q − q_goal‖ⁿ
#: (n = 1 or 2) so that a ball near an obstacle stays the global minimum.
Barrier = Literal["paper", "goal-near-1", "goal-near-2"]
BARRIERS: tuple[str, ...] = get_args(Barrier)


@dataclass(frozen=True)
class Params:
    """Table I: attractive gain ξ, repulsive gain η, influence distance d0, step δ.

    Checked at construction (ξ > 0, η ≥ 0, d0 > 0, δ ≥ 1 µm, each bounded so that
    every product stays finite); a ScenarioError names the key (``params.d0``).
    """

    xi: float = PAPER_XI
    eta: float = PAPER_ETA
    d0: float = PAPER_D0
    delta: float = PAPER_DELTA

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "xi", checks.number(self.xi, "params.xi", gt=0.0, le=MAX_GAIN))
        set_(self, "eta", checks.number(self.eta, "params.eta", ge=0.0, le=MAX_GAIN))
        set_(self, "d0", checks.number(self.d0, "params.d0", gt=0.0, le=MAX_LENGTH))
        set_(self, "delta", checks.number(self.delta, "params.delta", ge=MIN_STEP,
                                          le=MAX_LENGTH))


@dataclass(frozen=True)
class WallParams:
    """Repulsion from the field's walls (eq. (3) with the wall as the obstacle)."""

    eta: float = PAPER_ETA
    d0: float = PAPER_D0

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "eta", checks.number(self.eta, "field.walls.eta", ge=0.0, le=MAX_GAIN))
        set_(self, "d0", checks.number(self.d0, "field.walls.d0", gt=0.0, le=MAX_LENGTH))


@dataclass(frozen=True)
class SimParams:
    """The closed loop of ``pfnav simulate``: frames a second, the time limit, the
    camera's Gaussian noise on positions (m, standard deviation) and its delay (frames)."""

    rate_hz: float = 60.0
    time_limit_s: float = 20.0
    noise_m: float = 0.0
    delay_ticks: int = 0

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "rate_hz", checks.number(self.rate_hz, "sim.rate_hz",
                                            ge=limits.MIN_SIM_RATE_HZ,
                                            le=limits.MAX_SIM_RATE_HZ))
        set_(self, "time_limit_s", checks.number(self.time_limit_s, "sim.time_limit_s",
                                                 gt=0.0, le=limits.MAX_SIM_SECONDS))
        set_(self, "noise_m", checks.number(self.noise_m, "sim.noise_m", ge=0.0, le=1.0))
        set_(self, "delay_ticks", checks.integer(self.delay_ticks, "sim.delay_ticks", ge=0,
                                                 le=600))


@dataclass(frozen=True)
class Scenario:
    """A planning problem. ``start`` is (x, y, θ) in metres and radians, ``goal`` (x, y).

    Checked at construction, as a file is (``scenarios/schema.py`` checks a file's
    structure, these checks its values): a ScenarioError names the source, the key and
    what is allowed, so a scenario built or ``replace``-d in Python cannot hold a value
    a file could not (a ``distance`` of ``"centre"``, a NaN start). Where the start and
    the ball lie (inside the field, clear of the obstacles) is checked by
    ``schema.check_placement``, which the loaders and the generators call.
    """

    start: tuple[float, float, float]
    goal: tuple[float, float]
    obstacles: tuple[Obstacle, ...] = ()
    params: Params = field(default_factory=Params)
    field_size: tuple[float, float] = FIELD_SIZE
    walls: WallParams | None = None
    distance: Distance = "center"
    robot_size: float = ROBOT_SIZE
    max_steps: int = DEFAULT_MAX_STEPS
    goal_tolerance: float | None = None
    method: str = "paper"
    seed: int = 0
    name: str = "scenario"
    description: str = ""
    source: str | None = None
    #: The robot in motion (``pfnav simulate``, the Navigator); the planner ignores them.
    wheel_track: float = WHEEL_TRACK
    max_speed: float = MAX_WHEEL_SPEED
    max_accel: float = MAX_WHEEL_ACCEL
    #: Each obstacle's velocity (m/s), or () when they all stand still.
    obstacle_velocities: tuple[tuple[float, float], ...] = ()
    #: Each obstacle's route, or () when none has one: the points it drives through, in a
    #: loop back to where it started, at its speed (m/s); ((), 0.0) for one without.
    obstacle_routes: tuple[tuple[tuple[tuple[float, float], ...], float], ...] = ()
    goal_velocity: tuple[float, float] | None = None
    #: The ball's rolling friction: its speed drops by this much a second (m/s²).
    goal_deceleration: float = 0.0
    sim: SimParams = field(default_factory=SimParams)
    barrier: Barrier = "paper"
    #: The direction (radians) the robot should move in when it meets the ball, or None.
    approach: float | None = None
    #: The Navigator's settings a file's ``navigator:`` section gives, as (group, setting,
    #: value) triples; ``pfnav simulate`` checks them as its groups (``robot/settings.py``).
    navigator: tuple[tuple[str, str, object], ...] = ()

    def __post_init__(self):
        src = self.source
        set_ = object.__setattr__
        set_(self, "start", checks.point(self.start, "start", 3, source=src))
        set_(self, "goal", checks.point(self.goal, "goal", 2, source=src))
        obstacles = tuple(self.obstacles)
        limits.check_obstacle_count(len(obstacles), src)
        for k, o in enumerate(obstacles):
            if not isinstance(o, Obstacle):
                raise ScenarioError(f"expected an Obstacle (got {type(o).__name__})",
                                    source=src, key=f"obstacles.{k}")
        set_(self, "obstacles", obstacles)
        if not isinstance(self.params, Params):
            raise ScenarioError(f"expected Params (got {type(self.params).__name__})",
                                source=src, key="params")
        size = checks.point(self.field_size, "field.size", 2, source=src)
        for k, v in enumerate(size):
            checks.number(v, f"field.size.{k}", gt=0.0, le=MAX_LENGTH, source=src)
        set_(self, "field_size", size)
        if self.walls is not None and not isinstance(self.walls, WallParams):
            raise ScenarioError(f"expected WallParams or None (got {type(self.walls).__name__})",
                                source=src, key="field.walls")
        checks.one_of(self.distance, DISTANCES, "distance", source=src)
        set_(self, "robot_size", checks.number(self.robot_size, "robot.size", gt=0.0,
                                               le=MAX_LENGTH, source=src))
        set_(self, "max_steps", checks.integer(self.max_steps, "max_steps", ge=1,
                                               le=MAX_STEPS_LIMIT, source=src))
        if self.goal_tolerance is not None:
            set_(self, "goal_tolerance", checks.number(self.goal_tolerance, "goal_tolerance",
                                                       gt=0.0, le=MAX_LENGTH, source=src))
        if not checks.text(self.method, "method", source=src):
            raise ScenarioError("input should be a method's name (got '')", source=src,
                                key="method")
        set_(self, "seed", checks.integer(self.seed, "seed", ge=0, source=src))
        checks.text(self.name, "name", source=src)
        checks.text(self.description, "description", source=src)
        for key in ("wheel_track", "max_speed", "max_accel"):
            set_(self, key, checks.number(getattr(self, key), f"robot.{key}", gt=0.0,
                                          le=MAX_LENGTH, source=src))
        velocities = tuple(self.obstacle_velocities)
        if velocities and len(velocities) != len(obstacles):
            raise ScenarioError(f"{len(velocities)} velocities for {len(obstacles)} obstacles",
                                source=src, key="obstacles")
        set_(self, "obstacle_velocities", tuple(
            checks.point(v, f"obstacles.{k}.velocity", 2, bound=MAX_SPEED, source=src)
            for k, v in enumerate(velocities)))
        routes = tuple(self.obstacle_routes)
        if routes and len(routes) != len(obstacles):
            raise ScenarioError(f"{len(routes)} routes for {len(obstacles)} obstacles",
                                source=src, key="obstacles")
        checked: list = []
        for k, (raw_points, speed) in enumerate(routes):
            points: tuple = tuple(checks.point(p, f"obstacles.{k}.waypoints.{j}", 2, source=src)
                                  for j, p in enumerate(raw_points))
            if len(points) > MAX_WAYPOINTS:
                raise ScenarioError(f"{len(points)} waypoints; at most {MAX_WAYPOINTS}",
                                    source=src, key=f"obstacles.{k}.waypoints")
            speed = checks.number(speed, f"obstacles.{k}.speed", ge=0.0, le=MAX_SPEED,
                                  source=src)
            if points and not speed > 0.0:
                raise ScenarioError("a route needs a speed above 0 (m/s)", source=src,
                                    key=f"obstacles.{k}.speed")
            if points and velocities and any(velocities[k]):
                raise ScenarioError("give a velocity or waypoints, not both", source=src,
                                    key=f"obstacles.{k}")
            checked.append((points, speed))
        set_(self, "obstacle_routes", tuple(checked))
        if self.goal_velocity is not None:
            set_(self, "goal_velocity", checks.point(self.goal_velocity, "goal_velocity", 2,
                                                     bound=MAX_SPEED, source=src))
        set_(self, "goal_deceleration", checks.number(self.goal_deceleration,
                                                      "goal_deceleration", ge=0.0,
                                                      le=MAX_LENGTH, source=src))
        checks.one_of(self.barrier, BARRIERS, "barrier", source=src)
        if self.approach is not None:
            set_(self, "approach", checks.number(self.approach, "approach_deg",
                                                 ge=-checks.MAX_COORDINATE,
                                                 le=checks.MAX_COORDINATE, source=src))
        if not isinstance(self.sim, SimParams):
            raise ScenarioError(f"expected SimParams (got {type(self.sim).__name__})",
                                source=src, key="sim")
        set_(self, "navigator", _settings(self.navigator, src))

    @property
    def tolerance(self) -> float:
        """How close to the goal counts as reached: ``goal_tolerance``, by default δ."""
        return self.params.delta if self.goal_tolerance is None else self.goal_tolerance

    @property
    def robot_reach(self) -> float:
        """Radius of the disc that holds the robot's footprint at any heading."""
        return 0.5 * self.robot_size * math.sqrt(2.0)

    def obstacle_arrays(self) -> ObstacleArrays:
        """The obstacles as arrays."""
        return ObstacleArrays.from_obstacles(self.obstacles)

    def _goal(self, goal=None) -> tuple[float, float]:
        """``goal`` as (x, y), by default the scenario's."""
        x, y = self.goal if goal is None else goal
        return float(x), float(y)

    def attraction(self, goal=None) -> Field:
        """The attractive valley, eq. (2), toward ``goal`` (by default the scenario's)."""
        return Attractive(self._goal(goal), self.params.xi)

    def repulsion(self, goal=None) -> Field | None:
        """Every barrier, eq. (3)–(4): the obstacles' (the paper's, or Ge & Cui's scaled
        to vanish at ``goal``, the scenario's by default) and, when asked, the walls'."""
        p = self.params
        offset = self.robot_reach if self.distance == "body" else 0.0
        terms: list[Field] = []
        if self.obstacles and self.barrier == "paper":
            terms.append(Repulsive(self.obstacle_arrays(), p.eta, p.d0, self.distance, offset))
        elif self.obstacles:
            terms.append(GoalNearRepulsive(
                self.obstacle_arrays(), self._goal(goal), p.eta,
                p.d0, int(self.barrier[-1]), self.distance, offset))
        if self.walls is not None:
            terms.append(Walls(self.field_size, self.walls.eta, self.walls.d0, offset))
        if not terms:
            return None
        return terms[0] if len(terms) == 1 else Sum(tuple(terms))

    def potential(self, goal=None) -> Field:
        """The total potential, eq. (1): U = U_at + U_rep."""
        repulsion = self.repulsion(goal)
        attraction = self.attraction(goal)
        return attraction if repulsion is None else attraction + repulsion

    def world(self) -> World:
        """What collides with what: the field, the obstacles, the robot."""
        return World(self.field_size, self.obstacle_arrays(), self.robot_size)

    def replace(self, **changes) -> Scenario:
        """A copy with some fields changed, checked again."""
        return replace(self, **changes)

    def to_mapping(self) -> dict:
        """The scenario as the keys of a scenario file (degrees for angles)."""
        out: dict = {
            "name": self.name,
            "description": self.description,
            "start": [self.start[0], self.start[1], to_degrees(self.start[2])],
            "goal": list(self.goal),
            "obstacles": [_obstacle_mapping(o, v, r) for o, v, r in
                          zip(self.obstacles, self.obstacle_velocities or
                              [None] * len(self.obstacles),
                              self.obstacle_routes or [None] * len(self.obstacles))],
            "params": {"xi": self.params.xi, "eta": self.params.eta,
                       "d0": self.params.d0, "delta": self.params.delta},
            "field": {"size": list(self.field_size),
                      "walls": False if self.walls is None
                      else {"eta": self.walls.eta, "d0": self.walls.d0}},
            "distance": self.distance,
            "robot": {"size": self.robot_size, "wheel_track": self.wheel_track,
                      "max_speed": self.max_speed, "max_accel": self.max_accel},
            "max_steps": self.max_steps,
            "goal_tolerance": self.goal_tolerance,  # null: δ
            "method": self.method,
            "seed": self.seed,
            "barrier": self.barrier,
            "approach_deg": None if self.approach is None else to_degrees(self.approach),
            "goal_velocity": None if self.goal_velocity is None else list(self.goal_velocity),
            "goal_deceleration": self.goal_deceleration,
            "sim": {"rate_hz": self.sim.rate_hz, "time_limit_s": self.sim.time_limit_s,
                    "noise_m": self.sim.noise_m, "delay_ticks": self.sim.delay_ticks},
        }
        section: dict = {}  # the Navigator's settings the scenario changes
        for group, name, value in self.navigator:
            section.setdefault(group, {})[name] = value
        out["navigator"] = section
        return out


def _settings(triples, source: str | None) -> tuple[tuple[str, str, object], ...]:
    """The ``navigator`` triples checked for shape (names, and a value a file can hold);
    their names and values are the Navigator's groups' to check."""
    out = []
    for item in tuple(triples):
        if not (isinstance(item, tuple) and len(item) == 3 and isinstance(item[0], str)
                and isinstance(item[1], str)):
            raise ScenarioError(f"expected (group, setting, value) (got {checks.show(item)})",
                                source=source, key="navigator")
        group, name, value = item
        if value is not None and not isinstance(value, (bool, int, float, str)):
            raise ScenarioError(f"expected a number, true or false, a name or null (got "
                                f"{checks.show(value)})", source=source,
                                key=f"navigator.{group}.{name}")
        out.append((group, name, value))
    return tuple(out)


def _obstacle_mapping(o: Obstacle, velocity=None, route=None) -> dict | list:
    moving = velocity is not None and (velocity[0] or velocity[1])
    routed = route is not None and len(route[0]) > 0
    if o.shape == "point" and not moving and not routed:
        return [o.center[0], o.center[1]]
    out: dict = {"center": list(o.center), "shape": o.shape, "size": o.size}
    if o.shape == "square" and o.angle:
        out["angle_deg"] = to_degrees(o.angle)
    if moving:
        out["velocity"] = list(velocity)
    if routed:
        out["waypoints"] = [list(p) for p in route[0]]
        out["speed"] = route[1]
    return out
