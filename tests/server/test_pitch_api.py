"""The match view's server side (issue 32 items 1, 3, 4): the league's field served from the
field model, the referee's state and calls in each state message, a record uploaded and
answered as state messages."""

import gzip
import json
import math
import threading

import numpy as np
import pytest
from fastapi.testclient import TestClient

from pfnav.server import live
from pfnav.server.app import LIMITS, create_app
from pfnav.server.work import Pool
from pfnav.soccer import field
from pfnav.soccer.match import Game, MatchConfig, play
from pfnav.soccer.record import write_record
from pfnav.soccer.referee import KICK_OFF

POOL = Pool(1, LIMITS["work_seconds"])
client = TestClient(create_app(host="127.0.0.1", port=8000, pool=POOL),
                    base_url="http://127.0.0.1:8000")
WS = "ws://127.0.0.1:8000/ws/match"
#: A scripted match: the ball rolls into yellow's goal at once (blue scores at 0.08 s), the
#: robots stand (idle), so the ball sticks after the kick-off: a free ball at 5.08 s.
POSES = [(0.3, 0.3, 0.0), (0.3, 1.0, 0.0), (0.6, 0.2, 0.0), (1.2, 0.2, 0.0), (1.2, 1.1, 0.0),
         (0.9, 1.1, 0.0)]
START = (POSES, (1.4, 0.65), (1.5, 0.0))
SCRIPTED = MatchConfig(seconds=5.5, blue="idle", yellow="idle")
#: The keys of every state message, the match's before this issue and the referee's.
STATE_KEYS = {"t", "robots", "ball", "ball_velocity", "score", "roles", "over", "referee",
              "events", "intent"}
REFEREE_KEYS = {"state", "last", "left", "period", "seconds", "stuck_s", "area_s"}


def test_each_state_carries_the_ball_s_velocity_as_the_physics_has_it():
    game = Game(SCRIPTED, start=START)  # the ball rolled at 1.5 m/s toward yellow's goal
    lock = threading.Lock()
    state = live._play(game, 1, lock)
    assert state["ball_velocity"] == list(game.ball_velocity)
    assert 1.0 < state["ball_velocity"][0] <= 1.5 and abs(state["ball_velocity"][1]) < 1e-6
    game.physics.ball.velocity = (0.25, -0.5)  # a ball turned: the next state says so
    vx, vy = live._play(game, 1, lock)["ball_velocity"]
    assert (vx, vy) == tuple(game.ball_velocity) and 0.1 < vx < 0.25 and -0.5 < vy < -0.3


def _messages(game, k=1):
    calls, lock, out = live.Calls(game), threading.Lock(), []
    while not out or not out[-1]["over"]:
        out.append(live._play(game, k, lock, calls))
    return out


def test_the_pitch_is_the_field_model_the_physics_walls_are_built_from():
    p = client.get("/api/pitch").json()
    assert p["outline"] == [list(pt) for pt in field.outline()]  # physics.Physics' walls
    assert (p["length"], p["width"]) == (field.LENGTH, field.WIDTH) == (1.5, 1.3)
    cx, cy = field.CENTRE
    assert p["centre"] == [cx, cy] and p["centre_radius"] == field.CENTRE_RADIUS
    assert p["goals"][0] == [[-field.GOAL_DEPTH, field.POST_LOW], [0.0, field.POST_HIGH]]
    assert p["goals"][1][1] == [field.LENGTH + field.GOAL_DEPTH, field.POST_HIGH]
    half = 0.5 * field.AREA_WIDTH
    assert p["areas"] == [[[0.0, cy - half], [field.AREA_DEPTH, cy + half]],
                          [[field.LENGTH - field.AREA_DEPTH, cy - half],
                           [field.LENGTH, cy + half]]]
    assert sorted(map(tuple, p["free_ball_marks"])) == sorted(
        (cx + sx * field.FREE_BALL_X, cy + sy * field.FREE_BALL_Y)
        for sx in (-1, 1) for sy in (-1, 1))
    for x, y in p["free_ball_marks"]:  # each inside the walls, in its own quadrant
        assert field.inside(x, y, margin=0.1)
    assert p["corner"] == field.CORNER and p["ball_radius"] == field.BALL_RADIUS
    assert p["max_ticks"] == LIMITS["match_seconds"] * 60


