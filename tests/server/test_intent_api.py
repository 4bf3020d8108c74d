"""Each robot's intent in the match's state messages, the picked robot's field and window,
and the registered strategies with their settings (``server/intent``)."""

import math
import statistics
import threading
import time

import pytest
from fastapi.testclient import TestClient

from pfnav.errors import PfnavError
from pfnav.server.app import LIMITS, create_app
from pfnav.server.intent import field_job, intent_of, listing
from pfnav.server.live import _play
from pfnav.server.work import Pool
from pfnav.soccer.field import LENGTH, POST_HIGH, POST_LOW
from pfnav.soccer.keeper import KEEPER_X
from pfnav.soccer.match import Game, MatchConfig
from pfnav.soccer.teams import make

POOL = Pool(LIMITS["workers"], LIMITS["work_seconds"])
app = create_app(host="127.0.0.1", port=8000, pool=POOL)
client = TestClient(app, base_url="http://127.0.0.1:8000")
WS = "ws://127.0.0.1:8000/ws/match"
KEYS = {"role", "goal", "approach", "command", "direction", "velocity"}


def states(query: str, batches: int, ticks: int = 30) -> list[dict]:
    """The state messages of a match, ``batches`` of ``ticks`` ticks."""
    out = []
    with client.websocket_connect(f"{WS}?{query}") as ws:
        for _ in range(batches):
            ws.send_json({"ticks": ticks})
            out.append(ws.receive_json())
    return out


def test_every_state_message_carries_each_robots_intent():
    for state in states("blue=pfnav&yellow=univector&seed=3&seconds=20", 8):
        intent = state["intent"]
        assert len(intent) == len(state["robots"]) == 6
        for me in intent:
            assert set(me) == KEYS
            assert len(me["command"]) == 2 and all(abs(w) <= 1.2 + 1e-9 for w in me["command"])
        blue, yellow = intent[:3], intent[3:]
        # pfnav's roles, one each, as the state's "roles" says; univector's fixed roles.
        assert sorted(m["role"] for m in blue) == ["attacker", "defender", "goalkeeper"]
        assert [m["role"] for m in blue] == [("goalkeeper", "defender", "attacker")[r]
                                             for r in state["roles"]]
        assert yellow[0]["role"] == "goalkeeper"
        assert sorted(m["role"] for m in yellow[1:]) == ["attacker", "midfielder"]
        # The goalkeepers' goals are on their own goal lines, between the posts: blue's at
        # x = 0.04, yellow's (played in its view turned half round) at 1.5 − 0.04.
        keeper = next(m for m in blue if m["role"] == "goalkeeper")
        assert keeper["goal"][0] == pytest.approx(KEEPER_X, abs=0.02)
        assert POST_LOW - 0.05 <= keeper["goal"][1] <= POST_HIGH + 0.05
        assert yellow[0]["goal"][0] == pytest.approx(LENGTH - KEEPER_X, abs=1e-9)
        # Univector's attacker aims beyond the ball, along its approach, toward blue's goal.
        attacker = next(m for m in yellow if m["role"] == "attacker")
        assert math.dist(attacker["goal"], state["ball"]) < 0.6
        assert math.cos(attacker["approach"]) < 0.0


def test_the_intent_is_what_the_navigators_stepped_to():
    game = Game(MatchConfig(seconds=10, seed=5, blue="pfnav", yellow="pfnav"))
    lock = threading.Lock()
    stepped = 0
    for _ in range(40):
        _play(game, 3, lock)
        intent = intent_of(game)
        for side in (0, 1):
            team = game.teams[side]
            for k in range(3):
                me = intent[3 * side + k]
                for nav in (team.navigators[k], team.runners[k]):
                    aim = nav.aim
                    if aim is not None and aim[0] is team.ahead.own[k]:
                        stepped += 1
                        gx, gy = (aim[1], aim[2]) if side == 0 else (LENGTH - aim[1],
                                                                      1.3 - aim[2])
                        assert me["goal"] == pytest.approx([gx, gy])
                        if aim[4] == aim[5] == 0.0:  # a minimum of U: no direction
                            assert me["direction"] is None
                            continue
                        d = math.atan2(aim[5], aim[4]) + (0 if side == 0 else math.pi)
                        assert math.cos(me["direction"] - d) == pytest.approx(1.0)
                assert me["command"] == list(game.commands[3 * side + k])
        # Yellow's keeper guards the goal on the right.
        keeper = [m for m in intent[3:] if m["role"] == "goalkeeper"]
        assert keeper and keeper[0]["goal"][0] > LENGTH - 0.1
    assert stepped > 40  # of 240: the rest were on a keeper's line, a charge, a set play


