"""The viewer in a real browser: headless Chromium (Debian's ``chromium``, driven by
Playwright) against the server on 127.0.0.1."""

import math
import os
import shutil
import statistics
from pathlib import Path

import pytest

ARTEFACTS = Path(os.environ.get("PFNAV_ARTEFACTS", Path(__file__).parents[2] / "artefacts"))
#: Set (to anything but "" or "0") where the browser tests must run: .ci/run sets it.
REQUIRE = "PFNAV_REQUIRE_BROWSER"
#: How long a browser test waits on the server's work (ms): a record read, a match's ticks,
#: a field, on a loaded 2-core CI machine. A wait returns as soon as its condition holds,
#: so a generous bound costs a passing test nothing.
SERVER_MS = 30_000
#: How long it waits on the page's own work (ms): a redraw after a click or a seek.
PAGE_MS = 10_000


def find_chromium(which=shutil.which, environ=os.environ):
    """Debian's chromium on the PATH; where there is none, the tests skip, saying why, or
    fail where ``PFNAV_REQUIRE_BROWSER`` is set (CI, which installs it)."""
    found = which("chromium") or which("chromium-browser")
    if found is not None:
        return found
    reason = ("no chromium on the PATH, so the browser tests do not run (apt-get install "
              "chromium; .ci/run installs it)")
    if environ.get(REQUIRE, "") not in ("", "0"):
        pytest.fail(f"{reason}, and {REQUIRE} is set")
    pytest.skip(reason)


def open_page(request, width: int, height: int, ready):
    """A page of the viewer in headless chromium at ``width`` × ``height``, given once
    ``ready(page)`` has waited for what the module's tests need (a generator for a
    module fixture to ``yield from``); chromium is looked for before the server starts."""
    chromium = find_chromium()  # before the server starts: nothing to start without it
    server_url = request.getfixturevalue("server_url")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium,
                                    args=["--no-sandbox", "--disable-gpu"])
        page = browser.new_page(viewport={"width": width, "height": height})
        page.goto(server_url + "/")
        ready(page)
        yield page
        browser.close()


@pytest.fixture(scope="module")
def page(request):
    yield from open_page(request, 1200, 800, lambda page: page.wait_for_function(
        "window.pfnav.plans > 0 && window.pfnav.state.field !== null",
        timeout=2 * SERVER_MS))  # the first plan: imports, a worker


def _canvas_point(page, x, y):
    """Screen coordinates of the field point (x, y) m, by the page's own view of the field
    (which leaves room around it for the league's goals)."""
    box = page.locator("#field").bounding_box()
    px, py = page.evaluate(f"window.pfnav.toCanvas({x}, {y})")
    return box["x"] + 1 + px, box["y"] + 1 + py  # inside the canvas' 1 px border


def _drag(page, start, end, steps=25):
    page.mouse.move(*start)
    page.mouse.down()
    for i in range(1, steps + 1):
        t = i / steps
        page.mouse.move(start[0] + t * (end[0] - start[0]), start[1] + t * (end[1] - start[1]))
        page.wait_for_timeout(16)
    page.mouse.up()
    page.wait_for_function("!window.pfnav.state.planBusy && window.pfnav.state.pendingSince"
                           " === null", timeout=SERVER_MS)


@pytest.mark.slow
def test_dragging_the_ball_redraws_the_path_and_the_outcome(page):
    before = page.evaluate("window.pfnav.state.plan.path")
    text = page.locator("#outcome").inner_text()
    assert text.startswith("paper: reached")
    goal = page.evaluate("window.pfnav.state.scenario.goal")
    page.evaluate("window.pfnav.latencies.length = 0")
    _drag(page, _canvas_point(page, *goal), _canvas_point(page, goal[0] + 0.3, goal[1] - 0.25))
    after = page.evaluate("window.pfnav.state.plan.path")
    moved = page.evaluate("window.pfnav.state.scenario.goal")
    assert moved[0] > goal[0] + 0.25
    assert after[-1] != before[-1] and math.dist(after[-1], moved) < 0.05
    assert page.locator("#outcome").inner_text() != text
    lat = sorted(page.evaluate("window.pfnav.latencies"))
    p95 = lat[min(len(lat) - 1, int(0.95 * len(lat)))]
    print(f"\nthe path redrawn after the mouse moves: {len(lat)} redraws, median "
          f"{statistics.median(lat):.1f} ms, p95 {p95:.1f} ms (target ≤ 50 ms)")
    assert len(lat) >= 5 and p95 < 2000  # it keeps up; the 50 ms is reported, not timed


@pytest.mark.slow
def test_dragging_a_robot_moves_it_and_the_plan_follows(page):
    robot = page.evaluate("window.pfnav.state.scenario.obstacles[2].center")
    plans = page.evaluate("window.pfnav.plans")
    _drag(page, _canvas_point(page, *robot), _canvas_point(page, robot[0], robot[1] + 0.2),
          steps=10)
    moved = page.evaluate("window.pfnav.state.scenario.obstacles[2].center")
    assert moved[1] == pytest.approx(robot[1] + 0.2, abs=0.02)
    assert page.evaluate("window.pfnav.plans") > plans


@pytest.mark.slow
def test_switching_the_method_replans_and_a_screenshot_is_kept(page):
    page.select_option("#method", "subgoals")
    page.wait_for_function("document.querySelector('#outcome').textContent"
                           ".startsWith('subgoals:')", timeout=SERVER_MS)
    assert not page.locator("#run-view").is_visible()  # one view at a time
    assert not page.locator("#match-view").is_visible()
    ARTEFACTS.mkdir(parents=True, exist_ok=True)
    shot = ARTEFACTS / "viewer.png"
    page.screenshot(path=str(shot))
    assert shot.stat().st_size > 10_000


@pytest.mark.slow
def test_a_live_match_plays_over_the_websocket(page):
    page.click("#tab-match")
    page.click("#speed4")
    page.click("#play")
    page.wait_for_function("parseFloat(document.querySelector('#clock').textContent) > 1.0",
                           timeout=SERVER_MS)
    page.click("#pause")
    assert page.locator("#score").inner_text().startswith("blue ")
    assert "attacker" in page.locator("#roles").inner_text()


@pytest.mark.slow
def test_a_simulated_run_plays_back(page):
    page.click("#tab-run")
    page.click("#run-speed4")
    page.click("#simulate")
    page.wait_for_function("document.querySelector('#run-outcome').textContent.length > 0",
                           timeout=SERVER_MS)
    assert page.locator("#run-outcome").inner_text().split()[0] in (
        "reached", "collision", "local", "timeout")
    assert float(page.locator("#run-clock").inner_text().split()[0]) > 0.0


def test_without_chromium_the_browser_tests_skip_unless_they_are_required():
    assert find_chromium(lambda name: "/opt/x/" + name, {}) == "/opt/x/chromium"
    assert find_chromium(lambda name: None if name == "chromium" else "/b/" + name,
                         {}) == "/b/chromium-browser"
    for environ in ({}, {REQUIRE: ""}, {REQUIRE: "0"}):
        with pytest.raises(pytest.skip.Exception, match="no chromium on the PATH"):
            find_chromium(lambda name: None, environ)
    with pytest.raises(pytest.fail.Exception, match=f"{REQUIRE} is set"):
        find_chromium(lambda name: None, {REQUIRE: "1"})
