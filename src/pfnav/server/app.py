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
- ``GET /api/pitch``: the league's field (the walls, goals, goal areas, centre circle,
  marks) from ``soccer/field``, the model the physics uses, for every view to draw.
- ``WS /ws/match``: a live match, played a few ticks at a time as the page asks; each state
  message carries the referee's state and the calls since the last one (``live``).
- ``POST /api/record``: a ``pfnav match --record`` file's bytes (or gzipped), read by
  ``pfnav replay``'s reader, answered as state messages to replay and scrub (``live``).
  Each state also carries each robot's intent (``intent``).
- ``GET /api/strategies``, ``POST /api/teams``, ``POST /api/intent/field``: the registered
  strategies and their settings, a match's teams checked, a picked robot's field and
  dynamic window at a state (``intent``).

Every request's work is bounded (``LIMITS``): robots, steps, grid cells, match length and
ticks a message; a body of at most 1 MiB (``guard``), a record's at most 8 MiB sent (a 600 s
match's is 2.4 to 4.5 MB gzipped), 16 MiB unzipped, and one read at a time; a plan, a field
or a run within a time budget, in a worker process (``work``); at most 4 live matches, their
ticks played in a worker thread. Bad or over-bound input is a 422 with a message naming the
key (never the input echoed back); nothing reads or writes a file on the server (a scenario
comes as a mapping, never a path). Only the Host and Origin of the address it listens on are
answered (``guard``), and a match's strategies are registered names only: no request makes
the server import or call code of its choosing.
"""

from __future__ import annotations

from importlib import resources
from typing import Any

import yaml
from fastapi import FastAPI
from fastapi.exceptions import RequestValidationError
from fastapi.responses import HTMLResponse, JSONResponse, Response
from pydantic import BaseModel, Field

from pfnav.errors import PfnavError, cut
from pfnav.planners.registry import METHODS
from pfnav.scenarios.builtin import BUILTINS
from pfnav.scenarios.io import load_scenario, read_text
from pfnav.server import intent
from pfnav.server import work as jobs
from pfnav.server.guard import Guard
from pfnav.server.live import add_live, match_config
from pfnav.server.work import LIMITS, BadInput, Busy, Pool, scenario_of

__all__ = ["LIMITS", "BadInput", "app", "create_app", "scenario_of"]
#: The page's files (``intent.js``: the intent layers; a 404 where it is not there).
ASSETS = {"app.js": "text/javascript", "intent.js": "text/javascript", "style.css": "text/css"}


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


def validation_detail(errors) -> list[dict]:
    """FastAPI's validation errors as messages only: where (each part cut to 80
    characters) and what, never the input (which may be large, or NaN, which JSON cannot
    carry); at most 20."""
    out = []
    for e in list(errors)[:20]:
        loc = [part if isinstance(part, int) else cut(str(part)) for part in e.get("loc", ())]
        out.append({"loc": loc, "msg": cut(str(e.get("msg", "")), 200),
                    "type": cut(str(e.get("type", "")))})
    return out


def create_app(host: str = "127.0.0.1", port: int = 8000, *, pool: Pool | None = None,
               matches: int | None = None, idle_s: float | None = None) -> FastAPI:
    """The viewer's app, served on ``host``:``port`` (the Host and Origin it answers to,
    besides 127.0.0.1, localhost and [::1]); ``pool`` runs its plans, fields and runs
    (two workers, ``LIMITS["work_seconds"]`` a request, by default); at most ``matches``
    live matches at once (``LIMITS["matches"]``), each closed after ``idle_s`` without a
    message (``LIMITS["idle_seconds"]``), so that an idle socket does not keep a place."""
    app = FastAPI(title="pfnav viewer", version="1",
                  description="Plan, evaluate and watch potential-field navigation.")
    work = pool if pool is not None else Pool(LIMITS["workers"], LIMITS["work_seconds"])
    most = LIMITS["matches"] if matches is None else matches
    idle = LIMITS["idle_seconds"] if idle_s is None else idle_s
    app.state.pool, app.state.live = work, {"matches": 0}
    app.add_middleware(Guard, host=host, port=port, max_body=LIMITS["body_bytes"],
                       bodies={"/api/record": LIMITS["record_bytes"]})

    @app.exception_handler(BadInput)
    async def bad_input(request, exc: BadInput):
        return JSONResponse(status_code=422, content={"detail": str(exc)})

    @app.exception_handler(Busy)
    async def busy(request, exc: Busy):
        return JSONResponse(status_code=503, content={"detail": str(exc)})

    @app.exception_handler(RequestValidationError)
    async def invalid(request, exc: RequestValidationError):
        return JSONResponse(status_code=422, content={"detail": validation_detail(
            exc.errors())})

    @app.get("/", response_class=HTMLResponse, include_in_schema=False)
    def page() -> str:
        return resources.files("pfnav.server").joinpath("static").joinpath(
            "index.html").read_text("utf-8")

    @app.get("/static/{name}", include_in_schema=False)
    def asset(name: str) -> Response:
        where = resources.files("pfnav.server").joinpath("static").joinpath(name)
        if name not in ASSETS or not where.is_file():
            return Response(status_code=404)
        text = where.read_text("utf-8")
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
            raise BadInput(f"unknown built-in '{cut(name)}'; allowed: {', '.join(BUILTINS)}")
        return load_scenario(name).to_mapping()

    intent.add_routes(app, work, match_config, BadInput)
    add_live(app, most, idle)

    @app.post("/api/plan")
    def plan_route(body: PlanBody) -> dict:
        """Plan the scenario: the outcome, its numbers and the path (at most 2,000 poses:
        every k-th, and the last)."""
        return work.run(jobs.plan_job, body.scenario, body.method)

    @app.post("/api/field")
    def field_route(body: FieldBody) -> dict:
        """U on an nx × ny grid, clipped at 1.25 × the valley's highest corner (as the
        figures are), and the unit force directions if asked."""
        return work.run(jobs.field_job, body.scenario, body.nx, body.ny, body.forces)

    @app.post("/api/simulate")
    def simulate_route(body: RunBody) -> dict:
        """The closed loop (the Navigator at each camera frame), every tick: as
        ``pfnav simulate --json``."""
        return work.run(jobs.simulate_job, body.scenario, body.seconds)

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

    return app


#: The app for 127.0.0.1:8000 (``pfnav serve``'s default); on another address or port, make
#: one with ``create_app(host=..., port=...)``: this one answers 400 to any other Host.
app = create_app()
