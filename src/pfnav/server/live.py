"""The match view's server side: the league's field as the page draws it, the live match
socket (its state messages, the referee's state and calls among them) and a match record
uploaded to be replayed.

- ``GET /api/pitch``: the field's geometry, from ``soccer/field`` (the numbers the
  physics' walls are built from, ``field.outline()``), so that the page never keeps a copy
  of them: the walls' outline with the corner triangles and the goals' pockets, the goal
  areas, the centre circle, the free-ball and penalty marks, the robot's and the ball's
  sizes, the referee's clocks' limits and how many ticks the page keeps at most.
- ``WS /ws/match``: the page sends ``{"ticks": k}`` and gets the state after them:
  ``t``, ``robots``, ``ball``, ``score``, ``roles``, ``over`` as before, ``ball_velocity``
  (the physics', so that a picked robot's window rolls the ball out as it moves), and
  ``referee`` (the referee's state now) and ``events`` (what it called since the last
  message; see ``docs/viewer.md`` for their keys). Every tick played is the Game's: the
  calls are read off what ``Game.settle`` already keeps (``goals``, ``fouls``,
  ``last_restart``, ``left_team``), after each tick, without a hook in the match.
- ``POST /api/record``: a record written by ``pfnav match --record`` (its bytes, or the
  same gzipped, as the page sends it), read by ``pfnav replay``'s reader
  (``soccer.record.parse_record``: every check of a file), answered as the frames of
  the state messages' shape, so that the page draws and scrubs it as a live match. At
  most ``LIMITS["record_bytes"]`` sent (8 MiB: the guard's bound for this route only; a
  600 s match's record is about 13 MB, 2.4 to 4.5 MB gzipped), ``MAX_RECORD_TEXT`` bytes
  once unzipped and ``MAX_REPLAY_TICKS`` ticks; one record read at a time.
"""

from __future__ import annotations

import json
import math
import threading
import zlib
from collections.abc import Mapping
from typing import Any

import anyio
from fastapi import FastAPI, Request, WebSocket, WebSocketDisconnect
from starlette.concurrency import run_in_threadpool

from pfnav.errors import PfnavError, cut
from pfnav.report import finite
from pfnav.robot.drive import ROBOT_SIZE
from pfnav.server.intent import intent_of
from pfnav.server.work import LIMITS, BadInput, Busy
from pfnav.soccer import field
from pfnav.soccer.match import Game, MatchConfig
from pfnav.soccer.placement import PENALTY_X
from pfnav.soccer.record import parse_record
from pfnav.soccer.referee import AREA_S, FREE_BALL, GOAL_LEFT, GOAL_RIGHT, STUCK_S, VSSREF_FOULS
from pfnav.soccer.result import TEAMS
from pfnav.soccer.teams import make

__all__ = ["MAX_MESSAGE", "MAX_RECORD_TEXT", "MAX_REPLAY_TICKS", "PITCH", "Calls", "Refused",
           "add_live", "match_config", "replay", "ticks_asked", "upload_text"]

#: A WebSocket message's text at most (characters): ``{"ticks": 240}`` is 14.
MAX_MESSAGE = 1024
#: The most ticks the page keeps and a record replays: the longest live match at 60 Hz.
MAX_REPLAY_TICKS = int(LIMITS["match_seconds"] * 60)
#: An uploaded record's text at most once unzipped (bytes): a record of MAX_REPLAY_TICKS
#: ticks is about 13 MB (about 360 bytes a tick; the widest a tick's line can be written
#: is about 410, 14.8 MB).
MAX_RECORD_TEXT = 16 << 20
_CX, _CY = field.CENTRE


def _pitch() -> dict[str, Any]:
    """The field as the page draws it (see the module)."""
    cx, cy = field.CENTRE
    lo, hi = cy - 0.5 * field.AREA_WIDTH, cy + 0.5 * field.AREA_WIDTH
    return {
        "length": field.LENGTH, "width": field.WIDTH, "goal_width": field.GOAL_WIDTH,
        "goal_depth": field.GOAL_DEPTH, "corner": field.CORNER,
        "outline": [list(p) for p in field.outline()],
        "areas": [[[0.0, lo], [field.AREA_DEPTH, hi]],
                  [[field.LENGTH - field.AREA_DEPTH, lo], [field.LENGTH, hi]]],
        "goals": [[[-field.GOAL_DEPTH, field.POST_LOW], [0.0, field.POST_HIGH]],
                  [[field.LENGTH, field.POST_LOW],
                   [field.LENGTH + field.GOAL_DEPTH, field.POST_HIGH]]],
        "centre": [cx, cy], "centre_radius": field.CENTRE_RADIUS,
        "free_ball_marks": [[cx + sx * field.FREE_BALL_X, cy + sy * field.FREE_BALL_Y]
                            for sx in (-1.0, 1.0) for sy in (-1.0, 1.0)],
        "penalty_marks": [[cx - PENALTY_X, cy], [cx + PENALTY_X, cy]],
        "ball_radius": field.BALL_RADIUS, "robot_size": ROBOT_SIZE,
        "stuck_s": STUCK_S, "area_s": AREA_S, "max_ticks": MAX_REPLAY_TICKS,
    }


