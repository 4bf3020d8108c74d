"""Each robot's intent drawn over the match view, and the teams picked, in a real browser:
headless Chromium (Playwright) against the server on 127.0.0.1 (``static/intent.js``)."""

import json
import os
from pathlib import Path

import pytest
from test_browser import (  # (its directory is on the path: no packages here)
    SERVER_MS,
    open_page,
)

ARTEFACTS = Path(os.environ.get("PFNAV_ARTEFACTS", Path(__file__).parents[2] / "artefacts"))
#: The pitch's pixels kept in the page under a name (every pixel: a thin arrow counts).
SNAP = """(name) => {
  const c = document.getElementById("pitch");
  const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
  (window.snaps = window.snaps || {})[name] = d;
}"""
#: The share of the pitch's pixels that differ between two kept snapshots.
DIFF = """([a, b]) => {
  const x = window.snaps[a], y = window.snaps[b]; let n = 0;
  for (let k = 0; k < x.length; k += 4)
    if (x[k] !== y[k] || x[k + 1] !== y[k + 1] || x[k + 2] !== y[k + 2]) n++;
  return n / (x.length / 4);
}"""

#: A kept snapshot's pixel (r, g, b) at canvas point (px, py).
PIXEL = """([name, px, py]) => {
  const c = document.getElementById("pitch"), k = 4 * (Math.round(py) * c.width + Math.round(px));
  return Array.from(window.snaps[name].slice(k, k + 3));
}"""


class Pitch:
    """Snapshots of the pitch in the page, compared there."""

    def __init__(self, page):
        self.page, self.n = page, 0

    def snap(self) -> str:
        """Keep the pitch's pixels now; their name."""
        self.n += 1
        self.page.evaluate(SNAP, str(self.n))
        return str(self.n)

    def changed(self, a: str, b: str) -> float:
        """The share of pixels that differ between snapshots ``a`` and ``b``."""
        return self.page.evaluate(DIFF, [a, b])


def _teams_listed(page) -> None:
    page.wait_for_selector("#yellow-name option[value=univector]", state="attached",
                           timeout=2 * SERVER_MS)
    page.click("#tab-match")


@pytest.fixture(scope="module")
def page(request):
    yield from open_page(request, 1300, 900, _teams_listed)


@pytest.mark.slow
def test_the_teams_are_picked_with_their_settings_and_a_bad_one_is_named(page):
    names = page.eval_on_selector_all("#blue-name option", "os => os.map(o => o.value)")
    assert {"pfnav", "chaser", "univector", "idle"} <= set(names)
    page.select_option("#yellow-name", "univector")
    page.click("#blue-settings summary")
    far = page.locator("#blue-settings input[data-key=far]")
    assert far.get_attribute("max") == "10" and far.get_attribute("placeholder") == "1"
    far.fill("99")
    far.dispatch_event("change")
    page.wait_for_function("document.querySelector('#teams-error').textContent.includes('far')",
                           timeout=SERVER_MS)
    assert page.locator("#teams-error").inner_text().startswith("blue: ")
    far.fill("0.8")
    far.dispatch_event("change")
    page.wait_for_function("document.querySelector('#teams-error').textContent === ''",
                           timeout=SERVER_MS)
    assert page.input_value("#blue") == "pfnav[far=0.8]"
    assert page.input_value("#yellow") == "univector"
    page.fill("#seconds", "20")
    page.dispatch_event("#seconds", "change")
    # The periods: a select of 1 and 2, sent in the teams' body and the socket's query.
    assert page.eval_on_selector_all("#periods option", "os => os.map(o => o.value)") == [
        "1", "2"]
    with page.expect_request(lambda r: r.url.endswith("/api/teams")) as sent:
        page.select_option("#periods", "2")
    assert json.loads(sent.value.post_data)["periods"] == "2"
    with page.expect_websocket() as opened:
        page.click("#new-match")
    assert "periods=2" in opened.value.url and "seconds=20" in opened.value.url
    page.select_option("#periods", "1")


