import json

import numpy as np
import pytest

from pfnav.errors import PfnavError
from pfnav.soccer.match import MatchConfig, play
from pfnav.soccer.record import FORMAT, read_record, write_record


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
