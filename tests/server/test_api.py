import asyncio
import json

import httpx
import pytest
import schemathesis
from fastapi.testclient import TestClient
from hypothesis import settings
from schemathesis.checks import not_a_server_error

from pfnav.server.app import LIMITS, app

client = TestClient(app)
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


def test_pfnav_serve_binds_127_0_0_1_unless_told_and_says_so(monkeypatch):
    import uvicorn
    from typer.testing import CliRunner

    from pfnav.cli import app as cli

    seen = {}
    monkeypatch.setattr(uvicorn, "run", lambda web, host, port, **kw: seen.update(
        host=host, port=port))
    r = CliRunner().invoke(cli, ["serve"])
    assert r.exit_code == 0, r.output
    assert seen == {"host": "127.0.0.1", "port": 8000}
    assert "listening on 127.0.0.1: this machine only" in r.stdout
    r = CliRunner().invoke(cli, ["serve", "--port", "70000"])
    assert r.exit_code == 2 and "--port" in r.stderr


schema = schemathesis.openapi.from_asgi("/openapi.json", app)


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
        s = socket.socket()
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
        s.close()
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