#: ``GET /api/pitch``'s answer, made once.
PITCH = _pitch()


def _quadrant(x: float, y: float) -> int:
    """The quadrant of a free ball's mark (x, y), VSSReferee's numbering about the centre
    (1: +x +y, then anticlockwise), as ``vss.fakeref.quadrant`` gives it in FIRASim's frame
    (which the viewer does not import: it needs protobuf). The ball put down on the mark,
    not where it stuck: a ball stuck on an axis goes to the mark ``Game`` picks."""
    if y > _CY:
        return 1 if x > _CX else 2
    return 4 if x > _CX else 3


def _poses(poses) -> list[list[float]]:
    return [[float(v) for v in p] for p in poses]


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


def match_config(q) -> MatchConfig:
    """The match a WebSocket's query asks for, both strategies checked as registered
    names before the Game is built (nothing is imported: ``module:Class`` is refused);
    ``periods`` 1, or 2 (the ends change at half time, as ``pfnav match --periods 2``)."""
    text = q.get("seconds", "60")
    try:  # a number's text, short; NaN and infinity fail the range below
        seconds = float(text) if len(text) <= 32 else math.nan
    except ValueError:
        seconds = math.nan
    if not 0 < seconds <= LIMITS["match_seconds"]:
        raise PfnavError(f"seconds: expected a number above 0 and at most "
                         f"{LIMITS['match_seconds']:g}")
    seed = q.get("seed", "0")
    if not (seed.isascii() and seed.isdigit() and len(seed) <= 19 and int(seed) < 2**63):
        raise PfnavError("seed: expected a whole number from 0 to 2**63 - 1")
    periods = q.get("periods", "1")
    if periods not in ("1", "2"):
        raise PfnavError("periods: expected 1 or 2 (two halves of half the seconds each: "
                         "the ends change at half time)")
    config = MatchConfig(seconds=seconds, seed=int(seed), blue=q.get("blue", "pfnav"),
                         yellow=q.get("yellow", "chaser"), periods=int(periods))
    make(config.blue, config.rate_hz, option="blue", allow_import=False)
    make(config.yellow, config.rate_hz, option="yellow", allow_import=False)
    return config


class Calls:
    """The referee's calls in one live match, for its state messages: the events since the
    last message (``take``) and its state now (``state``)."""

    def __init__(self, game: Game):
        foul, team = game.last_restart
        #: The last restart: its VSSRef name, the team that takes it, its time.
        self.last: dict[str, Any] = {"restart": foul, "team": TEAMS[team] if team >= 0
                                     else None, "t": 0.0, "quadrant": None}
        self.events: list[dict[str, Any]] = []
        self.period = 1
        self.at = 0  # the tick of the last restart

    def called(self, game: Game, call: str | None, left: int, before, ball) -> None:
        """After a tick the referee called (``call``) or that ended the first half
        (``left``: the left team before it): its events. ``before``, ``ball``: the
        robots and the ball before the restart put them down."""
        t = game.ticks * game.dt
        quadrant = None
        if call in (GOAL_LEFT, GOAL_RIGHT):
            self.events.append({"t": t, "kind": "goal", "team": game.goals[-1][1]})
        elif call is not None:
            kind, taker = game.fouls[-1][1:]
            quadrant = _quadrant(*game.ball) if call == FREE_BALL else None
            self.events.append({"t": t, "kind": "foul", "foul": kind, "team": taker or None,
                                "quadrant": quadrant})
        if game.left_team != left:
            self.period += 1
            self.events.append({"t": t, "kind": "half-time", "left": TEAMS[game.left_team]})
        foul, side = game.last_restart
        team = TEAMS[side] if side >= 0 else None
        self.last = {"restart": foul, "team": team, "t": t, "quadrant": quadrant}
        self.events.append({"t": t, "kind": "restart", "restart": foul, "team": team,
                            "robots": _poses(game.poses), "ball": list(game.ball),
                            "before": {"robots": _poses(before), "ball": list(ball)}})
        self.at = game.ticks

    def take(self) -> list[dict[str, Any]]:
        """The events since the last message (then none)."""
        out, self.events = self.events, []
        return out

    def state(self, game: Game) -> dict[str, Any]:
        """The referee's state after the last tick played: the restart being taken (the
        last tick was one), ``HALT`` at full time, else ``GAME_ON``; the last restart;
        which team defends the left goal (x = 0) and the period; its clocks (s)."""
        ref = game.referee
        if self.at == game.ticks and game.ticks > 0:
            now = self.last["restart"]
        else:
            now = "HALT" if game.ticks >= game.config.ticks else "GAME_ON"
        return {"state": now, "last": self.last, "left": TEAMS[game.left_team],
                "period": self.period, "seconds": game.config.seconds,
                "stuck_s": ref.still * game.dt,
                "area_s": max(*ref.crowd, *ref.siege) * game.dt}


