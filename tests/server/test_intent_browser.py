"""Each robot's intent drawn over the match view, and the teams picked, in a real browser:
headless Chromium (Playwright) against the server on 127.0.0.1 (``static/intent.js``)."""

import os
from pathlib import Path

import pytest

from tests.server.test_browser import find_chromium

ARTEFACTS = Path(os.environ.get("PFNAV_ARTEFACTS", Path(__file__).parents[2] / "artefacts"))
#: The pitch's colours at a 60 × 52 grid of its pixels (every 12.5 px), as a flat list.
SAMPLE = """() => {
  const c = document.getElementById("pitch"), d = c.getContext("2d").getImageData(
    0, 0, c.width, c.height).data, out = [];
  for (let j = 0; j < 52; j++) for (let i = 0; i < 60; i++) {
    const k = 4 * (Math.floor((j + 0.5) * c.height / 52) * c.width + Math.floor((i + 0.5) * c.width / 60));
    out.push(d[k], d[k + 1], d[k + 2]);
  }
  return out;
}"""


def changed(a, b) -> float:
    """The share of sampled pixels whose colour differs between two samples."""
    n = len(a) // 3
    return sum(a[3 * i:3 * i + 3] != b[3 * i:3 * i + 3] for i in range(n)) / n


@pytest.fixture(scope="module")
def page(request):
    chromium = find_chromium()
    server_url = request.getfixturevalue("server_url")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium,
                                    args=["--no-sandbox", "--disable-gpu"])
        page = browser.new_page(viewport={"width": 1300, "height": 900})
        page.goto(server_url + "/")
        page.wait_for_selector("#yellow-name option[value=univector]", state="attached",
                               timeout=30_000)
        page.click("#tab-match")
        yield page
        browser.close()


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
                           timeout=10_000)
    assert page.locator("#teams-error").inner_text().startswith("blue: ")
    far.fill("0.8")
    far.dispatch_event("change")
    page.wait_for_function("document.querySelector('#teams-error').textContent === ''",
                           timeout=10_000)
    assert page.input_value("#blue") == "pfnav[far=0.8]"
    assert page.input_value("#yellow") == "univector"
    page.fill("#seconds", "20")
    page.dispatch_event("#seconds", "change")


@pytest.mark.slow
def test_clicking_a_robot_shows_its_field_and_the_layers_toggle(page):
    page.click("#speed4")
    page.click("#play")
    page.wait_for_function("parseFloat(document.querySelector('#clock').textContent) > 1.0",
                           timeout=30_000)
    page.evaluate("window.earlier = window.pfnavIntent.lastState")
    page.wait_for_function("parseFloat(document.querySelector('#clock').textContent) > 2.5",
                           timeout=30_000)
    page.click("#pause")
    page.wait_for_timeout(500)  # the last answer in flight drawn
    state = page.evaluate("window.pfnavIntent.lastState")
    assert "20.0" not in page.locator("#clock").inner_text() and len(state["intent"]) == 6
    assert state["intent"][3]["role"] == "goalkeeper"  # yellow is univector, as picked
    bare = page.evaluate(SAMPLE)
    # Click the blue goalkeeper: its field is drawn over the whole pitch.
    box = page.locator("#pitch").bounding_box()
    k = box["width"] / 1.5
    x, y = state["robots"][0][:2]
    page.mouse.click(box["x"] + x * k, box["y"] + box["height"] - y * k)
    page.wait_for_function("window.pfnavIntent.field !== null", timeout=20_000)
    assert page.evaluate("window.pfnavIntent.picked") == 0
    shown = page.evaluate(SAMPLE)
    assert changed(bare, shown) > 0.5  # the heat map, where the pitch was plain
    ARTEFACTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(ARTEFACTS / "intent-match.png"))
    # Each layer off takes its drawing away.
    page.uncheck("#layer-field")
    no_field = page.evaluate(SAMPLE)
    assert changed(shown, no_field) > 0.5 and changed(bare, no_field) < 0.1
    page.uncheck("#layer-window")
    no_window = page.evaluate(SAMPLE)
    assert 0 < changed(no_field, no_window) < 0.1
    for name in ("goal", "approach", "direction", "role"):
        before = page.evaluate(SAMPLE)
        page.uncheck(f"#layer-{name}")
        after = page.evaluate(SAMPLE)
        if name != "approach":  # an approach only where a goal is drawn (off just now)
            assert 0 < changed(before, after) < 0.1, name
    page.check("#layer-field")
    page.wait_for_function("window.pfnavIntent.field !== null", timeout=20_000)
    # An earlier tick (as scrubbing back draws one): its own field is asked for and drawn.
    later = page.evaluate("window.pfnavIntent.field.data.u")
    page.evaluate("drawMatch(window.earlier)")
    page.wait_for_function("window.pfnavIntent.field && window.pfnavIntent.field.key === "
                           "`0@${window.earlier.t}`", timeout=20_000)
    assert page.evaluate("window.pfnavIntent.field.data.u") != later
    for name in ("window", "goal", "approach", "direction", "role"):
        page.check(f"#layer-{name}")
    page.evaluate("window.pfnavRedraw()")
    page.wait_for_function("window.pfnavIntent.field.key === `0@${window.pfnavIntent"
                           ".lastState.t}`", timeout=20_000)
    page.wait_for_timeout(200)
    page.screenshot(path=str(ARTEFACTS / "intent-match-all-layers.png"))
