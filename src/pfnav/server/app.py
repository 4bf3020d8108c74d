"""The viewer's server: the page, and a JSON API described by the OpenAPI document
FastAPI serves (``/openapi.json``, ``/docs``).

- ``GET /api/methods``, ``GET /api/scenarios``, ``GET /api/scenarios/{name}``: the planning
  methods, the built-in scenarios, one as a mapping.
- ``POST /api/plan``: a scenario (a mapping of a file's keys) planned by a method.
- ``POST /api/field``: U on a grid (clipped, as the figures are) and, if asked, the force
  directions.
- ``POST /api/simulate``: the closed loop on the scenario, every tick (``pfnav simulate``).
- ``POST /api/yaml`` / ``POST /api/load``: a scenario to the YAML ``pfnav plan`` reads, and
  such a text back to a mapping (to save and load in the browser; nothing touches the
  server's files).
- ``WS /ws/match``: a live match, played a few ticks at a time as the page asks.

Every request's work is bounded (``LIMITS``): robots, steps, grid cells, match length and
ticks a message. Bad or over-bound input is a 422 with a message naming the key; nothing
reads or writes a file on the server (a scenario comes as a mapping, never a path).
"""

from __future__ import annotations

import math
import time
from importlib import resources
from typing import Any

import numpy as np
import yaml
from fastapi import FastAPI, WebSocket, WebSocketDisconnect
from fastapi.responses import HTMLResponse, JSONResponse, Response
from pydantic import BaseModel, Field

from pfnav.errors import PfnavError
from pfnav.fields.grid import Grid
from pfnav.planners.api import plan
from pfnav.planners.registry import METHODS
from pfnav.robot.simulate import simulate
from pfnav.scenarios.builtin import BUILTINS
from pfnav.scenarios.io import load_scenario, read_text
from pfnav.scenarios.model import Scenario
from pfnav.soccer.match import Game, MatchConfig

LIMITS: dict[str, int] = {"obstacles": 50, "max_steps": 20_000, "grid_cells": 120 * 120,
                          "path_points": 2_000, "match_seconds": 600, "ticks_per_message": 240,
                          "yaml_bytes": 256 * 1024, "rate_hz": 240}
ASSETS = {"app.js": "text/javascript", "style.css": "text/css"}


class ScenarioBody(BaseModel):
    """A scenario: the mapping of a file's keys (as ``pfnav show --json`` prints)."""

    scenario: dict[str, Any] = Field(description="The scenario's keys, as in a file.")


class PlanBody(ScenarioBody):
    """A scenario and the method to plan it with (default: the scenario's)."""

    method: str | None = Field(default=None, description="A planning method's name.")


class FieldBody(ScenarioBody):
    """A scenario, and the grid to sample U on."""

    nx: int = Field(default=60, ge=2, le=120, description="Cells along x.")
    ny: int = Field(default=52, ge=2, le=120, description="Cells along y.")
    forces: bool = Field(default=False, description="Also the force directions.")


class RunBody(ScenarioBody):
    """A scenario to run in closed loop (``pfnav simulate``), for at most 30 s."""

    seconds: float | None = Field(default=None, gt=0.0, le=30.0,
                                  description="The run's time limit (default: the "
                                  "scenario's, at most 30 s).")


class TextBody(BaseModel):
    """A scenario file's text (YAML or JSON)."""

    text: str = Field(max_length=LIMITS["yaml_bytes"], description="The file's text.")


class BadInput(Exception):
    """A request the API refuses: a 422 with this message."""


def scenario_of(mapping: dict) -> Scenario:
    """A checked scenario from a request's mapping, within the server's bounds."""
    try:
        s = load_scenario(dict(mapping))
    except PfnavError as exc:
        raise BadInput(str(exc)) from None
    except (TypeError, ValueError, RecursionError) as exc:  # a mapping no file could hold
        raise BadInput(f"scenario: {type(exc).__name__}: {str(exc)[:200]}") from None
    if len(s.obstacles) > LIMITS["obstacles"]:
        raise BadInput(f"obstacles: at most {LIMITS['obstacles']} here (got "
                       f"{len(s.obstacles)})")
    if s.max_steps > LIMITS["max_steps"]:
        raise BadInput(f"max_steps: at most {LIMITS['max_steps']} here (got {s.max_steps})")
    return s