def _play(game: Game, k: int, lock: threading.Lock, calls: Calls | None = None) -> dict:
    """``k`` more ticks (at most to the end), played holding ``lock``, and the state after
    them; ``calls``: the match's referee calls so far (the socket keeps one a match; without
    it, those of these ticks only)."""
    if calls is None:
        calls = Calls(game)
    with lock:
        for _ in range(max(0, min(k, game.config.ticks - game.ticks))):
            call = game.tick()
            left, before, ball = game.left_team, game.poses, game.ball
            game.settle(call)
            if call is not None or game.left_team != left:
                calls.called(game, call, left, before, ball)
    roles = getattr(game.teams[0], "roles", None)
    state = {
        "t": game.ticks * game.dt, "robots": [list(p) for p in game.poses],
        "ball": list(game.ball), "ball_velocity": list(game.ball_velocity),
        "score": list(game.score), "roles": list(roles) if roles is not None else None,
        "over": game.ticks >= game.config.ticks,
        "referee": calls.state(game), "events": calls.take()}
    state["intent"] = intent_of(game)
    return finite(state)


def upload_text(body: bytes) -> bytes:
    """An upload's record text: the body, unzipped where it is gzip (at most
    MAX_RECORD_TEXT bytes out); a BadInput naming what is wrong else."""
    if body[:2] != b"\x1f\x8b":
        return body
    unzip = zlib.decompressobj(wbits=31)
    try:
        text = unzip.decompress(body, MAX_RECORD_TEXT + 1)
    except zlib.error as exc:
        raise BadInput(f"record: not a gzip file ({cut(str(exc), 80)})") from None
    if len(text) > MAX_RECORD_TEXT:
        raise BadInput(f"record: more than {MAX_RECORD_TEXT} bytes once unzipped; a record "
                       f"is replayed up to {MAX_REPLAY_TICKS} ticks")
    if not unzip.eof:
        raise BadInput("record: the gzip stream ends early (a file cut short)")
    if unzip.unused_data:
        raise BadInput("record: bytes after the gzip stream (one gzip member only)")
    return text


