"""The soccer package's shape (issue 28): seeded matches the same to the bit, modules sized
by what they hold, and the strategy's per-tick thresholds named, each once."""

import ast
import hashlib
import math
from pathlib import Path

import numpy as np
import pytest

import pfnav.soccer.roles as roles
from pfnav.soccer import attack, keeper, setplay
from pfnav.soccer.match import MatchConfig, play
from pfnav.soccer.referee import free_ball, kick_off
from pfnav.soccer.strategy import TeamFrame

SOCCER = Path(roles.__file__).parent

#: Seeded matches and drills that reach every part of the pfnav strategy (the roles, the
#: strike and the push, the deflection, the keeper's slide and clear, the spin, both set
#: plays, the late camera, 30 Hz, the ends swapped, its settings off), and their records'
#: digests as they were before the strategy was split into modules (issue 28), two of them
#: re-pinned under VSSReferee's rules (issue 30 item 3): the two periods now change ends at
#: half time, and at the 30 Hz match's kick-off after its goal chaser's goalkeeper place
#: goes to its robot 2, the one longest in its goal area (the referee's default). The five
#: with the attacker's defaults re-pinned for its charge (issue 30: ``charge`` 0.6 m and
#: ``contest`` 0.15 m, ``soccer/charge``); the one with its settings off turns the charge
#: off too, and is the match it was. "pfnav v chaser" re-pinned again with the charge and
#: the set plays together: chaser concedes a penalty kick at 8.35 s, taken by pfnav's
#: penalty play (issue 30 item 5; neither branch alone reached that penalty). And again
#: for ``crowd_s`` (1.5 s, ``soccer/crowd``): that penalty kick was chaser's to take, for
#: pfnav's crowd (its keeper and its attacker in its own area with the ball from 5.35 s);
#: its attacker leaves the area at 6.85 s now, and no penalty is called.
MATCHES: dict[str, tuple[dict, tuple[float, float] | None, str]] = {
    "pfnav v chaser": (dict(seconds=10, seed=0), None, "2037e1fa41514236"),
    "pfnav v pfnav, two periods": (dict(seconds=10, seed=1, yellow="pfnav", periods=2), None,
                                   "2b19665481d0ece1"),
    "late camera, lead 3": (dict(seconds=10, seed=2, noise_m=0.002, delay_ticks=2,
                                 blue="pfnav[lead=3]"), None, "ddedd6f6bd58d576"),
    "30 Hz, ends swapped, settings off": (dict(
        seconds=10, seed=3, rate_hz=30.0, blue_left=False,
        blue="pfnav[kickoff=0,deflect=0,spin=0,guard=0,contest=0.12,far=0.3,charge=0]"),
        None, "4363eb3eee06a819"),
    "free ball, left mark": (dict(seconds=4, seed=5), (0.2, 1.2), "bca29079ee64d91c"),
    "free ball, right mark": (dict(seconds=4, seed=6), (0.3, 0.1), "3fc204e5d9410a15"),
}


def _digest(result) -> str:
    h = hashlib.sha256()
    t = result.ticks
    n = len(t)
    for a in (t.times[:n], t.poses[:n], t.balls[:n], t.wheels[:n], t.scores[:n]):
        h.update(np.ascontiguousarray(a).tobytes())
    # The contacts as the physics makes them (tick, a, b, at fault): the flag for a contact
    # away from the ball (issue 30 item 7) is read, not simulated, so the pins stand.
    h.update(repr([c[:4] for c in result.contacts]).encode())
    return h.hexdigest()[:16]


@pytest.mark.parametrize("name", sorted(MATCHES))
def test_every_seeded_match_is_the_one_it_was_before_the_split(name):
    config, ball, before = MATCHES[name]
    start = free_ball(kick_off(True)[0], ball) if ball else None
    assert _digest(play(MatchConfig(**config), start=start)) == before


def _modules():
    return {p.name: p.read_text(encoding="utf-8") for p in sorted(SOCCER.glob("*.py"))}


def _lines(node: ast.FunctionDef | ast.AsyncFunctionDef) -> int:
    return (node.end_lineno or node.lineno) - node.lineno + 1


def test_soccer_modules_hold_at_most_350_lines_and_functions_at_most_60():
    long = {name: len(text.splitlines()) for name, text in _modules().items()
            if len(text.splitlines()) > 350}
    assert not long, long
    functions = {f"{name}:{node.name}": _lines(node)
                 for name, text in _modules().items() for node in ast.walk(ast.parse(text))
                 if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))
                 and _lines(node) > 60}
    assert not functions, functions


