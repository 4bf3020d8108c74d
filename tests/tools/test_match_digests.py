"""tools/match_digests.py: a seeded match's digest is the same on a second run, moves with
any tick's pose, and a comparison with a file written before names the matches that differ
(exit 1), passes the same ones (exit 0), and refuses a file of other arguments or a bad
pairing in one line (exit 2)."""

import json

import pytest
from toolkit import load, run

from pfnav.soccer.match import play

ARGS = ["--seeds", "2", "--seconds", "0.5", "--pair", "pfnav", "chaser"]


def test_a_match_digest_is_the_same_twice_and_moves_with_one_tick():
    tool = load("match_digests")
    config = tool.config("pfnav", "chaser", 2, 0, 0.5)  # the late noisy camera
    assert config.noise_m > 0.0 and config.delay_ticks > 0
    first, second = play(config), play(config)
    assert tool.digest(first) == tool.digest(second)
    second.ticks.poses[7, 1, 0] += 1e-12
    assert tool.digest(first) != tool.digest(second)
    other = play(tool.config("pfnav", "chaser", 1, 0, 0.5))
    assert tool.digest(other) != tool.digest(first)


def test_the_comparison_names_a_changed_match_and_passes_the_same(tmp_path, capsys):
    tool = load("match_digests")
    before = tmp_path / "before.json"
    assert tool.main([*ARGS, "--json", str(before)]) == 0
    written = json.loads(before.read_text(encoding="utf-8"))
    assert sorted(written["digests"]) == ["pfnav v chaser #0", "pfnav v chaser #1"]
    assert tool.main([*ARGS, "--against", str(before)]) == 0
    assert "2 of 2 matches the same to the bit" in capsys.readouterr().out
    written["digests"]["pfnav v chaser #1"] = "0" * 16
    before.write_text(json.dumps(written), encoding="utf-8")
    assert tool.main([*ARGS, "--against", str(before)]) == 1
    out = capsys.readouterr().out
    assert "differs: pfnav v chaser #1" in out and "#0" not in out.split("differs")[1]


@pytest.mark.parametrize("args, key", [
    (["--pair", "pfnav", "nope"], "--pair"),
    (["--seeds", "0"], "--seeds"),
    (["--seeds", "1", "--seconds", "0.5", "--against", "/nonexistent/x.json"], "--against"),
])
def test_bad_input_is_one_line_and_exit_2(args, key):
    r = run("match_digests.py", *args)
    assert r.returncode == 2, r.stderr
    assert r.stderr.count("\n") == 1 and f"error: argument {key}" in r.stderr


def test_a_file_of_other_arguments_is_refused(tmp_path, capsys):
    tool = load("match_digests")
    other = tmp_path / "other.json"
    other.write_text(json.dumps({"args": {"seeds": 3}, "digests": {}}), encoding="utf-8")
    with pytest.raises(SystemExit) as stop:
        tool.main([*ARGS, "--against", str(other)])
    assert stop.value.code == 2
    assert "was written with" in capsys.readouterr().err
