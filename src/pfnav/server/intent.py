"""What each robot means to do, for the viewer: the intent in the match's state messages,
the picked robot's field and dynamic window, and the registered strategies with their
settings.

- :func:`intent_of`: per robot (in the order of the state's ``"robots"``, in the field's
  frame), its ``role``, its intermediate ``goal`` (x, y), the ``approach`` direction
  (rad) it is to meet the ball along, the ``command`` its team sent (wheels, m/s), the
  ``direction`` (rad) its Navigator chose and its ``velocity`` (vx, vy). Read once a
  message from what the strategies keep anyway (``Navigator.aim``, ``Roles.ahead`` and
  ``Roles.where``, ``Univector.seen``, ``aimed``, ``covering``): nothing is computed per
  tick for it.
- :func:`field_job` (``POST /api/intent/field``): for one robot of a state the page holds
  (live or scrubbed back), U on a grid with the other five robots as its obstacles, the
  force directions, and the 49 wheel pairs its dynamic window tries, each rolled out as
  the window rolls them (safe, a soft contact, vetoed), in a worker within the time
  budget.
- :func:`listing` (``GET /api/strategies``): the registered strategies, each with its
  description and its settings, their defaults and the ranges the strategy's own checks
  allow (found by asking them, once).
"""

from __future__ import annotations

import inspect
import math
import re
from typing import Annotated, Any

import numpy as np
from fastapi import FastAPI
from pydantic import BaseModel, Field

from pfnav.errors import PfnavError, cut
from pfnav.fields import Attractive, Repulsive
from pfnav.fields.grid import Grid
from pfnav.geometry import ObstacleArrays
from pfnav.planners import window_slots as slot
from pfnav.planners.window_core import HARD, SOFT, rollout
from pfnav.report import finite
from pfnav.robot.approach import BALL_RADIUS
from pfnav.robot.drive import DiffDrive
from pfnav.robot.safety import LEVELS, Window
from pfnav.robot.settings import Potential
from pfnav.soccer import assign, attack, keeper
from pfnav.soccer.field import LENGTH, WIDTH
from pfnav.soccer.roles import Roles
from pfnav.soccer.strategy import STRATEGIES, Chaser
from pfnav.soccer.univector import Univector
from pfnav.units import wrap

__all__ = ["FieldAsk", "add_routes", "field_job", "intent_of", "listing"]

#: A coordinate (m) or a speed (m/s) a field request may carry, at most (either sign).
MAX_COORD = 10.0
#: The heat map's cells along x and y by default (the Plan view's 75 × 65 on its field).
GRID = (75, 65)
#: The window's verdicts by name (``window_core``'s NONE, SOFT, HARD).
VERDICTS = {0: "safe", SOFT: "soft", HARD: "vetoed"}
_NO_INTENT: dict[str, Any] = {"role": None, "goal": None, "approach": None, "direction": None}


def _angle(x: float, y: float) -> float | None:
    """The direction of (x, y), or None for a zero vector."""
    return math.atan2(y, x) if (x or y) else None


def _roles_intents(team: Roles) -> list[dict]:
    """The ``pfnav`` team's three, in its own view: the role; the goal and approach its
    Navigator stepped to on the frame it played, and the direction it chose; where no
    Navigator stepped (the keeper on its line, a charge, a set play), the role's place
    (the attacker's: the ball, met along the aim)."""
    frame = getattr(team, "ahead", None)
    if frame is None:
        return [dict(_NO_INTENT) for _ in range(3)]
    out = []
    for k in range(3):
        role = team.roles[k]
        got: dict[str, Any] = {"role": assign.ROLES[role], "direction": None}
        aim = None
        for nav in (team.navigators[k], team.runners[k]):
            if nav.aim is not None and nav.aim[0] is frame.own[k]:  # stepped on this frame
                aim = nav.aim
        if aim is not None:
            got.update(goal=(aim[1], aim[2]), approach=aim[3], direction=_angle(aim[4], aim[5]))
        elif role == assign.ATTACKER:
            ux, uy = attack.aim(team.robot, *frame.ball)
            got.update(goal=frame.ball, approach=math.atan2(uy, ux))
        else:
            got.update(goal=team.where[role], approach=None)
        out.append(got)
    return out


