import json
import os
import re
import subprocess
import sys
import threading
import tracemalloc
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from pfnav.cli import app
from pfnav.errors import PfnavError
from pfnav.soccer import record
from pfnav.soccer.match import MatchConfig, MatchResult, play
from pfnav.soccer.record import FORMAT, printable, read_record, write_record

runner = CliRunner()


def run(*args):
    return runner.invoke(app, list(args))


@pytest.fixture(scope="module")
def played():
    return play(MatchConfig(seconds=2.0, seed=1, blue="pfnav", yellow="chaser"))


def test_a_record_reads_back_as_it_was_played(played, tmp_path):
    rec = read_record(write_record(played, tmp_path / "m.jsonl"))
    assert rec.poses.shape == (120, 6, 3) and rec.wheels.shape == (120, 6, 2)
    assert rec.times[0] == pytest.approx(1 / 60, abs=1e-6) and rec.times[-1] == 2.0
    t, poses, ball, wheels, score = played.ticks[57]
    assert rec.poses[57] == pytest.approx(np.array(poses), abs=1e-6)
    assert rec.balls[57] == pytest.approx(ball, abs=1e-6)
    assert rec.wheels[57] == pytest.approx(np.array(wheels), abs=1e-6)
    assert rec.teams == ("pfnav", "chaser")
    assert rec.report == played.report(timing=False)


def _lines(played, tmp_path):
    return write_record(played, tmp_path / "m.jsonl").read_text().splitlines()


@pytest.mark.parametrize("edit,words", [
    (lambda ls: ["not json"] + ls[1:], ":1: not JSON"),
    (lambda ls: [json.dumps({"format": "other"})] + ls[1:], "format: expected"),
    (lambda ls: [ls[0].replace('"version": 1', '"version": 9')] + ls[1:], "version"),
    (lambda ls: ls[:1] + ["[1, 2]"] + ls[2:], ":2: expected a JSON object"),
    (lambda ls: ls[:1] + [ls[1].replace('"ball"', '"bal"')] + ls[2:], ":2: ball: missing"),
    (lambda ls: ls[:1] + [ls[1].replace('"t":', '"t":"x","u":')] + ls[2:], "t: expected"),
    (lambda ls: ls[:2] + [json.dumps({"t": 1, "robots": [[0, 0, 0]], "ball": [0, 0],
                                      "wheels": [[0, 0]] * 6, "score": [0, 0]})] + ls[3:],
     ":3: robots: expected 6 x 3 finite numbers"),
    (lambda ls: ls[:2] + [ls[2].replace('"ball":[', '"ball":[NaN,')] + ls[3:], "ball"),
    (lambda ls: ls + [ls[1]], "a line after the report"),
    (lambda ls: [], "empty"),
])
def test_a_bad_record_is_one_line_naming_the_line_and_key(played, tmp_path, edit, words):
    path = tmp_path / "bad.jsonl"
    path.write_text("\n".join(edit(_lines(played, tmp_path))) + "\n")
    with pytest.raises(PfnavError, match=words) as info:
        read_record(path)
    assert "\n" not in str(info.value)


def test_missing_binary_and_folder_records(tmp_path):
    with pytest.raises(PfnavError, match="cannot read"):
        read_record(tmp_path / "none.jsonl")
    (tmp_path / "b.jsonl").write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(PfnavError):
        read_record(tmp_path / "b.jsonl")
    with pytest.raises(PfnavError, match="folder"):
        read_record(tmp_path)


def test_the_header_names_the_format_and_the_match(played, tmp_path):
    head = json.loads(_lines(played, tmp_path)[0])
    assert head["format"] == FORMAT and head["seed"] == 1 and head["blue"] == "pfnav"


# -- reading streams, from regular files only (issue 27, item 10) -------------------------

TICK = {"t": 1.0, "robots": [[0.3, 0.6, 0.0]] * 6, "ball": [0.75, 0.65],
        "wheels": [[0.0, 0.0]] * 6, "score": [0, 0]}


def _long_record(played, path, ticks):
    """A record of ``ticks`` compact tick lines under a real record's header and report."""
    head, *_, tail = write_record(played, path).read_text().splitlines()
    line = json.dumps(TICK, separators=(",", ":"))
    with open(path, "w") as out:
        out.write(head + "\n")
        for _ in range(ticks):
            out.write(line + "\n")
        out.write(tail + "\n")
    return path