#: The modules that run each tick: the strategy's and the physics'.
PER_TICK = ("roles.py", "assign.py", "attack.py", "keeper.py", "deflection.py", "setplay.py",
            "lead.py", "physics.py", "charge.py")
#: What a per-tick function may write as a number: none, one, two, three (the robots), a
#: half. Every threshold, gain and share is a named module constant with its unit.
PLAIN = {0, 1, 2, 3, 0.5}


def test_the_per_tick_code_names_every_threshold_it_reads():
    # Construction (``__init__``: the settings' bounds) may write its numbers out.
    found = []
    for name in PER_TICK:
        tree = ast.parse((SOCCER / name).read_text(encoding="utf-8"))
        for fn in ast.walk(tree):
            if not isinstance(fn, ast.FunctionDef) or fn.name == "__init__":
                continue
            for stmt in fn.body:
                for node in ast.walk(stmt):
                    if (isinstance(node, ast.Constant) and type(node.value) in (int, float)
                            and node.value not in PLAIN):
                        found.append(f"{name}:{node.lineno} {fn.name}: {node.value!r}")
    assert not found, found


def test_the_ball_put_down_is_not_the_navigators_robot_standing_still():
    # ``STILL`` was 0.25 m/s here (a ball put down) and 0.05 m/s in the Navigator (a robot
    # standing still): one name, two thresholds.
    for name, text in _modules().items():
        assigned = {t.id for node in ast.walk(ast.parse(text)) if isinstance(node, ast.Assign)
                    for t in node.targets if isinstance(t, ast.Name)}
        assert "STILL" not in assigned, name
    assert setplay.BALL_STILL == 0.25


def test_the_strikes_cones_are_read_by_name():
    assert attack.STRIKE_HOLD._fields == ("lateral", "per_metre", "back")
    assert attack.STRIKE_HOLD == (0.05, 0.5, 0.05) and attack.STRIKE_BEGIN == (0.02, 0.3, 0.0)
    assert math.degrees(math.atan(attack.STRIKE_BEGIN.per_metre)) == pytest.approx(16.7, abs=0.1)


def test_names_importable_where_they_were():
    from pfnav.soccer.match import MatchResult, TickRecord  # noqa: F401
    from pfnav.soccer.record import FORMAT, MAX_LINE_BYTES, MAX_RECORD_TICKS  # noqa: F401
    from pfnav.soccer.roles import (  # noqa: F401
        FREE_BALL_PLAY,
        KEEPER_X,
        KICK_OFF_PLAY,
        ROLES,
        Roles,
    )

    assert ROLES == ("goalkeeper", "defender", "attacker") and KEEPER_X == keeper.KEEPER_X
    assert KICK_OFF_PLAY is setplay.KICK_OFF_PLAY and FREE_BALL_PLAY is setplay.FREE_BALL_PLAY


def test_a_threshold_is_read_from_its_module_and_the_set_plays_from_roles(monkeypatch):
    # The keeper clears a slow ball in its goal area, ahead of it: not with CLEAR_V at 0.
    own = [(0.05, 0.6, 0.0), (0.4, 0.3, 0.0), (0.8, 0.9, 0.0)]
    away = [(1.3, 0.65, 0.0), (1.3, 0.3, 0.0), (1.3, 1.0, 0.0)]
    frame = TeamFrame(0.0, own, away, [(0.0, 0.0)] * 3, [(0.0, 0.0)] * 3, (0.12, 0.7),
                      (0.05, 0.0), (0, 0))
    cleared = roles.Roles().act(frame)[0]
    monkeypatch.setattr(keeper, "CLEAR_V", 0.0)
    assert roles.Roles().act(frame)[0] != pytest.approx(cleared)
    # A moved threshold read (or monkeypatched) on roles says where it is now.
    with pytest.raises(AttributeError, match=r"is pfnav\.soccer\.attack\.PRESSURE now"):
        _ = roles.PRESSURE
    with pytest.raises(AttributeError, match="has no attribute 'PRESSURE'"):
        monkeypatch.setattr(roles, "PRESSURE", 1.0)
    # A search of set plays sets them where they always were: on pfnav.soccer.roles.
    monkeypatch.setattr(roles, "KICK_OFF_PLAY", ((0.1, -0.1, 2),))
    assert roles.Roles().kick_off_play == [(0.1, -0.1)] * 2