def test_a_chasers_goal_is_the_ball_and_idle_has_none():
    state = states("blue=chaser&yellow=idle&seconds=5", 2)[-1]
    for me in state["intent"][:3]:
        assert me["goal"] == pytest.approx(state["ball"]) and me["role"] is None
    for me in state["intent"][3:]:
        assert me["goal"] is None and me["command"] == [0.0, 0.0]


def test_the_strategies_are_listed_with_their_settings_and_ranges():
    got = client.get("/api/strategies")
    assert got.status_code == 200
    by_name = {s["name"]: s for s in got.json()}
    # the built-ins at least (other tests register strategies of their own with @strategy)
    assert {"pfnav", "chaser", "idle", "univector"} <= set(by_name)
    far = next(s for s in by_name["pfnav"]["settings"] if s["name"] == "far")
    assert far == {"name": "far", "kind": "number", "default": 1.0, "min": 0.0, "max": 10.0}
    dodge = next(s for s in by_name["pfnav"]["settings"] if s["name"] == "dodge")
    assert dodge["kind"] == "switch" and dodge["default"] == 0
    assert by_name["chaser"]["settings"] == [] and "ball" in by_name["chaser"]["description"]
    # Every listed range is the strategy's own: its ends taken, a step beyond refused.
    for s in listing():
        for d in s["settings"]:
            if d["kind"] != "number":
                continue
            for end, beyond in ((d["min"], -1.0), (d["max"], 1.0)):
                if end is None:
                    continue
                if end == 0.0 and d["name"] in ("cruise", "gain"):  # an open end: gt 0
                    end = 1e-3
                make(f"{s['name']}[{d['name']}={end}]", 60.0, allow_import=False)
                with pytest.raises(PfnavError, match=d["name"]):
                    make(f"{s['name']}[{d['name']}={end + beyond}]", 60.0,
                         allow_import=False)


@pytest.mark.parametrize("blue,key", [("pfnav[far=99]", "far"), ("pfnav[nope=1]", "nope"),
                                      ("univector[gain=0]", "gain"),
                                      ("pfx.mod:Team", "only a registered strategy")])
def test_a_bad_setting_is_a_422_and_a_socket_error_naming_the_key(blue, key):
    got = client.post("/api/teams", json={"blue": blue, "yellow": "chaser"})
    assert got.status_code == 422 and key in got.json()["detail"]
    assert got.json()["detail"].startswith("blue: ")
    with client.websocket_connect(f"{WS}?blue={blue}") as ws:
        message = ws.receive_json()
    assert key in message["error"]
    ok = client.post("/api/teams", json={"blue": "pfnav[far=0.5]", "yellow": "univector",
                                         "seed": "4", "seconds": "30"})
    assert ok.status_code == 200 and ok.json()["seconds"] == 30.0


def ask(**changes) -> dict:
    """A field request: robot 0 at (0.5, 0.65) heading +x, robot 1 0.15 m ahead of it."""
    robots = [[0.5, 0.65, 0.0], [0.65, 0.65, math.pi], [0.3, 1.0, 0.0],
              [1.2, 0.3, 0.0], [1.3, 0.9, 0.0], [1.0, 1.1, 0.0]]
    body = {"robots": robots, "velocities": [[0.0, 0.0]] * 6, "ball": [1.0, 0.65],
            "robot": 0, "goal": [1.0, 0.65], "approach": None, "command": [0.0, 0.0],
            "nx": 30, "ny": 26}
    body.update(changes)
    return body


