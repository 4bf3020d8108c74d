"""The match view in a real browser (issue 32 items 1, 3, 4): headless Chromium (Debian's,
driven by Playwright) against the server on 127.0.0.1: the league's field drawn where the
field model puts it in every view, a scripted match's calls on the timeline, scrubbing,
an uploaded record replayed."""

import math

import pytest
from test_browser import PAGE_MS, SERVER_MS, open_page
from test_pitch_api import SCRIPTED, START

from pfnav.soccer import field
from pfnav.soccer.match import play
from pfnav.soccer.record import write_record

pytestmark = pytest.mark.slow
CX, CY = field.CENTRE


@pytest.fixture(scope="module")
def page(request):
    yield from open_page(request, 1250, 1000, lambda page: page.wait_for_function(
        "window.pfnav.plans > 0 && window.pfnav.pitch",
        timeout=2 * SERVER_MS))  # the first plan: imports, a worker


@pytest.fixture(scope="module")
def record(tmp_path_factory):
    """The scripted match (a goal at 0.08 s, a free ball at 5.08 s) as a record file."""
    return write_record(play(SCRIPTED, start=START),
                        tmp_path_factory.mktemp("pitch") / "scripted.jsonl")


def _pixel(page, canvas, view, x, y, dx=0, dy=0):
    """The colour (r, g, b) of the field point (x, y) m on ``canvas``, by the page's view
    of it (``view``: a JS expression), ``dx``, ``dy`` pixels beside it."""
    return tuple(page.evaluate(f"""() => {{
        const [px, py] = ({view}).toCanvas({x}, {y});
        const d = document.getElementById("{canvas}").getContext("2d")
            .getImageData(Math.floor(px) + {dx}, Math.floor(py) + {dy}, 1, 1).data;
        return [d[0], d[1], d[2]]; }}"""))


def _hex(page, path):
    c = page.evaluate(f"window.pfnav.colors.{path}")
    return tuple(int(c[i:i + 2], 16) for i in (1, 3, 5))


def _near(a, b, tol=40.0):
    return math.dist(a, b) <= tol


def _on_line(page, canvas, view, x, y):
    """Whether the line colour is drawn within a pixel of (x, y)."""
    line = _hex(page, "line")
    return any(_near(_pixel(page, canvas, view, x, y, dx, dy), line, 60)
               for dx in (-1, 0, 1) for dy in (-1, 0, 1))


VIEWS = {"field": "makeView(document.getElementById('field'), [1.5, 1.3])",
         "road": "makeView(document.getElementById('road'), [1.5, 1.3])",
         "pitch": "matchView()"}


@pytest.mark.parametrize("tab,canvas", [("plan", "field"), ("run", "road"), ("match", "pitch")])
def test_the_goals_areas_circle_and_corners_are_drawn_where_the_field_model_puts_them(
        page, tab, canvas):
    page.click(f"#tab-{tab}")
    view = VIEWS[canvas]
    goal = "goal.blue" if canvas == "pitch" else "goal.none"
    # In each goal's pocket, behind the line, beside the end's name: the goal's colour.
    assert _near(_pixel(page, canvas, view, -0.5 * field.GOAL_DEPTH, field.POST_LOW + 0.04),
                 _hex(page, goal), 12)
    right = "goal.yellow" if canvas == "pitch" else "goal.none"
    assert _near(_pixel(page, canvas, view, field.LENGTH + 0.05, field.POST_HIGH - 0.04),
                 _hex(page, right), 12)
    # Beside the goal, behind the goal line, and in a corner's triangle: outside the walls.
    outside = _hex(page, "outside")
    for x, y in ((-0.05, field.POST_LOW - 0.05), (0.015, 0.015),
                 (field.LENGTH - 0.015, field.WIDTH - 0.015)):
        assert _near(_pixel(page, canvas, view, x, y), outside, 12), (x, y)
    # The goal areas' edges, the centre circle, the centre line: the line colour, and 3 cm
    # off them not.
    depth, half = field.AREA_DEPTH, 0.5 * field.AREA_WIDTH
    r = field.CENTRE_RADIUS / math.sqrt(2.0)
    for x, y in ((depth, CY - 0.3), (field.LENGTH - depth, CY + 0.3), (0.07, CY - half),
                 (CX + r, CY + r), (CX - r, CY - r), (CX, 0.1)):
        assert _on_line(page, canvas, view, x, y), (canvas, x, y)
    if canvas != "field":  # the plan view's heat map is under its lines
        field_colour = _hex(page, "field")
        for x, y in ((depth + 0.03, CY - 0.3), (CX + r + 0.03, CY + r + 0.03)):
            assert _near(_pixel(page, canvas, view, x, y), field_colour, 12), (x, y)


def _open(page, path):
    page.click("#tab-match")
    # The frames of this upload (a new array), not those of a record opened before: else
    # the pause lands before the answer, which then starts play.
    page.evaluate("window.framesBefore = window.pfnav.match.frames")
    page.set_input_files("#record", str(path))
    page.wait_for_function("window.pfnav.match.source === 'record' && window.pfnav.match"
                           ".frames !== window.framesBefore && window.pfnav.match.playing",
                           timeout=SERVER_MS)
    page.click("#pause")


def _seek(page, tick):
    page.evaluate(f"""() => {{ const s = document.getElementById("scrub");
        s.value = "{tick}"; s.dispatchEvent(new Event("input")); }}""")
    page.wait_for_function(f"window.pfnav.match.shown === {tick}", timeout=PAGE_MS)


