import asyncio
import json

import httpx
import pytest
import schemathesis
from fastapi.testclient import TestClient
from hypothesis import settings
from schemathesis.checks import not_a_server_error

from pfnav.net import free_port
from pfnav.server.app import LIMITS, create_app
from pfnav.server.work import Pool

# One pool of workers for the module's apps: each app answers only to its own Host.
POOL = Pool(LIMITS["workers"], LIMITS["work_seconds"])
app = create_app(host="127.0.0.1", port=8000, pool=POOL)
client = TestClient(app, base_url="http://127.0.0.1:8000")
SCENE = {"start": [0.2, 0.2, 0], "goal": [1.2, 1.0], "obstacles": [[0.7, 0.5]]}


def test_the_page_and_its_assets_come_from_the_package():
    page = client.get("/")
    assert page.status_code == 200 and "/static/app.js" in page.text
    assert client.get("/static/app.js").headers["content-type"].startswith("text/javascript")
    assert client.get("/static/style.css").status_code == 200
    assert client.get("/static/../app.py").status_code == 404
    assert client.get("/static/nope.js").status_code == 404
    assert "http" not in page.text.replace("http-equiv", "")  # nothing from the network


def test_plan_field_methods_and_builtins():
    assert {"paper", "subgoals"} <= {m["name"] for m in client.get("/api/methods").json()}
    assert "paper-2" in client.get("/api/scenarios").json()
    s = client.get("/api/scenarios/paper-2").json()
    r = client.post("/api/plan", json={"scenario": s}).json()
    assert r["outcome"] == "reached" and r["path"][0] == pytest.approx(s["start"][:2])
    r3 = client.post("/api/plan", json={"scenario": client.get("/api/scenarios/paper-3")
                                        .json()}).json()
    assert r3["outcome"] == "local_minimum" and r3["minimum"] is not None
    f = client.post("/api/field", json={"scenario": SCENE, "nx": 30, "ny": 26,
                                        "forces": True}).json()
    assert len(f["u"]) == 26 and len(f["u"][0]) == 30 and len(f["fx"][0]) == 30
    assert max(max(row) for row in f["u"]) <= f["ceiling"] + 1e-9


def test_a_simulated_run_comes_back_tick_by_tick():
    s = client.get("/api/scenarios/paper-1").json()
    r = client.post("/api/simulate", json={"scenario": s}).json()
    assert r["outcome"] == "reached" and len(r["per_tick"]) == r["ticks"] + 1  # and t = 0
    bad = client.post("/api/simulate", json={"scenario": {**s, "sim": {"rate_hz": 5000}}})
    assert bad.status_code == 422 and "rate_hz: at most 240" in bad.json()["detail"]
    assert client.post("/api/simulate", json={"scenario": s, "seconds": 31}).status_code == 422


def test_yaml_out_and_back():
    text = client.post("/api/yaml", json={"scenario": SCENE}).json()["yaml"]
    back = client.post("/api/load", json={"text": text}).json()["scenario"]
    first = back["obstacles"][0]
    assert back["goal"] == [1.2, 1.0]
    assert (first["center"] if isinstance(first, dict) else first) == [0.7, 0.5]


@pytest.mark.parametrize("path,body,words", [
    ("/api/plan", {"scenario": {"start": [0.2, 0.2, 0]}}, "goal: is required"),
    ("/api/plan", {"scenario": SCENE, "method": "papr"}, "unknown method 'papr'"),
    ("/api/plan", {"scenario": {**SCENE, "obstacles": [[0.02 * k + 0.1, 0.6]
                                                       for k in range(51)]}}, "at most 50"),
    ("/api/plan", {"scenario": {**SCENE, "max_steps": 10**6}}, "max_steps: at most"),
    ("/api/plan", {"scenario": "paper-1"}, None),        # a name or a path is not taken
    ("/api/plan", {"scenario": "/etc/passwd"}, None),
    ("/api/field", {"scenario": SCENE, "nx": 500}, None),
    ("/api/load", {"text": "start: [0, 0"}, "malformed YAML"),
    ("/api/load", {"text": "[1, 2]"}, "expected a mapping"),
    ("/api/load", {"text": "x" * (LIMITS["yaml_bytes"] + 1)}, None),
    ("/api/scenarios/nope", None, "unknown built-in"),
])
def test_bad_or_over_bound_requests_are_422_with_a_message(path, body, words):
    r = client.post(path, json=body) if body is not None else client.get(path)
    assert r.status_code == 422, r.text
    detail = r.json()["detail"]
    if words is not None:
        assert words in detail