def json_safe(value):
    """NaN and ±∞ as None, all the way down."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    return value


def _finite(values) -> list:
    """Floats for JSON: NaN and ±∞ as None."""
    return [None if not math.isfinite(v) else v for v in values]


def create_app() -> FastAPI:
    """The viewer's app."""
    app = FastAPI(title="pfnav viewer", version="1",
                  description="Plan, evaluate and watch potential-field navigation.")

    @app.exception_handler(BadInput)
    async def bad_input(request, exc: BadInput):
        return JSONResponse(status_code=422, content={"detail": str(exc)})

    @app.get("/", response_class=HTMLResponse, include_in_schema=False)
    def page() -> str:
        return resources.files("pfnav.server").joinpath("static").joinpath(
            "index.html").read_text("utf-8")

    @app.get("/static/{name}", include_in_schema=False)
    def asset(name: str) -> Response:
        if name not in ASSETS:
            return Response(status_code=404)
        text = resources.files("pfnav.server").joinpath("static").joinpath(name).read_text(
            "utf-8")
        return Response(text, media_type=ASSETS[name])

    @app.get("/api/methods")
    def methods() -> list[dict]:
        """The planning methods."""
        return [{"name": m.name, "description": m.description} for m in METHODS.values()]

    @app.get("/api/scenarios")
    def scenarios() -> list[str]:
        """The built-in scenarios' names."""
        return list(BUILTINS)

    @app.get("/api/scenarios/{name}")
    def scenario(name: str) -> dict:
        """A built-in scenario, every key filled in."""
        if name not in BUILTINS:
            raise BadInput(f"unknown built-in '{name}'; allowed: {', '.join(BUILTINS)}")
        return load_scenario(name).to_mapping()

    @app.post("/api/plan")
    def plan_route(body: PlanBody) -> dict:
        """Plan the scenario: the outcome, its numbers and the path (at most 2,000 poses:
        every k-th, and the last)."""
        s = scenario_of(body.scenario)
        method = body.method or s.method
        if method not in METHODS:
            raise BadInput(f"method: unknown method '{method}'; allowed: "
                           f"{', '.join(METHODS)}")
        started = time.perf_counter()
        try:
            r = plan(s, method=method)
        except PfnavError as exc:
            raise BadInput(str(exc)) from None
        elapsed = time.perf_counter() - started
        path = r.path
        step = max(1, math.ceil(len(path) / LIMITS["path_points"]))
        keep = np.unique(np.r_[np.arange(0, len(path), step), len(path) - 1])
        return {"method": method, "outcome": r.outcome.value, "steps": r.steps,
                "length_m": r.length, "min_clearance_m": r.min_clearance,
                "minimum": None if r.minimum is None else [float(v) for v in r.minimum],
                "path": [_finite([float(p[0]), float(p[1])]) for p in path[keep]],
                "elapsed_ms": 1e3 * elapsed}

    @app.post("/api/field")
    def field_route(body: FieldBody) -> dict:
        """U on an nx × ny grid, clipped at 1.25 × the valley's highest corner (as the
        figures are), and the unit force directions if asked."""
        s = scenario_of(body.scenario)
        if body.nx * body.ny > LIMITS["grid_cells"]:
            raise BadInput(f"nx × ny: at most {LIMITS['grid_cells']} cells")
        length, width = s.field_size
        grid = Grid((np.arange(body.nx) + 0.5) * length / body.nx,
                    (np.arange(body.ny) + 0.5) * width / body.ny)
        field = s.potential()
        corners = np.array([[0, 0], [length, 0], [0, width], [length, width]], dtype=float)
        ceiling = 1.25 * float(s.attraction().value(corners).max())
        with np.errstate(all="ignore"):
            u = np.minimum(np.nan_to_num(grid.values(field), nan=ceiling, posinf=ceiling),
                           ceiling)
            out: dict = {"x": grid.x.tolist(), "y": grid.y.tolist(), "ceiling": ceiling,
                         "u": [_finite(row) for row in u.tolist()]}
            if body.forces:
                f = np.nan_to_num(grid.forces(field))
                norm = np.hypot(f[..., 0], f[..., 1])
                norm[norm == 0] = 1.0
                out["fx"] = (f[..., 0] / norm).round(4).tolist()
                out["fy"] = (f[..., 1] / norm).round(4).tolist()
        return out

    @app.post("/api/simulate")
    def simulate_route(body: RunBody) -> dict:
        """The closed loop (the Navigator at each camera frame), every tick: as
        ``pfnav simulate --json``."""
        s = scenario_of(body.scenario)
        if s.sim.rate_hz > LIMITS["rate_hz"]:
            raise BadInput(f"sim.rate_hz: at most {LIMITS['rate_hz']} here (got "
                           f"{s.sim.rate_hz:g})")
        seconds = min(body.seconds or s.sim.time_limit_s, 30.0)
        try:
            run = simulate(s, seconds=seconds)
        except PfnavError as exc:
            raise BadInput(str(exc)) from None
        out = run.to_dict()
        out["per_tick"] = [{k: v for k, v in tick.items() if k != "wheels"}
                           for tick in out["per_tick"]]
        return json_safe(out)

    @app.post("/api/yaml")
    def to_yaml(body: ScenarioBody) -> dict:
        """The scenario as the YAML ``pfnav plan`` reads, every key filled in."""
        s = scenario_of(body.scenario)
        return {"yaml": yaml.safe_dump(s.to_mapping(), sort_keys=False,
                                       default_flow_style=None)}

    @app.post("/api/load")
    def from_text(body: TextBody) -> dict:
        """A scenario file's text (YAML or JSON) read as ``pfnav plan`` reads a file."""
        try:
            data = read_text(body.text, "<upload>")
        except PfnavError as exc:
            raise BadInput(str(exc)) from None
        if not isinstance(data, dict):
            raise BadInput("<upload>: expected a mapping of a scenario's keys")
        return {"scenario": scenario_of(data).to_mapping()}

    @app.websocket("/ws/match")
    async def match_socket(ws: WebSocket) -> None:
        """A live match: the page sends ``{"ticks": k}`` (at most 240 a message) and gets
        the state after them; ``seed``, ``blue``, ``yellow``, ``seconds`` in the query."""
        await ws.accept()
        q = ws.query_params
        try:
            seconds = float(q.get("seconds", "60"))
            if not 0 < seconds <= LIMITS["match_seconds"]:
                raise PfnavError(f"seconds: at most {LIMITS['match_seconds']:g}")
            game = Game(MatchConfig(seconds=seconds, seed=int(q.get("seed", "0")),
                                    blue=q.get("blue", "pfnav"), yellow=q.get("yellow",
                                                                              "chaser")))
        except (PfnavError, ValueError) as exc:
            await ws.send_json({"error": str(exc)})
            await ws.close(code=1008)
            return
        try:
            while game.ticks < game.config.ticks:
                msg = await ws.receive_json()
                k = msg.get("ticks", 1) if isinstance(msg, dict) else 1
                k = int(k) if isinstance(k, (int, float)) and math.isfinite(k) else 1
                for _ in range(max(0, min(k, LIMITS["ticks_per_message"],
                                          game.config.ticks - game.ticks))):
                    game.settle(game.tick())
                roles = getattr(game.teams[0], "roles", None)
                await ws.send_json({
                    "t": game.ticks * game.dt, "robots": [list(p) for p in game.poses],
                    "ball": list(game.ball), "score": list(game.score),
                    "roles": list(roles) if roles is not None else None,
                    "over": game.ticks >= game.config.ticks})
        except WebSocketDisconnect:
            return

    return app


app = create_app()