def _univector_intents(team: Univector) -> list[dict]:
    """The ``univector`` team's three: robot 0 the goalkeeper at its place on its line,
    the attacker at its target beyond the ball along its approach, the other the
    midfielder at its place (no Navigator: no direction)."""
    frame = team.seen
    if frame is None:
        return [dict(_NO_INTENT) for _ in range(3)]
    out = [dict(_NO_INTENT, role="midfielder", goal=team.covering) for _ in range(3)]
    out[0] = dict(_NO_INTENT, role="goalkeeper",
                  goal=(keeper.KEEPER_X, keeper.place_y(team.robot, frame)))
    if team.aimed is not None:
        tx, ty, a = team.aimed
        out[team.attacker] = dict(_NO_INTENT, role="attacker", goal=(tx, ty), approach=a)
    else:
        out[team.attacker] = dict(_NO_INTENT, role="attacker")
    return out


def _team_intents(team, ball) -> list[dict]:
    """A team's three intents in its own view (``ball`` the ball there): what its
    strategy keeps; a chaser's goal is the ball; any other strategy's, nothing."""
    if isinstance(team, Roles):
        return _roles_intents(team)
    if isinstance(team, Univector):
        return _univector_intents(team)
    if isinstance(team, Chaser):
        return [dict(_NO_INTENT, goal=ball) for _ in range(3)]
    return [dict(_NO_INTENT) for _ in range(3)]


def intent_of(game) -> list[dict]:
    """The six robots' intents (see the module), in the field's frame: a team on the
    right plays in its view turned half round, and is turned back here."""
    out: list[dict] = []
    velocities = game.physics.velocities()
    for side in (0, 1):
        left = side == game.left_team
        ball = game.ball if left else (LENGTH - game.ball[0], WIDTH - game.ball[1])
        for j, got in enumerate(_team_intents(game.teams[side], ball)):
            goal, approach, direction = got["goal"], got["approach"], got["direction"]
            if not left:
                goal = None if goal is None else (LENGTH - goal[0], WIDTH - goal[1])
                approach = None if approach is None else wrap(approach + math.pi)
                direction = None if direction is None else wrap(direction + math.pi)
            k = 3 * side + j
            out.append({"role": got["role"],
                        "goal": None if goal is None else [float(goal[0]), float(goal[1])],
                        "approach": approach, "command": list(game.commands[k]),
                        "direction": direction, "velocity": list(velocities[k][:2])})
    return out


# -- the picked robot's field and window -------------------------------------------------

Coord = Annotated[float, Field(ge=-MAX_COORD, le=MAX_COORD, allow_inf_nan=False)]
Pair = Annotated[list[Coord], Field(min_length=2, max_length=2)]
Pose = Annotated[list[Coord], Field(min_length=3, max_length=3)]


class FieldAsk(BaseModel):
    """One robot of one state (the page's, live or scrubbed back): the six robots' poses
    and velocities, the ball, which robot, its goal and approach and the wheels it had;
    the grid to sample U on."""

    robots: list[Pose] = Field(min_length=6, max_length=6, description="The six poses "
                               "(x, y, θ): the state's ``robots``.")
    velocities: list[Pair] = Field(min_length=6, max_length=6, description="The six "
                                   "velocities (vx, vy): the intents' ``velocity``.")
    ball: Pair = Field(description="The ball (x, y).")
    ball_velocity: Pair = Field(default=[0.0, 0.0], description="The ball's velocity "
                                "(vx, vy): the state's ``ball_velocity``.")
    robot: int = Field(ge=0, le=5, description="Which robot (0–2 blue, 3–5 yellow).")
    goal: Pair | None = Field(default=None, description="Its goal (default: the ball).")
    approach: Annotated[float, Field(ge=-MAX_COORD, le=MAX_COORD, allow_inf_nan=False)] \
        | None = Field(default=None, description="Its approach (rad), if any.")
    command: Pair = Field(default=[0.0, 0.0], description="Its wheels (m/s): the window's "
                          "rollouts start from them.")
    nx: int = Field(default=GRID[0], ge=2, le=120, description="Cells along x.")
    ny: int = Field(default=GRID[1], ge=2, le=120, description="Cells along y.")


