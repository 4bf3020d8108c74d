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
- ``WS /ws/match``: a live match, played a few ticks at a time as the page asks; each
  state carries each robot's intent (``intent``).
- ``GET /api/strategies``, ``POST /api/teams``, ``POST /api/intent/field``: the registered
  strategies and their settings, a match's teams checked, a picked robot's field and
  dynamic window at a state (``intent``).

Every request's work is bounded (``LIMITS``): robots, steps, grid cells, match length and
ticks a message; a body of at most 1 MiB (``guard``); a plan, a field or a run within a
time budget, in a worker process (``work``); at most 4 live matches, their ticks played in
a worker thread. Bad or over-bound input is a 422 with a message naming the key (never the
input echoed back); nothing reads or writes a file on the server (a scenario comes as a
mapping, never a path). Only the Host and Origin of the address it listens on are
answered (``guard``), and a match's strategies are registered names only: no request
makes the server import or call code of its choosing.
"""

from __future__ import annotations

import json
import threading
from collections.abc import Mapping
from importlib import resources
from typing import Any

import anyio
import yaml
from fastapi import FastAPI, WebSocket, WebSocketDisconnect
from fastapi.exceptions import RequestValidationError
from fastapi.responses import HTMLResponse, JSONResponse, Response
from pydantic import BaseModel, Field
from starlette.concurrency import run_in_threadpool

from pfnav.errors import PfnavError, cut
from pfnav.planners.registry import METHODS
from pfnav.report import finite
from pfnav.scenarios.builtin import BUILTINS
from pfnav.scenarios.io import load_scenario, read_text
from pfnav.server import intent
from pfnav.server import work as jobs
from pfnav.server.guard import Guard
from pfnav.server.intent import intent_of
from pfnav.server.work import LIMITS, BadInput, Busy, Pool, scenario_of
from pfnav.soccer.match import Game, MatchConfig
from pfnav.soccer.teams import make

__all__ = ["LIMITS", "BadInput", "app", "create_app", "scenario_of"]
ASSETS = {"app.js": "text/javascript", "intent.js": "text/javascript", "style.css": "text/css"}
#: A WebSocket message's text at most (characters): ``{"ticks": 240}`` is 14.
MAX_MESSAGE = 1024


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


class Refused(Exception):
    """A WebSocket message the match does not take: an error message, then a close with
    ``code``."""

    def __init__(self, message: str, code: int = 1008):
        super().__init__(message)
        self.code = code


def ticks_asked(message: Mapping[str, Any]) -> int:
    """The ticks a WebSocket message asks for: ``{"ticks": k}``, k a whole number from 0
    (at most 240 are played a message); anything else is Refused."""
    if message.get("type") == "websocket.disconnect":
        raise WebSocketDisconnect(message.get("code", 1000))
    text = message.get("text")
    if text is None:
        raise Refused("expected a text message {\"ticks\": k} (got a binary one)", 1003)
    if len(text) > MAX_MESSAGE:
        raise Refused(f"expected {{\"ticks\": k}}, at most {MAX_MESSAGE} characters")

    def no_constant(name: str):
        raise ValueError(f"{name} is not a number here")

    try:
        data = json.loads(text, parse_constant=no_constant)
    except (ValueError, RecursionError) as exc:
        raise Refused(f"expected JSON {{\"ticks\": k}} ({cut(str(exc))})") from None
    if not isinstance(data, dict) or set(data) - {"ticks"}:
        raise Refused("expected {\"ticks\": k}, an object with that key only")
    k = data.get("ticks", 1)
    if isinstance(k, bool) or not isinstance(k, int) or not 0 <= k <= 10**6:
        raise Refused("ticks: expected a whole number from 0 (at most "
                      f"{LIMITS['ticks_per_message']} are played a message)")
    return min(k, LIMITS["ticks_per_message"])


def _match_config(q) -> MatchConfig:
    """The match a WebSocket's query asks for, both strategies checked as registered
    names before the Game is built (nothing is imported: ``module:Class`` is refused)."""
    seconds = float(q.get("seconds", "60"))
    if not 0 < seconds <= LIMITS["match_seconds"]:
        raise PfnavError(f"seconds: at most {LIMITS['match_seconds']:g}")
    seed = q.get("seed", "0")
    if len(seed) > 20:
        raise PfnavError("seed: expected a whole number from 0 to 2**63 - 1")
    config = MatchConfig(seconds=seconds, seed=int(seed), blue=q.get("blue", "pfnav"),
                         yellow=q.get("yellow", "chaser"))
    make(config.blue, config.rate_hz, option="blue", allow_import=False)
    make(config.yellow, config.rate_hz, option="yellow", allow_import=False)
    return config


def _play(game: Game, k: int, lock: threading.Lock) -> dict:
    """``k`` more ticks (at most to the end), played holding ``lock``, and the state after
    them."""
    with lock:
        for _ in range(max(0, min(k, game.config.ticks - game.ticks))):
            game.settle(game.tick())
    roles = getattr(game.teams[0], "roles", None)
    state = {
        "t": game.ticks * game.dt, "robots": [list(p) for p in game.poses],
        "ball": list(game.ball), "score": list(game.score),
        "roles": list(roles) if roles is not None else None,
        "over": game.ticks >= game.config.ticks}
    state["intent"] = intent_of(game)
    return finite(state)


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
    live = {"matches": 0}
    # One match's ticks at a time: they hold the GIL (pure Python), so more threads would
    # play no faster and would keep the event loop waiting longer for it.
    ticking = threading.Lock()
    app.state.pool, app.state.live = work, live
    app.add_middleware(Guard, host=host, port=port, max_body=LIMITS["body_bytes"])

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
            raise BadInput(f"unknown built-in '{cut(name)}'; allowed: {', '.join(BUILTINS)}")
        return load_scenario(name).to_mapping()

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

    intent.add_routes(app, work, _match_config, BadInput)

    @app.websocket("/ws/match")
    async def match_socket(ws: WebSocket) -> None:
        """A live match: the page sends ``{"ticks": k}`` (at most 240 a message) and gets
        the state after them; ``seed``, ``blue``, ``yellow`` (registered strategies
        only), ``seconds`` in the query. At most a few at once; the ticks are played in
        a worker thread, so that the event loop keeps answering."""
        await ws.accept()
        if live["matches"] >= most:
            await ws.send_json({"error": f"at most {most} live matches at once on this "
                                "server; try again when one ends"})
            await ws.close(code=1013)
            return
        live["matches"] += 1  # no await since the check: no other match got in between
        try:
            await _match(ws)
        finally:
            live["matches"] -= 1

    async def _match(ws: WebSocket) -> None:
        try:
            config = _match_config(ws.query_params)
            game = await run_in_threadpool(Game, config)
        except (PfnavError, ValueError) as exc:
            await ws.send_json({"error": cut(str(exc), 300)})
            await ws.close(code=1008)
            return
        try:
            while True:
                with anyio.move_on_after(idle) as waited:
                    message = await ws.receive()
                if waited.cancelled_caught:
                    raise Refused(f"no message for {idle:g} s: the match is closed", 1001)
                k = ticks_asked(message)
                state = await anyio.to_thread.run_sync(_play, game, k, ticking)
                await ws.send_json(state)
                if state["over"]:
                    await ws.close(code=1000)
                    return
        except WebSocketDisconnect:
            return
        except Refused as exc:
            await ws.send_json({"error": str(exc)})
            await ws.close(code=exc.code)
        except PfnavError as exc:  # a strategy that failed mid-match
            await ws.send_json({"error": f"the match stopped: {cut(str(exc), 300)}"})
            await ws.close(code=1011)

    return app


#: The app for 127.0.0.1:8000 (``pfnav serve``'s default); on another address or port, make
#: one with ``create_app(host=..., port=...)``: this one answers 400 to any other Host.
app = create_app()