@pytest.mark.slow
def test_200_concurrent_plans_on_loopback_none_lost_none_500(server_url):
    async def many():
        async with httpx.AsyncClient(base_url=server_url, timeout=60.0) as http:
            bodies = [{"scenario": {**SCENE, "goal": [1.2, 0.5 + 0.002 * k]}}
                      for k in range(200)]
            return await asyncio.gather(*(http.post("/api/plan", json=b) for b in bodies))

    answers = asyncio.run(many())
    assert len(answers) == 200 and all(a.status_code == 200 for a in answers)
    assert all(json.loads(a.text)["outcome"] for a in answers)


def test_pfnav_serve_binds_127_0_0_1_unless_told_and_says_so(monkeypatch, a_free_port):
    import uvicorn
    from typer.testing import CliRunner

    from pfnav.cli import app as cli

    seen = {}
    monkeypatch.setattr(uvicorn.Server, "run", lambda self, sockets: seen.update(
        address=sockets[0].getsockname()[:2], app=self.config.app))
    port = a_free_port
    r = CliRunner().invoke(cli, ["serve", "--port", str(port)])
    assert r.exit_code == 0, r.output
    assert seen["address"] == ("127.0.0.1", port)
    assert "listening on 127.0.0.1: this machine only" in r.stdout
    # The app it serves answers to that port's Host only.
    served = TestClient(seen["app"], base_url=f"http://127.0.0.1:{port}")
    assert served.get("/api/methods").status_code == 200
    assert served.get("/api/methods", headers={"host": "127.0.0.1:8000"}).status_code == 400
    r = CliRunner().invoke(cli, ["serve", "--port", "70000"])
    assert r.exit_code == 2 and "--port" in r.stderr


def test_pfnav_serve_on_a_port_in_use_or_a_bad_host_is_one_line_exit_2(monkeypatch):
    # The fuzz report's serve failure 5: exit 3 and uvicorn's log before.
    import socket

    from typer.testing import CliRunner

    from pfnav.cli import app as cli

    taken = socket.socket()
    taken.bind(("127.0.0.1", 0))
    taken.listen()
    try:
        r = CliRunner().invoke(cli, ["serve", "--port", str(taken.getsockname()[1])])
    finally:
        taken.close()
    assert r.exit_code == 2, r.output
    assert r.stderr.startswith("pfnav: error: --port: cannot listen on 127.0.0.1:")
    assert r.stderr.count("\n") == 1 and "in use" in r.stderr
    r = CliRunner().invoke(cli, ["serve", "--host", "256.1.1.1"])  # refused unresolved
    assert r.exit_code == 2 and r.stderr == ("pfnav: error: --host: '256.1.1.1' is not an "
                                             "IPv4 address\n")

    def no_such_name(*args, **kwargs):  # no DNS from a test: the resolver's answer
        raise socket.gaierror(socket.EAI_NONAME, "Name or service not known")

    monkeypatch.setattr(socket, "getaddrinfo", no_such_name)
    r = CliRunner().invoke(cli, ["serve", "--host", "nonsense.invalid"])
    assert r.exit_code == 2, r.output
    assert r.stderr == ("pfnav: error: --host: cannot resolve 'nonsense.invalid' (Name or "
                        "service not known)\n")


schema = schemathesis.openapi.from_asgi("/openapi.json", create_app(host="testserver", port=80,
                                                                    pool=POOL))


@pytest.mark.slow
@schema.parametrize()
@settings(max_examples=40, deadline=None)
def test_the_api_never_answers_500(case):
    case.call_and_validate(checks=[not_a_server_error])