@pytest.mark.slow
def test_clicking_a_robot_shows_its_field_and_the_layers_toggle(page):
    page.click("#speed4")
    page.click("#play")
    page.wait_for_function("parseFloat(document.querySelector('#clock').textContent) > 1.0",
                           timeout=SERVER_MS)
    page.evaluate("window.earlier = window.pfnavIntent.lastState")
    page.wait_for_function("parseFloat(document.querySelector('#clock').textContent) > 2.5",
                           timeout=SERVER_MS)
    page.click("#pause")
    page.wait_for_function("window.pfnav.match.inflight === 0", timeout=SERVER_MS)
    state = page.evaluate("window.pfnavIntent.lastState")
    assert "20.0" not in page.locator("#clock").inner_text() and len(state["intent"]) == 6
    assert state["intent"][3]["role"] == "goalkeeper"  # yellow is univector, as picked
    pitch = Pitch(page)
    bare = pitch.snap()
    # Click the blue goalkeeper: its field is drawn over the whole pitch.
    asks = []
    page.on("request", lambda r: asks.append(r) if r.url.endswith("/api/intent/field") else 0)
    box = page.locator("#pitch").bounding_box()
    x, y = state["robots"][0][:2]
    px, py = page.evaluate(f"window.pfnav.matchView().toCanvas({x}, {y})")
    s = box["width"] / page.evaluate("document.querySelector('#pitch').width")
    page.mouse.click(box["x"] + px * s, box["y"] + py * s)
    page.wait_for_function("window.pfnavIntent.field !== null", timeout=SERVER_MS)
    assert page.evaluate("window.pfnavIntent.picked") == 0
    # The window is asked with the state's ball velocity (the ball rolled out as it moves).
    asked = json.loads(asks[0].post_data)
    assert asked["ball"] == state["ball"] and len(state["ball_velocity"]) == 2
    assert asked["ball_velocity"] == state["ball_velocity"]
    shown = pitch.snap()
    assert pitch.changed(bare, shown) > 0.5  # the heat map, where the pitch was plain
    ARTEFACTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(ARTEFACTS / "intent-match.png"))
    # Each layer off takes its drawing away.
    page.uncheck("#layer-field")
    no_field = pitch.snap()
    assert pitch.changed(shown, no_field) > 0.5 and pitch.changed(bare, no_field) < 0.1
    page.uncheck("#layer-window")
    no_window = pitch.snap()
    assert 0 < pitch.changed(no_field, no_window) < 0.1
    for name in ("goal", "approach", "direction", "role"):
        before = pitch.snap()
        page.uncheck(f"#layer-{name}")
        after = pitch.snap()
        # Drawn where the state has one (an approach only with its goal, off just now).
        if name != "approach" and any(me[name] is not None for me in state["intent"]):
            assert 0 < pitch.changed(before, after) < 0.1, name
    page.check("#layer-field")
    page.wait_for_function("window.pfnavIntent.field !== null", timeout=SERVER_MS)
    # The field alone: drawn inside the walls, never over the corner triangles.
    page.evaluate("window.pfnavRedraw()")
    alone = pitch.snap()
    assert pitch.changed(bare, alone) > 0.5
    pitch_geometry = page.evaluate("window.pfnav.pitch")
    c, (length, width) = pitch_geometry["corner"], (pitch_geometry["length"],
                                                    pitch_geometry["width"])
    for cx, cy, sx, sy in ((0, 0, 1, 1), (length, 0, -1, 1), (0, width, 1, -1),
                           (length, width, -1, -1)):
        x, y = cx + sx * 0.2 * c, cy + sy * 0.2 * c  # deep in the triangle, beyond the wall
        px, py = page.evaluate(f"window.pfnav.matchView().toCanvas({x}, {y})")
        assert page.evaluate(PIXEL, [alone, px, py]) == page.evaluate(PIXEL, [bare, px, py]), (
            "the field drawn in the corner", x, y)
    # Under the robots: each keeps its team's colour over the heat map (the scene drawn is
    # the one before the call at a restart's tick).
    drawn = page.evaluate("(restartOf(window.pfnavIntent.lastState) || {}).before || "
                          "window.pfnavIntent.lastState")
    colours = page.evaluate("window.pfnav.colors")
    for i, (x, y, _) in enumerate(drawn["robots"]):
        px, py = page.evaluate(f"window.pfnav.matchView().toCanvas({x}, {y})")
        rgb = page.evaluate(PIXEL, [alone, px, py])
        want = colours["blue" if i < 3 else "yellow"]
        assert rgb == [int(want[k:k + 2], 16) for k in (1, 3, 5)], (i, rgb, want)
    # An earlier tick (as scrubbing back draws one): its own field is asked for and drawn.
    later = page.evaluate("window.pfnavIntent.field.data.u")
    page.evaluate("drawMatch(window.earlier)")
    page.wait_for_function("window.pfnavIntent.field && window.pfnavIntent.field.key === "
                           "`0@${window.earlier.t}`", timeout=SERVER_MS)
    assert page.evaluate("window.pfnavIntent.field.data.u") != later
    for name in ("window", "goal", "approach", "direction", "role"):
        page.check(f"#layer-{name}")
    page.evaluate("window.pfnavRedraw()")
    page.wait_for_function("window.pfnavIntent.field.key === `0@${window.pfnavIntent"
                           ".lastState.t}`", timeout=SERVER_MS)
    page.wait_for_timeout(200)
    page.screenshot(path=str(ARTEFACTS / "intent-match-all-layers.png"))
    # The role labels, in the pitch and none over another (moved a line off one there):
    # drawn for a state with two blue robots on one spot, whose labels would lie on each
    # other where they were not moved apart.
    page.evaluate("""() => {
        const s = JSON.parse(JSON.stringify(window.pfnavIntent.lastState));
        s.robots[1] = [...s.robots[0]];
        s.intent[0].role = "goalkeeper"; s.intent[1].role = "defender";
        drawMatch(s);
    }""")
    labels = page.evaluate("window.pfnavIntent.labels")
    width, height = page.evaluate("[document.querySelector('#pitch').width, "
                                  "document.querySelector('#pitch').height]")
    assert len(labels) == sum(me["role"] is not None for me in
                              page.evaluate("window.pfnavIntent.lastState.intent"))
    assert {0, 1} <= {a["i"] for a in labels}
    for n, a in enumerate(labels):
        assert 0 <= a["x"] and a["x"] + a["w"] <= width and 11 <= a["y"] <= height, a
        for b in labels[n + 1:]:
            apart = a["x"] + a["w"] <= b["x"] or b["x"] + b["w"] <= a["x"]
            assert apart or abs(a["y"] - b["y"]) >= 14, (a, b)