def test_reading_a_long_record_takes_its_arrays_memory_not_its_texts(played, tmp_path):
    # Before: every tick as nested Python lists, then np.array (about 2 kB a tick, seven
    # times the arrays). Now: a line at a time into arrays sized by a first pass.
    assert played.score == [0, 0]
    path = _long_record(played, tmp_path / "long.jsonl", 20_000)
    tracemalloc.start()
    try:
        rec = read_record(path)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    arrays = sum(a.nbytes for a in (rec.times, rec.poses, rec.balls, rec.wheels, rec.scores))
    assert rec.poses.shape == (20_000, 6, 3) and arrays == 20_000 * 280
    assert peak < arrays + 3 * 2**20, (peak, arrays)


def test_a_record_longer_than_the_limits_is_one_line(played, tmp_path, monkeypatch):
    path = _long_record(played, tmp_path / "long.jsonl", 60)
    monkeypatch.setattr(record, "MAX_RECORD_TICKS", 50)
    with pytest.raises(PfnavError, match="62 lines; a record is read up to 50 ticks"):
        read_record(path)
    monkeypatch.setattr(record, "MAX_LINE_BYTES", 100)
    monkeypatch.setattr(record, "MAX_RECORD_TICKS", 100)
    with pytest.raises(PfnavError, match=":1: a line longer than 100 bytes"):
        read_record(path)


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="FIFOs are POSIX's")
def test_a_fifo_is_refused_not_waited_on(tmp_path):
    fifo = tmp_path / "f.jsonl"
    os.mkfifo(fifo)
    seen: list = []
    reader = threading.Thread(target=lambda: seen.append(_error(fifo)), daemon=True)
    reader.start()
    reader.join(timeout=10)
    assert not reader.is_alive(), "read_record blocked on a FIFO"
    assert "not a regular file" in seen[0]


def _error(path) -> str:
    try:
        read_record(path)
    except PfnavError as exc:
        return str(exc)
    return ""


@pytest.mark.skipif(not Path("/proc/self/mem").exists(), reason="Linux's /dev and /proc")
def test_devices_and_proc_files_are_one_line_and_exit_2(tmp_path):
    assert "not a regular file" in _error("/dev/zero")
    assert "cannot read" in _error("/proc/self/mem")  # regular, of size 0: EIO on read
    assert "is a folder" in _error(tmp_path)
    for path in ("/dev/zero", "/proc/self/mem", str(tmp_path)):
        _one_line_exit_2(run("replay", path))


def _one_line_exit_2(r, words=""):
    assert r.exit_code == 2, (r.exit_code, r.output, r.exception)
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("pfnav: error: "), r.stderr
    assert words in lines[0] and "Traceback" not in r.output
    return lines[0]


# -- bad records: one line, exit 2, never an internal error --------------------------------

DEEP = "[" * 100_000 + "]" * 100_000


def _report_with(played, **changes):
    rep = played.report(timing=False)
    rep.update(changes)
    return json.dumps({"report": rep})


def _tick(**changes):
    return json.dumps({**TICK, **changes}).replace('"1e400"', "1" + "0" * 400)