def replay(body: bytes) -> dict[str, Any]:
    """``POST /api/record``'s answer: the record's header and report, and its ticks as
    state messages (``frames``): each tick's robots, ball and score (``ball_velocity``
    null: a record keeps none), the referee's state
    (its clocks unknown: ``null``) and the events of that tick, read off the report. A
    restart's places are the next tick's (a record keeps the ticks before each restart
    put the robots down)."""
    try:
        rec = parse_record(upload_text(body), "record")
    except PfnavError as exc:
        raise BadInput(cut(str(exc), 300)) from None
    n = len(rec.times)
    if n == 0:
        raise BadInput("record: no ticks to replay (a header and no tick lines)")
    if n > MAX_REPLAY_TICKS:
        raise BadInput(f"record: {n} ticks; a record is replayed up to {MAX_REPLAY_TICKS}")
    head, rep = rec.header, rec.report
    rate = float(head["rate_hz"])
    total = max(1, int(round(float(head["seconds"]) * rate)))
    half = total // 2 if head["periods"] == 2 else -1
    first = 0 if head["blue_left"] else 1
    events: dict[int, list[dict[str, Any]]] = {}

    def at(t: float) -> int:
        return min(n - 1, max(0, int(round(t * rate)) - 1))

    def restart(i: int, foul: str, team: str | None) -> None:
        j = min(i + 1, n - 1)
        events.setdefault(i, []).append({
            "t": float(rec.times[i]), "kind": "restart", "restart": foul, "team": team,
            "robots": rec.poses[j].tolist(), "ball": rec.balls[j].tolist(),
            "before": {"robots": rec.poses[i].tolist(), "ball": rec.balls[i].tolist()}})

    for goal in rep.get("goals", ()):
        i = at(goal["t"])
        events.setdefault(i, []).append({"t": goal["t"], "kind": "goal", "team": goal["team"]})
        restart(i, "KICKOFF", TEAMS[1 - TEAMS.index(goal["team"])])
    fouls = rep.get("fouls", [{"t": t, "kind": "free-ball", "team": ""}
                              for t in rep.get("free_balls", ())])
    for foul in fouls:
        i = at(foul["t"])
        bx, by = rec.balls[min(i + 1, n - 1)].tolist()  # put down on its quadrant's mark
        events.setdefault(i, []).append({
            "t": foul["t"], "kind": "foul", "foul": foul["kind"], "team": foul["team"] or None,
            "quadrant": _quadrant(bx, by) if foul["kind"] == FREE_BALL else None})
        restart(i, VSSREF_FOULS[foul["kind"]], foul["team"] or None)
    if 0 < half <= n:
        events.setdefault(half - 1, []).append({"t": float(rec.times[half - 1]),
                                                "kind": "half-time",
                                                "left": TEAMS[1 - first]})
        restart(half - 1, "KICKOFF", TEAMS[1 - first])
    last: dict[str, Any] = {"restart": "KICKOFF", "team": TEAMS[first], "t": 0.0,
                            "quadrant": None}
    frames = []
    for i in range(n):
        now = "GAME_ON"
        here = events.get(i, ())
        quadrant = next((e["quadrant"] for e in here if e["kind"] == "foul"), None)
        for e in here:
            if e["kind"] == "restart":
                now = e["restart"]
                last = {"restart": e["restart"], "team": e["team"], "t": e["t"],
                        "quadrant": quadrant}
        over = i == n - 1 and bool(rep)
        second = 0 < half <= i + 1
        frames.append({
            "t": float(rec.times[i]), "robots": rec.poses[i].tolist(),
            "ball": rec.balls[i].tolist(), "ball_velocity": None,  # a record keeps none
            "score": rec.scores[i].tolist(), "roles": None,
            "over": over, "events": events.get(i, []),
            "referee": {"state": "HALT" if over and now == "GAME_ON" else now,
                        "last": last, "left": TEAMS[first if not second else 1 - first],
                        "period": 2 if second else 1, "seconds": float(head["seconds"]),
                        "stuck_s": None, "area_s": None}})
    return finite({"header": head, "report": rep, "rate_hz": rate, "frames": frames})


def add_live(app: FastAPI, most: int, idle: float) -> None:
    """The match view's routes on ``app``: at most ``most`` live matches at once, each
    closed after ``idle`` s without a message."""
    live = app.state.live
    # One match's ticks at a time: they hold the GIL (pure Python), so more threads would
    # play no faster and would keep the event loop waiting longer for it.
    ticking = threading.Lock()
    reading = threading.Semaphore(1)  # one record read at a time: its arrays and frames

    @app.get("/api/pitch")
    def pitch() -> dict:
        """The league's field, from the model the physics uses (``soccer/field``), in the
        field's frame (m; origin at a corner, x along the 1.5 m side): the walls' outline,
        the goal areas and goals (each [[x0, y0], [x1, y1]], left then right), the centre
        circle, the marks, the sizes, the referee's clocks' limits (s)."""
        return PITCH

    def read(body: bytes) -> dict:
        if not reading.acquire(timeout=LIMITS["work_seconds"]):
            raise Busy("another record is being read; try again")
        try:
            return replay(body)
        finally:
            reading.release()

    @app.post("/api/record", openapi_extra={"requestBody": {"content": {
        "application/octet-stream": {"schema": {"type": "string", "format": "binary"}}},
        "required": True, "description": "A record's bytes (pfnav match --record), or the "
        "same gzipped; at most LIMITS['record_bytes'] (8 MiB) sent."}})
    async def record_route(request: Request) -> dict:
        """A match record replayed: its header, its report and every tick as a state
        message (``frames``), read as ``pfnav replay`` reads a file."""
        return await run_in_threadpool(read, await request.body())

    @app.websocket("/ws/match")
    async def match_socket(ws: WebSocket) -> None:
        """A live match: the page sends ``{"ticks": k}`` (at most 240 a message) and gets
        the state after them; ``seed``, ``blue``, ``yellow`` (registered strategies
        only), ``seconds``, ``periods`` (1 or 2) in the query. At most a few at once; the ticks are played in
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
            config = match_config(ws.query_params)
            game = await run_in_threadpool(Game, config)
        except (PfnavError, ValueError) as exc:
            await ws.send_json({"error": cut(str(exc), 300)})
            await ws.close(code=1008)
            return
        calls = Calls(game)
        try:
            while True:
                with anyio.move_on_after(idle) as waited:
                    message = await ws.receive()
                if waited.cancelled_caught:
                    raise Refused(f"no message for {idle:g} s: the match is closed", 1001)
                k = ticks_asked(message)
                state = await anyio.to_thread.run_sync(_play, game, k, ticking, calls)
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