@pytest.mark.slow
def test_ctrl_c_stops_pfnav_serve_without_a_traceback():
    # Ctrl-C pressed twice (uvicorn's forced exit) cancelled its lifespan task (the app
    # has no start-up or shut-down work) mid-wait, and it logged a traceback; three
    # runs, at different moments of the start.
    import signal
    import socket
    import subprocess
    import sys
    import time

    code = "import sys; sys.argv[0] = 'pfnav'; from pfnav.cli import main; main()"
    for wait in (0.2, 0.5, 1.0):
        port = free_port(socket.SOCK_STREAM)
        p = subprocess.Popen([sys.executable, "-c", code, "serve", "--port", str(port)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            assert p.stdout is not None
            first = p.stdout.readline()  # said where it listens: uvicorn starts
            time.sleep(wait)
            p.send_signal(signal.SIGINT)
            time.sleep(0.05)
            p.send_signal(signal.SIGINT)  # pressed twice: uvicorn's forced exit
            out, err = p.communicate(timeout=20.0)
        finally:
            p.kill()
        assert "pfnav viewer on" in first
        assert "Traceback" not in err and "ERROR" not in err, err
        assert p.returncode in (0, 130), (p.returncode, err)


# --- issue 27: the fuzz report's S1–S5 and serve failures 1–5 -----------------------------

WS = "ws://127.0.0.1:8000/ws/match"


def refused_with(ws) -> tuple[dict, int]:
    """The error message a socket got, and the code it was closed with."""
    from starlette.websockets import WebSocketDisconnect

    message = ws.receive_json()
    with pytest.raises(WebSocketDisconnect) as closed:
        ws.receive_json()
    return message, closed.value.code


@pytest.mark.parametrize("spec", ["this:x", "pfx_ws_side:Team", "logging:basicConfig",
                                  "unittest.mock:MagicMock", ".foo:Bar", "::",
                                  "pfx_ws_side:Team[far=1]"])
def test_s1_a_match_never_imports_what_the_query_names(spec, tmp_path, monkeypatch):
    import sys

    (tmp_path / "pfx_ws_side.py").write_text(
        f"open({str(tmp_path / 'PWNED')!r}, 'w').write('ran')\nclass Team: pass\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    before = set(sys.modules)
    with client.websocket_connect(f"{WS}?blue={spec}") as ws:
        message, code = refused_with(ws)
    assert code == 1008
    assert message["error"].startswith("blue: ") and "only a registered strategy" in message[
        "error"]
    # The same answer whether the module exists or not, and nothing was imported or run.
    assert "cannot import" not in message["error"] and "has no" not in message["error"]
    assert not (tmp_path / "PWNED").exists()
    assert {"this", "pfx_ws_side"} & (set(sys.modules) - before) == set()


def test_s1_registered_strategies_with_settings_play():
    with client.websocket_connect(f"{WS}?blue=pfnav[far=0.5]&yellow=idle&seconds=1") as ws:
        ws.send_json({"ticks": 3})
        assert ws.receive_json()["t"] == pytest.approx(3 / 60)
    with client.websocket_connect(f"{WS}?yellow=chasr") as ws:
        message, code = refused_with(ws)
    assert "did you mean 'chaser'" in message["error"] and code == 1008


@pytest.mark.parametrize("origin,ok", [
    ("http://evil.example", False), ("http://127.0.0.1:8001", False),
    ("null", False), ("http://127.0.0.1.evil.example:8000", False),
    ("http://127.0.0.1:8000", True), ("http://localhost:8000", True),
    ("http://[::1]:8000", True), (None, True),  # no Origin: not a browser (see guard.py)
])
def test_s2_the_socket_takes_only_the_pages_own_origin(origin, ok):
    from starlette.websockets import WebSocketDisconnect

    headers = {} if origin is None else {"origin": origin}
    if not ok:
        with pytest.raises(WebSocketDisconnect) as refused:
            with client.websocket_connect(f"{WS}?seconds=1", headers=headers):
                pass
        assert refused.value.code == 1008
        return
    with client.websocket_connect(f"{WS}?seconds=1", headers=headers) as ws:
        ws.send_json({"ticks": 1})
        assert ws.receive_json()["t"] > 0


@pytest.mark.parametrize("host,status", [
    ("attacker.example", 400), ("attacker.example:8000", 400), ("127.0.0.1", 400),
    ("127.0.0.1:8001", 400), ("localhost.evil:8000", 400), ("", 400),
    ("127.0.0.1:8000", 200), ("localhost:8000", 200), ("LOCALHOST:8000", 200),
    ("[::1]:8000", 200),
])
def test_s3_every_route_answers_only_its_own_host(host, status):
    for path in ("/", "/api/methods", "/api/scenarios/paper-1", "/openapi.json"):
        assert client.get(path, headers={"host": host}).status_code == status, path
    r = client.post("/api/plan", json={"scenario": SCENE}, headers={"host": host})
    assert r.status_code == (status if status != 200 else 200)


def test_s3_the_socket_answers_only_its_own_host_too():
    from starlette.websockets import WebSocketDisconnect

    with pytest.raises(WebSocketDisconnect) as refused:
        with client.websocket_connect("ws://attacker.example:8000/ws/match",
                                      headers={"origin": "http://attacker.example:8000"}):
            pass
    assert refused.value.code == 1008


def test_s3_the_host_given_to_serve_is_answered_too():
    other = TestClient(create_app(host="viewer.lan", port=9000, pool=POOL),
                       base_url="http://viewer.lan:9000")
    assert other.get("/api/methods").status_code == 200
    assert other.get("/api/methods", headers={"host": "localhost:9000"}).status_code == 200
    assert other.get("/api/methods", headers={"host": "viewer.lan:8000"}).status_code == 400
    v6 = TestClient(create_app(host="::1", port=9000, pool=POOL), base_url="http://[::1]:9000")
    assert v6.get("/api/methods").status_code == 200


def test_s5_a_body_over_1_mib_is_413_before_it_is_parsed():
    big = json.dumps({"scenario": {**SCENE, "obstacles": [[0.5, 0.6]] * 100_000}})
    assert len(big) > LIMITS["body_bytes"]
    r = client.post("/api/plan", content=big, headers={"content-type": "application/json"})
    assert r.status_code == 413 and "at most 1048576 bytes" in r.json()["detail"]

    def streamed():  # no Content-Length: counted as it comes
        for _ in range(40):
            yield b" " * 32_768

    r = client.post("/api/yaml", content=streamed(), headers={"content-type":
                                                              "application/json"})
    assert r.status_code == 413
    lying = client.post("/api/yaml", content=b"{}", headers={"content-length": "99999999999"})
    assert lying.status_code == 413
    endless = client.post("/api/yaml", content=b"{}", headers={"content-length": "9" * 5000})
    assert endless.status_code == 413  # more digits than int() reads: still a 413


def test_s5_obstacles_are_counted_before_the_scenario_is_built():
    import time

    body = {"scenario": {**SCENE, "obstacles": [[0.5, 0.6]] * 40_000}}  # 0.5 MB
    started = time.perf_counter()
    r = client.post("/api/yaml", json=body)
    took = time.perf_counter() - started
    assert r.status_code == 422 and r.json()["detail"] == "obstacles: at most 50 here (got 40000)"
    assert took < 1.0, took  # the whole list was validated first: 0.8 s for 40,000


def slow_subgoals_body() -> dict:
    """The fuzz report's slow plan: subgoals, 50 robots on a 1,000 m field (15 s there)."""
    import numpy as np

    rng = np.random.default_rng(0)
    return {"method": "subgoals", "scenario": {
        "start": [1, 1, 0], "goal": [999, 999], "max_steps": 20000,
        "field": {"size": [1000, 1000], "walls": {"eta": 1, "d0": 1}},
        "obstacles": rng.uniform(50, 950, size=(50, 2)).round(3).tolist()}}


@pytest.mark.slow
def test_s5_a_plan_past_the_time_budget_is_stopped_and_the_server_goes_on():
    import time

    pool = Pool(1, budget_s=1.0)
    quick = TestClient(create_app(pool=pool), base_url="http://127.0.0.1:8000")
    try:
        assert quick.post("/api/plan", json={"scenario": SCENE}).status_code == 200  # warm
        started = time.perf_counter()
        r = quick.post("/api/plan", json=slow_subgoals_body())
        took = time.perf_counter() - started
        assert r.status_code == 422 and "budget of 1 s" in r.json()["detail"]
        assert took < 3.0, took
        # The worker was replaced: the next plan is answered.
        assert quick.post("/api/plan", json={"scenario": SCENE}).json()["outcome"] == "reached"
    finally:
        pool.close()


def test_s5_random_walk_stays_within_its_step_budget():
    # A walk was appended whole past the budget (10 × max_steps): 13,276 steps for a
    # max_steps of 100 with δ = 1e-5; the fuzz report saw 504,018 against 20,000.
    s = client.get("/api/scenarios/paper-3").json()
    s = {**s, "max_steps": 100, "params": {**s["params"], "delta": 1e-5}}
    r = client.post("/api/plan", json={"scenario": s, "method": "random-walk"}).json()
    assert r["outcome"] == "step_limit" and r["steps"] <= 10 * 100 + 1


def test_serve_4_a_422_never_echoes_the_input():
    r = client.post("/api/load", json={"text": "x" * 300_000})
    assert r.status_code == 422 and len(r.content) < 1_000
    r = client.post("/api/plan", json={"scenario": SCENE, "method": ["y" * 200_000]})
    assert r.status_code == 422 and len(r.content) < 1_000
    r = client.post("/api/field", json={"scenario": SCENE, "nx": "z" * 100_000})
    assert r.status_code == 422 and len(r.content) < 1_000
    r = client.post("/api/yaml", json={"scenario": {**SCENE, "k" * 100_000: 1}})
    assert r.status_code == 422 and len(r.content) < 1_000


@pytest.mark.parametrize("path,body", [
    ("/api/plan", '{"scenario": NaN}'),
    ("/api/field", '{"scenario": {"start": [0.2, 0.2, 0], "goal": [1.2, 1]}, "nx": NaN}'),
    ("/api/field", '{"scenario": {"start": [0.2, 0.2, 0], "goal": [1.2, 1]}, "ny": Infinity}'),
    ("/api/simulate", '{"scenario": {"start": [0.2, 0.2, 0], "goal": [1.2, 1]}, '
                      '"seconds": Infinity}'),
    ("/api/simulate", '{"scenario": {"start": [0.2, 0.2, 0], "goal": [1.2, 1]}, '
                      '"seconds": NaN}'),
    ("/api/plan", '{"scenario": {"start": [0.2, 0.2, 0], "goal": [1.2, 1]}, "method": NaN}'),
    ("/api/load", '{"text": NaN}'),
    ("/api/yaml", '{"scenario": -Infinity}'),
    ("/api/plan", '{"scenario": {"start": [NaN, 0.2, 0], "goal": [1.2, 1]}}'),
])
def test_serve_1_nan_or_infinity_anywhere_is_a_422_with_a_message(path, body):
    r = client.post(path, content=body, headers={"content-type": "application/json"})
    assert r.status_code == 422, r.text
    detail = r.json()["detail"]
    assert detail and ("finite" in detail if isinstance(detail, str) else detail[0]["msg"])


def match(query: str = "seconds=60"):
    return client.websocket_connect(f"{WS}?{query}")


@pytest.mark.parametrize("send,code,words", [
    (lambda ws: ws.send_text("not json"), 1008, "expected JSON"),
    (lambda ws: ws.send_bytes(b"\x00\x01"), 1003, "binary"),
    (lambda ws: ws.send_text('{"ticks": ' + "9" * 400 + "}"), 1008, "ticks: expected"),
    (lambda ws: ws.send_text("[" * 100_000), 1008, "at most 1024 characters"),
    (lambda ws: ws.send_text("[" * 1000), 1008, "expected JSON"),
    (lambda ws: ws.send_text('{"ticks": NaN}'), 1008, "expected JSON"),
    (lambda ws: ws.send_text('{"ticks": "5"}'), 1008, "ticks: expected"),
    (lambda ws: ws.send_text('{"ticks": 1.5}'), 1008, "ticks: expected"),
    (lambda ws: ws.send_text('{"ticks": -1}'), 1008, "ticks: expected"),
    (lambda ws: ws.send_text('{"ticks": true}'), 1008, "ticks: expected"),
    (lambda ws: ws.send_text("[1]"), 1008, "an object"),
    (lambda ws: ws.send_text('{"ticks": 1, "eval": 2}'), 1008, "an object"),
])
def test_serve_2_a_bad_message_is_an_error_and_a_clean_close(send, code, words):
    with match() as ws:
        ws.send_json({"ticks": 2})
        assert ws.receive_json()["t"] > 0
        send(ws)
        message, closed = refused_with(ws)
    assert words in message["error"] and closed == code


def test_serve_2_a_finished_match_closes_its_socket_with_1000():
    from starlette.websockets import WebSocketDisconnect

    with match("seconds=1") as ws:
        states = []
        while not (states and states[-1]["over"]):
            ws.send_json({"ticks": 240})
            states.append(ws.receive_json())
        assert len(states) == 1 and states[0]["t"] == pytest.approx(1.0)
        with pytest.raises(WebSocketDisconnect) as closed:
            ws.receive_json()
    assert closed.value.code == 1000


def test_s4_at_most_4_matches_at_once_and_every_exit_frees_a_place():
    from contextlib import ExitStack

    assert LIMITS["matches"] == 4
    with ExitStack() as stack:
        open_ = [stack.enter_context(match()) for _ in range(4)]
        for ws in open_:
            ws.send_json({"ticks": 1})
            ws.receive_json()
        with match() as fifth:
            message, code = refused_with(fifth)
        assert "at most 4 live matches" in message["error"] and code == 1013
        assert app.state.live["matches"] == 4
    # Every way out gives the place back: a client gone, a bad strategy, a bad message, a
    # finished match.
    for _ in range(3):
        with match("blue=os:system") as ws:
            refused_with(ws)
        with match() as ws:
            ws.send_text("nope")
            refused_with(ws)
        with match("seconds=0.05") as ws:
            ws.send_json({"ticks": 240})
            assert ws.receive_json()["over"]
    assert app.state.live["matches"] == 0
    with ExitStack() as stack:
        for _ in range(4):
            stack.enter_context(match()).send_json({"ticks": 1})
    assert app.state.live["matches"] == 0


@pytest.mark.slow
def test_s4_with_4_matches_playing_every_route_still_answers(server_url):
    # Four sockets each asking for 240 ticks as fast as answered, the most a page can
    # ask; meanwhile GET /api/methods, timed. Before, the ticks ran on the event loop and
    # every request waited for them (3.3 s with 50 sockets). The bound asserted is loose
    # (1 s, for a loaded CI machine); the median and the largest are printed (the note
    # has the numbers measured).
    import statistics
    import time

    import websockets

    ws_url = server_url.replace("http", "ws") + "/ws/match?seconds=600"

    async def play(stop):
        async with websockets.connect(ws_url, origin=server_url) as ws:
            while not stop.is_set():
                await ws.send(json.dumps({"ticks": 240}))
                json.loads(await ws.recv())

    async def measure():
        stop = asyncio.Event()
        players = [asyncio.create_task(play(stop)) for _ in range(4)]
        await asyncio.sleep(1.0)
        waits = []
        async with httpx.AsyncClient(base_url=server_url, timeout=10.0) as http:
            for _ in range(30):
                started = time.perf_counter()
                assert (await http.get("/api/methods")).status_code == 200
                waits.append(time.perf_counter() - started)
                await asyncio.sleep(0.05)
        stop.set()
        await asyncio.gather(*players)
        return waits

    waits = asyncio.run(measure())
    print(f"\nGET /api/methods with 4 matches playing: median "
          f"{1e3 * statistics.median(waits):.1f} ms, largest {1e3 * max(waits):.1f} ms")
    assert max(waits) < 1.0


def test_the_test_client_raises_no_deprecation_warning():
    # starlette's TestClient warns (StarletteDeprecationWarning) when it finds httpx but
    # not httpx2; the test extra now installs httpx2. Skipped in an environment made
    # before that (pip install ".[test]" again).
    import subprocess
    import sys

    pytest.importorskip("httpx2")
    r = subprocess.run([sys.executable, "-W", "error::DeprecationWarning", "-c",
                        "import fastapi.testclient"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-500:]


def test_s4_an_idle_match_is_closed_and_gives_its_place_back():
    idle = create_app(pool=POOL, matches=1, idle_s=0.3)
    quiet = TestClient(idle, base_url="http://127.0.0.1:8000")
    with quiet.websocket_connect(f"{WS}?seconds=5") as ws:
        ws.send_json({"ticks": 1})
        ws.receive_json()
        message, code = refused_with(ws)  # nothing sent for 0.3 s
    assert "no message for 0.3 s" in message["error"] and code == 1001
    assert idle.state.live["matches"] == 0
    with quiet.websocket_connect(f"{WS}?seconds=5") as ws:
        ws.send_json({"ticks": 1})
        assert ws.receive_json()["t"] > 0