BAD = [  # (what the lines become, words in the error)
    (lambda ls, p: ls[:1] + [_tick(t="1e400")] + ls[2:], ":2: t: expected a time"),
    (lambda ls, p: ls[:1] + [_tick(t=None)] + ls[2:], ":2: t: expected a time"),
    (lambda ls, p: ls[:1] + [_tick(score=["1e400", 0])] + ls[2:], ":2: score: expected 2 "
     "whole numbers"),
    (lambda ls, p: ls[:1] + [_tick(score=[float("nan"), 0])] + ls[2:], ":2: score"),
    (lambda ls, p: ls[:1] + [_tick(score=[1e300, -1e300])] + ls[2:], ":2: score"),
    (lambda ls, p: ls[:1] + [_tick(score=[True, 0])] + ls[2:], ":2: score"),
    (lambda ls, p: ls[:1] + [_tick(robots=[[0.3, 0.6, "1e400"]] * 6)] + ls[2:],
     ":2: robots: expected 6 x 3 finite numbers"),
    (lambda ls, p: ls[:1] + [_tick(robots=[[0.3, 0.6, "0"]] * 6)] + ls[2:], ":2: robots"),
    (lambda ls, p: ls[:1] + [_tick(wheels=[[0, None]] * 6)] + ls[2:], ":2: wheels"),
    (lambda ls, p: ls[:1] + [_tick(ball=[True, 0.5])] + ls[2:], ":2: ball"),
    (lambda ls, p: ls[:5] + [_tick(wheels=[[0, float("inf")]] * 6)] + ls[6:],
     ":6: wheels: expected 6 x 2 finite numbers"),
    (lambda ls, p: ls[:-1] + ['{"report": {"goals": "abc"}}'], "report.blue: missing"),
    (lambda ls, p: ls[:-1] + [_report_with(p, goals="abc")], "report.goals: expected a list"),
    (lambda ls, p: ls[:-1] + [_report_with(p, goals=5)], "report.goals: expected a list"),
    (lambda ls, p: ls[:-1] + [_report_with(p, goals=[{"t": "x", "team": "blue"}])],
     "report.goals.0.t: expected a number"),
    (lambda ls, p: ls[:-1] + [_report_with(p, goals=[{"t": None, "team": "blue"}])],
     "report.goals.0.t"),
    (lambda ls, p: ls[:-1] + [_report_with(p, goals=[{"t": float("nan"), "team": "blue"}])],
     "report.goals.0.t"),
    (lambda ls, p: ls[:-1] + [_report_with(p, goals=[{"t": 1.0, "team": "\x1b[31m"}])],
     "report.goals.0.team: expected 'blue' or 'yellow'"),
    (lambda ls, p: ls[:-1] + [_report_with(p, free_balls=[10**400])], "report.free_balls.0"),
    (lambda ls, p: ls[:-1] + [_report_with(p, score={"blue": float("nan"), "yellow": 0})],
     "report.score.blue: expected a whole number"),
    (lambda ls, p: ls[:-1] + [_report_with(p, score={"blue": 1, "yellow": 0})],
     "report.score: 1 : 0, but the last tick's score is 0 : 0"),
    (lambda ls, p: ls[:-1] + [_report_with(p, contacts={**p.report()["contacts"],
                                                        "both_at_fault": 99})],
     "report.contacts.total: 8, but its parts"),
    (lambda ls, p: ls[:-1] + [_report_with(p, distance_m={"blue0": 1.0})],
     "report.distance_m.blue1: missing"),
    (lambda ls, p: ls[:-1] + [_report_with(p, seed=float("nan"))], "report.seed"),
    (lambda ls, p: ls[:3] + [DEEP] + ls[3:], ":4: not a record's line: nested too deep"),
    (lambda ls, p: ls[:3] + ['{"t": 1' + "0" * 5000 + "}"] + ls[3:], ":4: not JSON"),
    (lambda ls, p: [ls[0].replace('"seed": 1', '"seed": NaN')] + ls[1:], ":1: seed: "
     "expected a whole number from 0 to 9223372036854775807 (got nan)"),
    (lambda ls, p: [ls[0].replace('"seed": 1', '"seed": 1e400')] + ls[1:], ":1: seed"),
    (lambda ls, p: [ls[0].replace('"blue": "pfnav"', '"blue": 7')] + ls[1:], ":1: blue: "
     "expected a string"),
    (lambda ls, p: [ls[0].replace('"version": 1', '"version": true')] + ls[1:],
     ":1: version: expected 1 (got True)"),
    (lambda ls, p: [ls[0].replace('"version": 1', '"version": 1.0')] + ls[1:],
     ":1: version: expected 1 (got 1.0)"),
]


@pytest.mark.parametrize("edit,words", BAD)
def test_a_bad_record_is_one_line_and_exit_2_on_the_command_line(played, tmp_path, edit,
                                                                  words):
    path = tmp_path / "bad.jsonl"
    path.write_text("\n".join(edit(_lines(played, tmp_path), played)) + "\n")
    with pytest.raises(PfnavError, match=re.escape(words)):
        read_record(path)
    _one_line_exit_2(run("replay", str(path)), words)


# -- what is printed (items 10 and 22) -------------------------------------------------------

def test_printable_escapes_what_could_drive_a_terminal():
    assert printable("\x1b[31mRED\x1b[0m\r\nfake line") == (
        "\\x1b[31mRED\\x1b[0m\\r\\nfake line")
    assert printable("a\x7fb\x9bc\x00\u202e\u2028ü") == "a\\x7fb\\x9bc\\x00\\u202e\\u2028ü"
    assert printable("pfnav[lead=3]") == "pfnav[lead=3]"


def test_team_names_from_a_record_reach_the_terminal_escaped(played, tmp_path):
    forged = "\x1b[31mRED\x1b[0m\r\nfake line"
    lines = _lines(played, tmp_path)
    head, rep = json.loads(lines[0]), json.loads(lines[-1])
    head["blue"] = rep["report"]["blue"] = forged
    path = tmp_path / "forged.jsonl"
    path.write_text("\n".join([json.dumps(head)] + lines[1:-1] + [json.dumps(rep)]) + "\n")
    for cut_short in (False, True):  # with its report, and without
        if cut_short:
            path.write_text("\n".join([json.dumps(head)] + lines[1:-1]) + "\n")
        r = run("replay", str(path))
        assert r.exit_code == 0, r.output
        assert "\x1b" not in r.stdout and "\r" not in r.stdout
        assert r.stdout.splitlines()[0].startswith("blue (\\x1b[31mRED\\x1b[0m\\r\\nfake line)")
        assert not any(line.startswith("fake line") for line in r.stdout.splitlines())


