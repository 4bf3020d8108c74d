"""A live match of two periods (``pfnav match --periods 2``) started from the viewer: the
socket's ``periods`` query key, checked as its other keys, and ``POST /api/teams``'s."""

import pytest
from fastapi.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from pfnav.errors import PfnavError
from pfnav.server.app import LIMITS, create_app
from pfnav.server.live import match_config
from pfnav.server.work import Pool

POOL = Pool(1, LIMITS["work_seconds"])
client = TestClient(create_app(host="127.0.0.1", port=8000, pool=POOL),
                    base_url="http://127.0.0.1:8000")
WS = "ws://127.0.0.1:8000/ws/match"
REFUSED = ("periods: expected 1 or 2 (two halves of half the seconds each: the ends change "
           "at half time)")


def _live(query: str, batches=(0, 59, 1, 60)) -> list[dict]:
    """The state messages of a 2 s match of idle teams (120 ticks), asked in ``batches``."""
    with client.websocket_connect(f"{WS}?blue=idle&yellow=idle&seconds=2&{query}") as ws:
        out = []
        for k in batches:
            ws.send_json({"ticks": k})
            out.append(ws.receive_json())
    return out


def test_a_live_match_of_two_periods_changes_ends_at_half_time():
    kick, before, half, end = _live("periods=2")
    assert [s["t"] for s in (before, half, end)] == pytest.approx([59 / 60, 1.0, 2.0])
    assert [e["kind"] for e in half["events"]] == ["half-time", "restart"]
    assert half["events"][0] == {"t": 1.0, "kind": "half-time", "left": "yellow"}
    assert half["events"][1]["team"] == "yellow"  # the other team kicks off
    assert [s["referee"]["left"] for s in (kick, before, half, end)] == [
        "blue", "blue", "yellow", "yellow"]
    assert [s["referee"]["period"] for s in (kick, before, half, end)] == [1, 1, 2, 2]
    assert end["over"] and all(not s["events"] for s in (kick, before, end))


@pytest.mark.parametrize("query", ["", "periods=1"])
def test_one_period_is_the_default_and_keeps_its_ends(query):
    states = _live(query)
    assert all(s["referee"]["left"] == "blue" and s["referee"]["period"] == 1
               for s in states)
    assert not [e for s in states for e in s["events"] if e["kind"] == "half-time"]


@pytest.mark.parametrize("periods", ["3", "0", "x", "", "1.0", "02", "-1", "9" * 400])
def test_a_bad_periods_is_the_socket_s_error_naming_it_then_1008(periods):
    with client.websocket_connect(f"{WS}?seconds=2&periods={periods}") as ws:
        ws.send_json({"ticks": 0})  # a match taken would answer it with its kick-off
        message = ws.receive_json()
        assert message == {"error": REFUSED}  # the value is never echoed back
        with pytest.raises(WebSocketDisconnect) as closed:
            ws.receive_json()
    assert closed.value.code == 1008


def test_the_teams_route_checks_and_answers_periods():
    body = {"blue": "pfnav", "yellow": "chaser", "seed": "1", "seconds": "20"}
    ok = client.post("/api/teams", json={**body, "periods": "2"})
    assert ok.status_code == 200 and ok.json()["periods"] == 2
    assert client.post("/api/teams", json=body).json()["periods"] == 1  # the default
    for bad in ("3", "two"):
        got = client.post("/api/teams", json={**body, "periods": bad})
        assert got.status_code == 422
        assert got.json()["detail"] == REFUSED


@pytest.mark.parametrize("query, key", [
    ("seconds=x", "seconds"), ("seconds=nan", "seconds"), ("seconds=inf", "seconds"),
    ("seconds=0", "seconds"), ("seconds=601", "seconds"), ("seconds=" + "9" * 400, "seconds"),
    ("seed=x", "seed"), ("seed=-1", "seed"), ("seed=1.5", "seed"), ("seed=", "seed"),
    ("seed=9223372036854775808", "seed"), ("seed=" + "9" * 400, "seed"),
])
def test_a_bad_seconds_or_seed_is_refused_naming_its_key_without_echoing_it(query, key):
    # before: Python's own float()/int() message, the key unnamed and the value repeated
    with pytest.raises(PfnavError) as err:
        match_config(dict([query.split("=", 1)]))
    message = str(err.value)
    assert message.startswith(f"{key}: expected") and "99999" not in message, message