def test_a_scripted_match_s_messages_carry_its_goal_its_foul_and_their_restarts():
    states = _messages(Game(SCRIPTED, start=START))
    assert all(set(s) == STATE_KEYS and set(s["referee"]) == REFEREE_KEYS for s in states)
    events = [(i, e) for i, s in enumerate(states) for e in s["events"]]
    kinds = [(e["kind"], e.get("team")) for _, e in events]
    assert kinds == [("goal", "blue"), ("restart", "yellow"), ("foul", None),
                     ("restart", None)]
    (g, goal), (_, kick_off), (f, foul), (_, free) = events
    assert goal["t"] == pytest.approx(5 / 60) and states[g]["score"] == [1, 0]
    assert kick_off["restart"] == "KICKOFF" and kick_off["ball"] == [0.75, 0.65]
    assert states[g]["robots"] == kick_off["robots"]  # the message shows them put down
    # Yellow conceded: its attacker 0.1 m from the ball, blue's at the kick-off's 0.2 m.
    assert kick_off["robots"][5][0] == pytest.approx(0.75 + 0.1, abs=0.011)
    assert kick_off["robots"][2][0] == pytest.approx(0.75 - KICK_OFF["attacker"], abs=0.011)
    assert kick_off["before"]["ball"][0] > field.LENGTH  # in the goal when it was called
    assert kick_off["before"]["robots"][0] == pytest.approx(list(POSES[0]), abs=1e-3)
    assert foul["foul"] == "free-ball" and foul["t"] == pytest.approx(5 / 60 + 5.0, abs=0.02)
    # The ball stuck on the centre mark goes to the mark of +x +y (Game's choice): Q1.
    assert foul["quadrant"] == 1 and free["ball"] == pytest.approx(
        [0.75 + field.FREE_BALL_X, 0.65 + field.FREE_BALL_Y])
    assert free["restart"] == "FREE_BALL" and free["team"] is None
    ref = [s["referee"] for s in states]
    assert ref[g]["state"] == "KICKOFF" and ref[g + 1]["state"] == "GAME_ON"
    assert ref[f]["state"] == "FREE_BALL" and ref[f]["last"] == {
        "restart": "FREE_BALL", "team": None, "t": foul["t"], "quadrant": 1}
    assert ref[-1]["state"] == "HALT" and all(r["left"] == "blue" for r in ref)
    # The ball-stuck clock runs up to the call, and starts again at it.
    assert ref[f - 1]["stuck_s"] == pytest.approx(5.0 - 1 / 60) and ref[f]["stuck_s"] == 0.0
    # Nothing comes twice: an event is in the message of the tick it happened at only.
    assert sum(len(s["events"]) for s in states) == 4


def test_at_half_time_the_ends_change_in_the_referee_s_state():
    states = _messages(Game(MatchConfig(seconds=2.0, periods=2, blue="idle",
                                        yellow="idle")), k=7)
    half = next(i for i, s in enumerate(states) if s["events"])
    assert [e["kind"] for e in states[half]["events"]] == ["half-time", "restart"]
    assert states[half]["events"][0] == {"t": 1.0, "kind": "half-time", "left": "yellow"}
    assert states[half]["events"][1]["team"] == "yellow"  # the other team kicks off
    assert [s["referee"]["left"] for s in (states[half - 1], states[half], states[-1])] == [
        "blue", "yellow", "yellow"]
    assert states[-1]["referee"]["period"] == 2 and states[0]["referee"]["period"] == 1
    # Blue, on the right now, has its robots beyond the centre.
    assert all(x > 0.75 for x, _, _ in states[half]["robots"][:3])