def test_replay_prints_the_report_match_printed(played, tmp_path):
    path = write_record(played, tmp_path / "m.jsonl")
    r = run("replay", str(path))
    assert r.exit_code == 0, r.output
    printed = r.stdout.splitlines()
    summary = played.summary().splitlines()
    assert summary[-1].startswith("real-time factor")  # the one line a record has not
    assert printed == summary[:-1] + ["record: 120 ticks, 2 s"]
    assert any(line.startswith("robot contacts: 8 (") for line in printed)
    assert any(line.startswith("distance run (m): blue0 ") for line in printed)


def test_replay_of_a_record_cut_short_prints_what_its_ticks_say(played, tmp_path):
    path = tmp_path / "cut.jsonl"
    path.write_text("\n".join(_lines(played, tmp_path)[:-1]) + "\n")
    r = run("replay", str(path))
    assert r.exit_code == 0, r.output
    assert r.stdout.splitlines() == [
        "blue (pfnav) 0 : 0 yellow (chaser)   2 s, seed 1",
        "record: 120 ticks, 2 s; no report (the record ends before its report line)"]


def test_an_older_records_contacts_print_without_their_parts(played, tmp_path):
    lines = _lines(played, tmp_path)
    rep = json.loads(lines[-1])
    for key in ("blue_drove_into", "yellow_drove_into", "both_at_fault"):
        del rep["report"]["contacts"][key]
    path = tmp_path / "old.jsonl"
    path.write_text("\n".join(lines[:-1] + [json.dumps(rep)]) + "\n")
    r = run("replay", str(path))
    assert r.exit_code == 0, r.output
    # 8 since pfnav's charge (issue 30): its attacker contests the ball.
    assert "robot contacts: 8 (blue drove into 1, yellow into 8, both at fault counted for " \
           "each)" in r.stdout


@pytest.mark.skipif(not Path("/proc/self/mem").exists(), reason="Linux's /proc")
def test_a_gif_that_cannot_be_written_is_one_line_and_no_warning(played, tmp_path):
    # The warning came at exit ("Animation was deleted without rendering anything"):
    # only a process of its own shows it.
    path = write_record(played, tmp_path / "m.jsonl")
    code = ("import sys; from pfnav.cli import main; sys.argv = ['pfnav'] + sys.argv[1:]; "
            "main()")
    p = subprocess.run([sys.executable, "-c", code, "replay", str(path), "--gif",
                        "/proc/x.gif"], capture_output=True, text=True, timeout=300)
    assert p.returncode == 2, p.stderr
    lines = [line for line in p.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "--gif: cannot write" in lines[0], p.stderr


# -- contacts add up (item 22) ------------------------------------------------------------------

CONTACTS = re.compile(r"robot contacts: (\d+) \(blue drove into (\d+), yellow into (\d+), "
                      r"both at fault (\d+)\)")


@pytest.fixture(scope="module")
def rough():
    """Chasers against chasers: 19 contacts in 3 s, one of them both at fault."""
    return play(MatchConfig(seconds=3.0, seed=1, blue="chaser", yellow="chaser"),
                record=False)


def _printed_contacts(result) -> list[int]:
    return [int(n) for n in CONTACTS.search(result.summary()).groups()]


def test_the_contacts_parts_add_up_to_their_total_in_a_match(rough):
    rep = rough.report()["contacts"]
    parts = [rep["blue_drove_into"], rep["yellow_drove_into"], rep["both_at_fault"]]
    assert rep["total"] == sum(parts) == len(rough.contacts) > 0
    total, *printed = _printed_contacts(rough)
    assert total == sum(printed) == rep["total"] and printed == parts


def test_both_at_fault_is_counted_once_in_the_parts():
    # (tick, a, b, at fault, away from the ball): blue 0 and yellow 3 both; blue 0 and 1
    # both; blue 0 into yellow 4; yellow 5 into blue 1.
    contacts = [(1, 0, 3, -1, False), (2, 0, 1, -1, False), (3, 0, 4, 0, False),
                (4, 5, 1, 5, False)]
    r = MatchResult(MatchConfig(seconds=1.0), [0, 0], [], [], contacts, [0.0] * 6, 0.0)
    rep = r.report()["contacts"]
    assert (rep["blue_drove_into"], rep["yellow_drove_into"], rep["both_at_fault"]) == (1, 1, 2)
    assert _printed_contacts(r) == [4, 1, 1, 2]
    # What each team caused counts both at fault for each: those do not add up.
    assert (rep["blue_caused"], rep["yellow_caused"]) == (3, 2)