def test_the_picked_robots_field_and_window():
    got = client.post("/api/intent/field", json=ask())
    assert got.status_code == 200
    f = got.json()
    assert len(f["u"]) == 26 and len(f["u"][0]) == 30
    u = {(i, j): f["u"][j][i] for i in range(30) for j in range(26)}
    at_goal = min(u, key=lambda c: math.dist((f["x"][c[0]], f["y"][c[1]]), (1.0, 0.65)))
    at_robot = min(u, key=lambda c: math.dist((f["x"][c[0]], f["y"][c[1]]), (0.65, 0.65)))
    assert u[at_goal] < 0.01 and u[at_robot] > u[at_goal] + 0.1
    pairs = {(round(p[0], 3), round(p[1], 3)): p for p in f["window"]["pairs"]}
    assert len(pairs) == 49
    # Full speed ahead runs into robot 1 (0.15 m ahead): vetoed; full speed back is not.
    assert pairs[(1.2, 1.2)][2] == "vetoed" and pairs[(1.2, 1.2)][3] < 0.2
    assert pairs[(-1.2, -1.2)][2] != "vetoed" and pairs[(-1.2, -1.2)][4] < 0.5
    # With robot 1 out of the way, ahead is safe too: the verdicts follow the obstacles.
    away = ask(robots=[[0.5, 0.65, 0.0], [0.6, 0.15, 0.0], *ask()["robots"][2:]])
    moved = client.post("/api/intent/field", json=away).json()
    assert {(round(p[0], 3), round(p[1], 3)): p[2] for p in moved["window"]["pairs"]}[
        (1.2, 1.2)] == "safe"
    assert moved["u"] != f["u"]


@pytest.mark.parametrize("changes,key", [
    ({"robots": [[0.5, 0.5, 0.0]] * 5}, "robots"),
    ({"nx": 121}, "nx"), ({"ny": 1}, "ny"), ({"robot": 6}, "robot"),
    ({"ball": [1e6, 0.0]}, "ball"), ({"velocities": [[0.0, 0.0]] * 7}, "velocities"),
    ({"approach": 1e9}, "approach"),
])
def test_a_field_request_is_bounded(changes, key):
    got = client.post("/api/intent/field", json=ask(**changes))
    assert got.status_code == 422
    assert any(key in map(str, e["loc"]) for e in got.json()["detail"])


def test_a_field_request_with_nan_or_past_the_budget_is_refused():
    text = '{"robots": [[NaN, 0, 0], [0.1, 0, 0], [0.2, 0, 0], [0.3, 0, 0], [0.4, 0, 0], ' \
           '[0.5, 0, 0]], "velocities": [[0, 0], [0, 0], [0, 0], [0, 0], [0, 0], [0, 0]], ' \
           '"ball": [1, 1], "robot": 0}'
    got = client.post("/api/intent/field", content=text,
                      headers={"content-type": "application/json"})
    assert got.status_code == 422
    # The work runs in the server's pool, within its time budget: past it, a 422.
    tight = Pool(1, budget_s=0.002)
    try:
        slow = TestClient(create_app(host="127.0.0.1", port=8000, pool=tight),
                          base_url="http://127.0.0.1:8000")
        got = slow.post("/api/intent/field", json=ask(nx=120, ny=120))
        assert got.status_code == 422 and "budget" in got.json()["detail"]
    finally:
        tight.close()


def test_the_field_job_is_the_same_as_its_route():
    assert field_job(ask(nx=30, ny=26)) == client.post("/api/intent/field", json=ask()).json()


@pytest.mark.slow
def test_computing_the_intent_costs_little_with_the_most_matches_running():
    lock = threading.Lock()
    games = [Game(MatchConfig(seconds=30, seed=s, blue="pfnav", yellow=y))
             for s, y in zip(range(LIMITS["matches"]), ("univector", "pfnav", "chaser", "idle"))]
    costs = []
    for _ in range(30):
        for game in games:
            _play(game, 4, lock)
            started = time.perf_counter()
            intent_of(game)
            costs.append(time.perf_counter() - started)
    median_ms = 1e3 * statistics.median(costs)
    print(f"\nintent_of: median {median_ms:.3f} ms a batch, {LIMITS['matches']} matches")
    assert median_ms < 2.0