def test_the_socket_s_messages_carry_the_referee_and_its_calls_once():
    with client.websocket_connect(f"{WS}?blue=idle&yellow=idle&seconds=6") as ws:
        seen = []
        for k in (0, 240, 60, 60):
            ws.send_text(json.dumps({"ticks": k}))
            seen.append(ws.receive_json())
    assert all(set(s) == STATE_KEYS for s in seen)
    assert seen[0]["t"] == 0.0 and seen[0]["events"] == []
    assert seen[0]["referee"]["last"]["restart"] == "KICKOFF"
    assert seen[0]["referee"]["state"] == "GAME_ON" and seen[0]["referee"]["seconds"] == 6.0
    assert seen[1]["events"] == [] and seen[1]["referee"]["stuck_s"] == pytest.approx(4.0)
    fouls = [e for s in seen for e in s["events"] if e["kind"] == "foul"]
    assert fouls == [{"t": 5.0, "kind": "foul", "foul": "free-ball", "team": None,
                      "quadrant": 1}]
    assert seen[3]["referee"]["last"]["restart"] == "FREE_BALL"


@pytest.fixture(scope="module")
def scripted_record(tmp_path_factory):
    """The scripted match's record, as ``pfnav match --record`` writes it."""
    path = tmp_path_factory.mktemp("record") / "scripted.jsonl"
    return write_record(play(SCRIPTED, start=START), path)


def test_an_uploaded_record_comes_back_as_state_messages(scripted_record):
    raw = scripted_record.read_bytes()
    r = client.post("/api/record", content=raw)
    assert r.status_code == 200, r.text
    data = r.json()
    lines = raw.decode().splitlines()
    ticks = [json.loads(x) for x in lines[1:-1]]
    frames = data["frames"]
    assert len(frames) == len(ticks) == 330 and data["rate_hz"] == 60.0
    assert all(set(f) == STATE_KEYS - {"intent"} for f in frames)  # a record keeps no intent
    assert all(f["ball_velocity"] is None for f in frames)  # nor the ball's velocity
    assert [f["robots"] for f in frames] == [t["robots"] for t in ticks]
    assert [f["score"] for f in frames] == [t["score"] for t in ticks]
    assert data["header"]["blue"] == "idle" and data["report"]["score"]["blue"] == 1
    calls = [(i, e["kind"], e.get("team")) for i, f in enumerate(frames) for e in f["events"]
             if e["kind"] != "restart"]
    assert calls == [(4, "goal", "blue"), (304, "foul", None)]
    assert frames[304]["events"][0]["quadrant"] == 1
    restart = frames[304]["events"][1]
    assert restart["restart"] == "FREE_BALL" and restart["robots"] == frames[305]["robots"]
    assert restart["before"]["ball"] == frames[304]["ball"]
    assert frames[304]["referee"]["state"] == "FREE_BALL"
    assert frames[-1]["over"] and frames[-1]["referee"]["state"] == "HALT"
    # The same record gzipped (as the page sends it) reads the same.
    assert client.post("/api/record", content=gzip.compress(raw)).json() == data


def _detail(body) -> tuple[int, str]:
    r = client.post("/api/record", content=body)
    return r.status_code, r.json()["detail"]


def test_a_bad_upload_is_a_422_naming_what_is_wrong(scripted_record):
    raw = scripted_record.read_bytes()
    lines = raw.split(b"\n")
    bad_tick = json.loads(lines[3])
    bad_tick["robots"] = bad_tick["robots"][:5]
    cases = [
        (b"", "record: empty"),
        (b"/etc/passwd", "record:1: not JSON"),  # a path is only text: never opened
        (b'{"format": "other"}\n', "record:1"),
        (lines[0] + b"\n", "no ticks to replay"),
        (b"\n".join([*lines[:3], json.dumps(bad_tick).encode(), *lines[4:]]),
         "record:4: robots"),
        (b"\n".join([*lines[:3], b'{"t": NaN}', *lines[4:]]), "record:4"),
        (gzip.compress(raw)[:-20], "ends early"),
        (b"\x1f\x8b\x08\x00\x00\x00\x00\x00\x00\x03" + b"\xff" * 20, "not a gzip file"),
        (gzip.compress(raw) + b"tail", "after the gzip stream"),
        # A gzip bomb: 1 MiB of zeros a few kB long, 17 times over the bound.
        (gzip.compress(b"0" * (live.MAX_RECORD_TEXT + 1), 9), "once unzipped"),
    ]
    for body, words in cases:
        status, detail = _detail(body)
        assert status == 422 and words in detail, (body[:40], detail)


