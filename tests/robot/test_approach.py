"""Each approach method is an object behind one protocol (issue 28, item 2), holding what
it keeps between frames: the Navigator forwards ``lined_up`` to it and resets it."""

from __future__ import annotations

import pytest

from pfnav.robot import Navigator
from pfnav.robot.approach import BALL_RADIUS, ApproachMethod, Ditch, Stage, Univector

MEMBERS = ("direction", "watch", "reset", "lined_up")


@pytest.mark.parametrize("method,kind", [("stage", Stage), ("ditch", Ditch),
                                         ("univector", Univector)])
def test_each_method_is_an_object_that_keeps_its_own_lined_up_state(method, kind):
    nav = Navigator(approach=method)
    assert type(nav.arrival) is kind
    assert all(hasattr(nav.arrival, m) for m in MEMBERS)
    assert set(MEMBERS) <= set(dir(ApproachMethod)) | set(ApproachMethod.__annotations__)
    # 5 cm behind where its face meets a ball to be met along +x, on the line, turned
    # along it: lined up, the method's own flag, read through the Navigator.
    back = nav.robot.half + BALL_RADIUS + 0.05
    assert not nav.lined_up
    nav.step((0.75 - back, 0.65, 0.0), (0.75, 0.65), [], approach=0.0)
    assert nav.lined_up and nav.arrival.lined_up
    other = Navigator(approach=method)
    assert not other.lined_up  # not shared between Navigators
    nav.reset()
    assert not nav.lined_up and not nav.arrival.lined_up


def test_with_no_approach_the_field_itself_is_the_method():
    nav = Navigator()
    assert all(hasattr(nav.field, m) for m in MEMBERS) and nav.field.lined_up is False
    fx, fy, nearest = nav.field.direction(0.2, 0.3, 0.0, 1.0, 0.9, None, [0.6, 0.6], None, 0.0)
    assert (fx, fy, nearest) == nav.direction((0.2, 0.3, 0.0), (1.0, 0.9), [(0.6, 0.6)])