def field_job(ask: dict) -> dict:
    """``POST /api/intent/field``'s answer for a checked :class:`FieldAsk`'s mapping: U
    (the paper's, the Navigator's gains: ``Potential``'s defaults, which ``pfnav``'s
    Navigators use) toward the goal among the other five robots' centres, clipped at
    1.25 × the valley's highest corner as the Plan view's; the unit force directions; and
    the window's 49 pairs (``safety.LEVELS``² of the top speed), each rolled out from the
    robot's wheels among the others at their velocities (``window_core.rollout``, as the
    Navigator's window rolls them): its wheels, its verdict (safe, soft, vetoed), the time
    of its contact and its end point; and the wheels it had, rolled out the same way."""
    ask = FieldAsk.model_validate(ask).model_dump()  # the route's checks, for any caller
    k = ask["robot"]
    x, y, theta = ask["robots"][k]
    goal = ask["goal"] if ask["goal"] is not None else ask["ball"]
    others = np.array([p[:2] for j, p in enumerate(ask["robots"]) if j != k], dtype=float)
    speeds = np.array([v for j, v in enumerate(ask["velocities"]) if j != k], dtype=float)
    p = Potential()
    points = ObstacleArrays(others, np.zeros(5, dtype=np.int64), np.zeros(5), np.ones(5),
                            np.zeros(5))
    attraction = Attractive((float(goal[0]), float(goal[1])), p.xi)
    field = attraction + Repulsive(points, p.eta, p.d0, "center", 0.0)
    nx, ny = ask["nx"], ask["ny"]
    grid = Grid((np.arange(nx) + 0.5) * LENGTH / nx, (np.arange(ny) + 0.5) * WIDTH / ny)
    corners = np.array([[0, 0], [LENGTH, 0], [0, WIDTH], [LENGTH, WIDTH]], dtype=float)
    ceiling = 1.25 * float(attraction.value(corners).max())
    with np.errstate(all="ignore"):
        u = np.minimum(np.nan_to_num(grid.values(field), nan=ceiling, posinf=ceiling),
                       ceiling)
        f = np.nan_to_num(grid.forces(field))
    norm = np.hypot(f[..., 0], f[..., 1])
    norm[norm == 0] = 1.0
    robot = DiffDrive()
    window = Window(robot, (LENGTH, WIDTH), engine="reference")
    params = window.params
    reach = params[slot.REACH]  # farther on either axis: no contact within the horizon
    near = [j for j in range(5) if abs(others[j, 0] - x) < reach and abs(others[j, 1] - y)
            < reach]
    meet = ask["approach"] is None
    bx, by = ask["ball"]
    bvx, bvy = ask["ball_velocity"]
    ball = (bx, by, bvx, bvy, robot.half + BALL_RADIUS if meet
            else robot.reach + BALL_RADIUS + window.margin, 1.0 if meet else 0.0)
    left, right = ask["command"]

    def rolled(gl: float, gr: float) -> list:
        t, kind, _, ex, ey = rollout(x, y, theta, left, right, gl, gr, others[near],
                                     speeds[near], len(near), params, ball)
        return [gl, gr, VERDICTS[kind], t, ex, ey]

    pairs = [rolled(a * robot.max_speed, b * robot.max_speed) for a in LEVELS for b in LEVELS]
    return finite({"robot": k, "x": grid.x.tolist(), "y": grid.y.tolist(), "ceiling": ceiling,
                   "u": u.tolist(), "fx": (f[..., 0] / norm).round(4).tolist(),
                   "fy": (f[..., 1] / norm).round(4).tolist(),
                   "window": {"pairs": pairs, "had": rolled(left, right)}})