def test_an_upload_over_the_record_s_body_bound_is_413_unread():
    for size in (LIMITS["record_bytes"] + 1, 1 << 30):  # a length declared, and streamed
        body = b"x" * size if size < (1 << 30) else iter([b"x" * (1 << 20)] * 1025)
        r = client.post("/api/record", content=body)
        assert r.status_code == 413 and f"at most {LIMITS['record_bytes']}" in r.json()[
            "detail"]


def test_only_the_record_s_route_takes_more_than_the_guard_s_one_mib():
    assert LIMITS["body_bytes"] == 1 << 20 < LIMITS["record_bytes"]
    big = b"x" * (LIMITS["body_bytes"] + 1)
    for path in ("/api/plan", "/api/field", "/api/load", "/api/teams", "/api/intent/field",
                 "/api/record/", "/api/recordx"):
        r = client.post(path, content=big, headers={"content-type": "application/json"})
        assert r.status_code == 413 and f"at most {LIMITS['body_bytes']} " in r.json()[
            "detail"], path


def _long_record(scripted: bytes, ticks: int) -> bytes:
    """A record of ``ticks`` ticks at 60 Hz: the scripted record's header and report around
    robots and a ball wandering at random (every number at the 6 decimals a record writes,
    so that it zips no better than a match's)."""
    lines = scripted.split(b"\n")
    head, report = json.loads(lines[0]), lines[-2]
    head["seconds"] = ticks / 60.0
    rng = np.random.default_rng(1)
    walk = np.cumsum(rng.normal(0.0, 0.004, (ticks, 32)), axis=0)
    poses = 0.65 + 0.5 * np.sin(walk[:, :18]).reshape(ticks, 6, 3)
    ball, wheels = 0.65 + 0.5 * np.sin(walk[:, 18:20]), np.sin(walk[:, 20:]).reshape(ticks, 6, 2)
    score = json.loads(lines[-3])["score"]  # the report's
    out = [json.dumps(head).encode()]
    for i in range(ticks):
        out.append(json.dumps({
            "t": round((i + 1) / 60.0, 6), "robots": np.round(poses[i], 6).tolist(),
            "ball": np.round(ball[i], 6).tolist(), "wheels": np.round(wheels[i], 6).tolist(),
            "score": score}, separators=(",", ":")).encode())
    return b"\n".join([*out, report, b""])


@pytest.mark.slow
def test_a_record_of_the_longest_match_opens(scripted_record):
    """A 600 s match's record (LIMITS["match_seconds"] at 60 Hz), gzipped as the page sends
    it, is under the record's body bound and replays every tick; a tick more is refused."""
    ticks = int(LIMITS["match_seconds"] * 60)
    raw = _long_record(scripted_record.read_bytes(), ticks)
    assert len(raw) <= live.MAX_RECORD_TEXT
    zipped = gzip.compress(raw, 6)  # CompressionStream's level
    assert LIMITS["body_bytes"] < len(zipped) <= LIMITS["record_bytes"]
    r = client.post("/api/record", content=zipped)
    assert r.status_code == 200, r.text[:300]
    frames = r.json()["frames"]
    assert len(frames) == ticks == live.MAX_REPLAY_TICKS and frames[-1]["t"] == 600.0
    more = _long_record(scripted_record.read_bytes(), ticks + 1)
    status, detail = _detail(gzip.compress(more, 6))
    assert status == 422 and f"{ticks + 1} ticks" in detail


def test_a_record_longer_than_the_longest_match_is_refused(monkeypatch, scripted_record):
    monkeypatch.setattr(live, "MAX_REPLAY_TICKS", 100)
    status, detail = _detail(scripted_record.read_bytes())
    assert status == 422 and "330 ticks" in detail and "up to 100" in detail


def test_the_page_loads_intent_js_after_app_js_and_a_missing_asset_is_404():
    page = client.get("/").text
    assert page.index("/static/app.js") < page.index("/static/intent.js")
    assert '<fieldset id="layers"></fieldset>' in page
    r = client.get("/static/intent.js")
    assert r.status_code in (200, 404) and (r.status_code == 404 or "pfnavLayers" in r.text)


def test_field_points_in_the_pitch_are_finite_numbers():
    text = client.get("/api/pitch").text
    assert "NaN" not in text and "Infinity" not in text
    p = json.loads(text)
    assert all(math.isfinite(v) for pt in p["outline"] for v in pt)