def test_the_timeline_lists_the_scripted_match_s_goal_and_foul(page, record):
    _open(page, record)
    items = page.locator("#events li")
    assert items.count() == 2
    assert items.nth(0).inner_text().startswith("0.08 s") and "goal: blue" in \
        items.nth(0).inner_text()
    assert items.nth(1).get_attribute("data-foul") == "free-ball"
    assert "5.08 s" in items.nth(1).inner_text() and "Q1" in items.nth(1).inner_text()
    assert page.locator("#timeline-bar .mark.goal").count() == 1
    assert page.locator("#timeline-bar .mark.foul").count() == 1
    # A click on the foul shows its tick: play stopped, the ghosts where the robots go.
    items.nth(1).click()
    page.wait_for_function("window.pfnav.match.shown === 304", timeout=PAGE_MS)
    assert page.locator("#referee").get_attribute("data-state") == "FREE_BALL"
    assert page.locator("#referee").inner_text().startswith("stop: free ball in Q1")
    ghost = page.evaluate("window.pfnav.match.frames[304].events[1].ball")
    stood = page.evaluate("window.pfnav.match.frames[304].events[1].before.ball")
    assert math.dist(ghost, stood) > 0.3  # put down on the mark, away from where it stuck
    ball, fieldc = _hex(page, "ball"), _hex(page, "field")
    faint = _pixel(page, "pitch", "matchView()", *ghost)
    assert not _near(faint, ball, 20) and not _near(faint, fieldc, 20)  # a ghost: between
    assert _near(_pixel(page, "pitch", "matchView()", *stood), ball, 20)
    _seek(page, 305)  # play resumed: the ball on the mark
    assert page.locator("#referee").get_attribute("data-state") == "GAME_ON"
    assert _near(_pixel(page, "pitch", "matchView()",
                        *page.evaluate("window.pfnav.match.frames[305].ball")), ball, 20)


def test_scrubbing_back_shows_an_earlier_tick(page, record):
    _open(page, record)
    _seek(page, 320)
    late = page.evaluate("window.pfnav.match.frames[320]")
    assert page.locator("#clock").inner_text().startswith(f"{late['t']:.2f} s · tick 321")
    _seek(page, 100)  # back: the ball on the centre mark again, the clock at tick 101
    early = page.evaluate("window.pfnav.match.frames[100]")
    assert page.locator("#clock").inner_text().startswith(f"{early['t']:.2f} s · tick 101")
    ball = _hex(page, "ball")
    assert _near(_pixel(page, "pitch", "matchView()", *early["ball"]), ball, 20)
    assert not _near(_pixel(page, "pitch", "matchView()", *late["ball"]), ball, 60)
    page.click("#step")
    page.wait_for_function("window.pfnav.match.shown === 101", timeout=PAGE_MS)
    page.click("#step-back")
    page.click("#step-back")
    page.wait_for_function("window.pfnav.match.shown === 99", timeout=PAGE_MS)


def test_scrubbing_a_live_match_back_and_stepping_it_on(page):
    page.click("#tab-match")
    page.click("#speed8")  # faster than the server: a few ticks a message then
    page.select_option("#blue-name", "idle")  # quick to build and to tick: the test is
    page.select_option("#yellow-name", "chaser")  # the page's
    page.click("#new-match")
    page.wait_for_function("window.pfnav.match.shown > 45", timeout=2 * SERVER_MS)  # + a build
    page.click("#pause")
    page.wait_for_function("window.pfnav.match.inflight === 0", timeout=SERVER_MS)
    ticks = page.evaluate("window.pfnav.match.ticks")
    assert ticks[0] == 0 and all(b > a for a, b in zip(ticks, ticks[1:]))
    assert page.evaluate("window.pfnav.match.frames[0].t") == 0.0  # the kick-off's state
    _seek(page, 40)  # back to an earlier tick of the played part
    assert page.locator("#clock").inner_text().split(" · ")[1].startswith(f"tick {ticks[40]}")
    assert ticks[40] < ticks[-1]
    _seek(page, len(ticks) - 1)
    page.click("#step")  # past the ticks played: one more asked of the server
    page.wait_for_function(f"window.pfnav.match.shown === {len(ticks)}", timeout=SERVER_MS)
    assert page.evaluate(f"window.pfnav.match.ticks[{len(ticks)}]") == ticks[-1] + 1
    page.click("#speed1")
    page.select_option("#blue-name", "pfnav")


def test_an_uploaded_record_replays_to_its_end_and_a_bad_one_says_why(page, record, tmp_path):
    _open(page, record)
    page.click("#speed8")
    _seek(page, 250)
    page.click("#play")
    page.wait_for_function("!window.pfnav.match.playing", timeout=SERVER_MS)  # page timers
    assert page.evaluate("window.pfnav.match.shown") == 329
    assert page.locator("#score").inner_text() == "blue 1 : 0 yellow"
    assert "(full time)" in page.locator("#clock").inner_text()
    bad = tmp_path / "bad.jsonl"
    bad.write_text("not a record\n")
    page.set_input_files("#record", str(bad))
    page.wait_for_function("document.getElementById('match-error').textContent.length > 0",
                           timeout=SERVER_MS)
    assert page.locator("#match-error").inner_text().startswith("record:1: not JSON")
    page.click("#speed1")
