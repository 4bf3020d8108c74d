"""``TeamFrame``'s docstring documents each of its fields, in order, with its unit, and
the ``Strategy`` protocol names what a match calls."""

import re

from pfnav.soccer.strategy import Strategy, TeamFrame


def test_every_teamframe_field_has_its_row_in_order():
    rows = re.findall(r"^\s*\|\s*`(\w+)`\s*\|", TeamFrame.__doc__, flags=re.M)
    assert tuple(rows) == TeamFrame._fields


def test_the_strategy_protocol_says_how_it_is_made_and_called():
    doc = Strategy.__doc__
    assert "rate_hz" in doc and "robot" in doc and "reset()" in doc and "act(frame)" in doc
    assert "frame.own" in Strategy.act.__doc__ and "m/s" in Strategy.act.__doc__