# -- the registered strategies -----------------------------------------------------------

_BOUND = re.compile(r"(greater|less) than (or equal to )?(-?[0-9.]+)")
_listing: list[dict] | None = None


def _range(cls, name: str) -> tuple[float | None, float | None]:
    """The range the strategy's own check allows for setting ``name``: made with a value
    far below, then far above, its refusal says the bound (``checks.number``'s words)."""
    bounds: list[float | None] = [None, None]
    for i, probe in enumerate((-1e300, 1e300)):
        try:
            cls(rate_hz=60.0, robot=None, **{name: probe})
        except PfnavError as exc:
            found = _BOUND.search(exc.message) if exc.key == name else None
            if found:
                bounds[i] = float(found.group(3))
        except Exception:  # noqa: BLE001 - a setting it refuses otherwise: no range known
            pass
    return bounds[0], bounds[1]


def _described(name: str, cls) -> dict:
    """One strategy: its name, the first paragraph of its docstring, its settings."""
    doc = inspect.getdoc(cls) or ""
    settings = []
    for p in inspect.signature(cls).parameters.values():
        if p.name in ("rate_hz", "robot") or p.default is inspect.Parameter.empty:
            continue
        if isinstance(p.default, bool):
            settings.append({"name": p.name, "kind": "switch", "default": int(p.default),
                             "min": 0, "max": 1})
            continue
        lo, hi = _range(cls, p.name)
        settings.append({"name": p.name, "kind": "number", "default": float(p.default),
                         "min": lo, "max": hi})
    return {"name": name, "description": " ".join(doc.split("\n\n")[0].split()),
            "settings": settings}


def listing() -> list[dict]:
    """The registered strategies (``strategy.STRATEGIES``), each described (made once)."""
    global _listing
    if _listing is None:
        _listing = [_described(name, STRATEGIES[name]) for name in sorted(STRATEGIES)]
    return _listing


class TeamsBody(BaseModel):
    """A match's two teams (registered names with ``[key=number,...]``), seed, length and
    periods (1 or 2)."""

    blue: str = Field(default="pfnav", max_length=500)
    yellow: str = Field(default="chaser", max_length=500)
    seed: str = Field(default="0", max_length=40)
    seconds: str = Field(default="60", max_length=40)
    periods: str = Field(default="1", max_length=40)


def add_routes(app: FastAPI, work, config_of, bad_input) -> None:
    """``GET /api/strategies``, ``POST /api/teams`` (a match's teams checked as the match
    socket checks them: ``config_of``) and ``POST /api/intent/field`` (in ``work``, the
    pool) on ``app``; a refusal raises ``bad_input`` (a 422)."""

    @app.get("/api/strategies")
    def strategies() -> list[dict]:
        """The registered strategies: name, description, and each setting's name, kind
        (number or switch), default and allowed range (null: unbounded)."""
        return listing()

    @app.post("/api/teams")
    def teams(body: TeamsBody) -> dict:
        """A match's teams, seed, length and periods checked as ``/ws/match`` checks its query: a
        422 naming the key (``blue: 'pfnav[far=99]': far: ...``) or the match's settings."""
        try:
            c = config_of(body.model_dump())
        except (PfnavError, ValueError) as exc:
            raise bad_input(cut(str(exc), 300)) from None
        return {"blue": c.blue, "yellow": c.yellow, "seed": c.seed, "seconds": c.seconds,
                "periods": c.periods}

    @app.post("/api/intent/field")
    def intent_field(body: FieldAsk) -> dict:
        """One robot's field and dynamic window at a state (``field_job``), in a worker
        within the server's time budget."""
        return work.run(field_job, body.model_dump())
