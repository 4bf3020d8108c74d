"""A match's record: every tick in JSON Lines, written and read back.

The first line is the header (``format``, ``version`` and the match's config); then one
line a tick, ``{"t", "robots": [[x, y, θ], ...6], "ball": [x, y], "wheels": [[left, right],
...6], "score": [blue, yellow]}`` (metres, radians, m/s, positions to the micrometre);
the last line is ``{"report": ...}``, the match's report without its timing. Nothing in
it depends on the machine, so one seed gives one file, byte for byte.

Positions are in the field's frame (origin at a corner, x along the 1.5 m side, blue's
goal at x = 0 when ``blue_left``), headings anticlockwise from +x in [−π, π]; robots are
blue's 0–2 then yellow's 3–5. Every number of a tick is rounded to 6 decimals.

| Line | Key | Value | Unit |
|------|-----|-------|------|
| header | `format` | `"pfnav-match"` | — |
| header | `version` | `1` (the only one read) | — |
| header | `blue`, `yellow` | each team's strategy, as given | — |
| header | `seed` | the match's seed, 0 to 2⁶³ − 1 | — |
| header | `seconds` | the match's length as asked | s |
| header | `rate_hz` | ticks a second | Hz |
| header | `noise_m` | the camera's noise, per axis | m |
| header | `delay_ticks` | the camera's delay | ticks |
| header | `periods` | 1, or 2 (at half time the ends change and the other team kicks off) | — |
| header | `blue_left` | whether blue defends the goal at x = 0 (in the first half) | — |
| header | `substeps` | the physics' steps a tick | — |
| tick | `t` | the time at the end of the tick | s |
| tick | `robots` | 6 × [x, y, θ], after the tick's physics | m, m, rad |
| tick | `ball` | [x, y], the ball's centre | m |
| tick | `wheels` | 6 × [left, right], the commands that drove the tick | m/s |
| tick | `score` | [blue, yellow] before this tick's goal (shown from the next line) | goals |
| report | `blue`, `yellow`, `seed`, `rate_hz`, `noise_m` | as in the header | — |
| report | `delay_ticks`, `periods`, `blue_left` | as in the header | — |
| report | `seconds` | the time played | s |
| report | `score` | `{"blue", "yellow"}` | goals |
| report | `goals` | `[{"t", "team"}]`, each goal's time and scorer | s |
| report | `free_balls` | the times of the free balls | s |
| report | `fouls` | `[{"t", "kind", "team"}]`: time, kind, the team that takes the kick | s |
| report | `fouls_by_kind` | `{"free-ball", "penalty-kick", "goal-kick"}`, the fouls of each kind | — |
| report | `fouls_committed` | `{"blue", "yellow"}`, the penalty and goal kicks a team gave the other | — |
| report | `contacts.total` | the robot contacts, the sum of the three below | — |
| report | `contacts.blue_drove_into`, `.yellow_drove_into`, `.both_at_fault` | who drove into whom | — |
| report | `contacts.blue_caused`, `.yellow_caused` | a team's, both at fault for each | — |
| report | `contacts.blue_per_minute`, `.yellow_per_minute` | ``caused`` a minute of play | 1/min |
| report | `contacts.away_from_ball` | begun with both robots over 0.15 m from the ball, centres | — |
| report | `contacts.blue_caused_away`, `.yellow_caused_away` | a team's of those, both at fault for each | — |
| report | `ball_stuck_s` | the time the ball was slower than the referee's stuck speed | s |
| report | `distance_m` | `{"blue0", …, "yellow2"}`, the distance each robot ran | m |

A record is read back from a regular file only (a pipe or a device is refused before it
is opened; the viewer's upload comes as bytes, ``parse_record``), a line at a time into
arrays sized by a first pass that counts the lines: the memory it takes is its arrays'
(about 280 bytes a tick), whatever the text. Every value
is checked against the shape ``write_record`` writes, the report's included
(``soccer/recordcheck``); a record from before the contacts away from the ball has none of
their three keys and is read as before.
"""

from __future__ import annotations

import io
import json
import os
import stat
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pfnav.errors import PfnavError, cut
from pfnav.files import atomic_path
from pfnav.soccer.recordcheck import (
    DISTANCE_KEYS,
    FORMAT,
    MAX_COUNT,
    MAX_TIME_S,
    TEAMS,
    VERSION,
    as_block,
    check_header,
    check_report,
    tick_row,
)

__all__ = ["CHUNK", "DISTANCE_KEYS", "FORMAT", "MAX_COUNT", "MAX_LINE_BYTES", "MAX_RECORD_BYTES",
           "MAX_RECORD_TICKS", "MAX_TIME_S", "TEAMS", "VERSION", "Recording", "parse_record",
           "printable", "read_record", "report_text", "write_record"]

#: The largest record read back (bytes): an hour of play at 300 Hz.
MAX_RECORD_BYTES = 512 * 1024 * 1024
#: The longest line read (bytes): a tick's is about 350, the report's grows with the goals.
MAX_LINE_BYTES = 1024 * 1024
#: The most ticks read back (about 450 MB of arrays): more than a record of
#: MAX_RECORD_BYTES written by ``write_record`` holds.
MAX_RECORD_TICKS = 1_600_000
#: The ticks parsed into a block of arrays at once.
CHUNK = 1024

#: C0 and C1 controls, DEL, the line and paragraph separators and the bidirectional
#: overrides and isolates: what can move a terminal's cursor, colour it or reorder a line.
_UNPRINTABLE = {c: (f"\\x{c:02x}" if c < 0x100 else f"\\u{c:04x}")
                for c in [*range(0x20), *range(0x7F, 0xA0), 0x2028, 0x2029,
                          *range(0x202A, 0x202F), *range(0x2066, 0x206A)]}
_UNPRINTABLE.update({0x09: "\\t", 0x0A: "\\n", 0x0D: "\\r"})


def printable(text: object) -> str:
    r"""``text`` with every control character escaped as ``\x1b`` (``\n``, ``\u202e``): a string
    from a file (a team's name in a record) cannot colour the terminal or forge a line."""
    return str(text).translate(_UNPRINTABLE)


def _r(v: float) -> float:
    return round(v, 6)


def write_record(result, path) -> Path:
    """Write a played match (``match.MatchResult`` with its ticks) to ``path``, whole or
    not at all."""
    path = Path(path)
    c = result.config
    header = {"format": FORMAT, "version": VERSION, "blue": c.blue, "yellow": c.yellow,
              "seed": c.seed, "seconds": c.seconds, "rate_hz": c.rate_hz,
              "noise_m": c.noise_m, "delay_ticks": c.delay_ticks, "periods": c.periods,
              "blue_left": c.blue_left, "substeps": c.substeps}
    with atomic_path(path) as tmp, open(tmp, "w", encoding="utf-8") as out:
        out.write(json.dumps(header) + "\n")
        for t, poses, ball, wheels, score in result.ticks:
            line = {"t": _r(t), "robots": [[_r(x), _r(y), _r(th)] for x, y, th in poses],
                    "ball": [_r(ball[0]), _r(ball[1])],
                    "wheels": [[_r(a), _r(b)] for a, b in wheels], "score": list(score)}
            out.write(json.dumps(line, separators=(",", ":")) + "\n")
        out.write(json.dumps({"report": result.report(timing=False)}) + "\n")
    return path


def report_text(rep: dict) -> str:
    """The report (``MatchResult.report()``'s mapping, or a record's) as a few lines for the
    terminal: the score, the goals and free balls, the robot contacts and who drove into
    whom (the parts add up to the total), those away from the ball, the time the ball was
    stuck, the distance each robot ran and, where it was timed, the real-time factor."""
    score = rep["score"]
    lines = [f"blue ({printable(rep['blue'])}) {score['blue']} : {score['yellow']} yellow "
             f"({printable(rep['yellow'])})   {rep['seconds']:g} s, seed {rep['seed']}"]
    for goal in rep["goals"]:
        lines.append(f"  goal  {goal['t']:7.2f} s  {printable(goal['team'])}")
    if "fouls" in rep:  # a record from before the league's fouls has the free balls only
        for foul in rep["fouls"]:
            by = f"  {printable(foul['team'])}'s kick" if foul["team"] else ""
            lines.append(f"  {foul['kind'].replace('-', ' ')}  {foul['t']:7.2f} s{by}")
        kinds = rep["fouls_by_kind"]
        lines.append("fouls: " + ", ".join(f"{kinds[k]} {k.replace('-', ' ')}"
                                           for k in kinds) + "; committed: blue "
                     f"{rep['fouls_committed']['blue']}, yellow "
                     f"{rep['fouls_committed']['yellow']}")
    else:
        for t in rep["free_balls"]:
            lines.append(f"  free ball  {t:7.2f} s")
    c = rep["contacts"]
    if "both_at_fault" in c:
        parts = (f"blue drove into {c['blue_drove_into']}, yellow into "
                 f"{c['yellow_drove_into']}, both at fault {c['both_at_fault']}")
    else:  # a record written before the parts were kept: both at fault count for each
        parts = (f"blue drove into {c['blue_caused']}, yellow into {c['yellow_caused']}, "
                 "both at fault counted for each")
    lines.append(f"robot contacts: {c['total']} ({parts}); ball stuck "
                 f"{rep['ball_stuck_s']:.1f} s")
    if "away_from_ball" in c:  # a record from before it has no count away from the ball
        lines.append(f"away from the ball: {c['away_from_ball']} (blue caused "
                     f"{c['blue_caused_away']}, yellow {c['yellow_caused_away']}, both at "
                     "fault counted for each)")
    lines.append("distance run (m): " + ", ".join(
        f"{k} {rep['distance_m'][k]:.1f}" for k in DISTANCE_KEYS))
    if "wall_s" in rep and "real_time_factor" in rep:
        lines.append(f"real-time factor: {rep['real_time_factor']:.0f}x "
                     f"({rep['wall_s']:.2f} s wall)")
    return "\n".join(lines)


@dataclass(frozen=True)
class Recording:
    """A record read back: the header, times (T,), poses (T, 6, 3), balls (T, 2), wheels
    (T, 6, 2), scores (T, 2, whole numbers) and the report (empty where the record ends
    before it)."""

    header: dict
    times: np.ndarray
    poses: np.ndarray
    balls: np.ndarray
    wheels: np.ndarray
    scores: np.ndarray
    report: dict

    @property
    def teams(self) -> tuple[str, str]:
        """The blue and the yellow strategy."""
        return str(self.header.get("blue", "?")), str(self.header.get("yellow", "?"))


def _open(path: Path):
    """The record's file, opened for reading: a regular file only (a FIFO is never waited
    on, a device never read)."""
    try:
        info = os.stat(path)
    except OSError as exc:
        raise PfnavError(f"{path}: cannot read: {exc.strerror or exc}") from None
    if stat.S_ISDIR(info.st_mode):
        raise PfnavError(f"{path}: is a folder, not a match record")
    if not stat.S_ISREG(info.st_mode):
        raise PfnavError(f"{path}: not a regular file (a device, a pipe or a socket); a "
                         "record is read from a file")
    if info.st_size > MAX_RECORD_BYTES:
        raise PfnavError(f"{path}: {info.st_size} bytes; a record is read up to "
                         f"{MAX_RECORD_BYTES} bytes")
    try:  # without blocking: what was a file at stat() may be a FIFO now
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0)
                     | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_BINARY", 0))
    except OSError as exc:
        raise PfnavError(f"{path}: cannot read: {exc.strerror or exc}") from None
    if not stat.S_ISREG(os.fstat(fd).st_mode):
        os.close(fd)
        raise PfnavError(f"{path}: not a regular file; a record is read from a file")
    return os.fdopen(fd, "rb")


def _count_lines(src, path: Path) -> int:
    """The lines in the file, read a megabyte at a time (a /proc file's size says 0)."""
    count, size, last = 0, 0, b"\n"
    while chunk := src.read(1 << 20):
        size += len(chunk)
        if size > MAX_RECORD_BYTES:
            raise PfnavError(f"{path}: more than {MAX_RECORD_BYTES} bytes; a record is read "
                             f"up to {MAX_RECORD_BYTES} bytes")
        count += chunk.count(b"\n")
        last = chunk[-1:]
    return count + (last != b"\n")


def _json_line(raw: bytes, where: str):
    if len(raw) > MAX_LINE_BYTES:
        raise PfnavError(f"{where}: a line longer than {MAX_LINE_BYTES} bytes")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise PfnavError(f"{where}: not a text file (not UTF-8)") from None
    if not text.strip():
        return None
    try:
        line = json.loads(text)
    except json.JSONDecodeError as exc:
        raise PfnavError(f"{where}: not JSON ({exc.msg})") from None
    except RecursionError:
        raise PfnavError(f"{where}: not a record's line: nested too deep") from None
    except ValueError as exc:  # an integer of more than 4300 digits
        raise PfnavError(f"{where}: not JSON ({cut(str(exc), 60)})") from None
    if not isinstance(line, dict):
        raise PfnavError(f"{where}: expected a JSON object")
    return line


def read_record(path) -> Recording:
    """Read a record; a PfnavError naming the file, the line and the key where it is not
    one. The memory it takes is the arrays' (MAX_RECORD_TICKS ticks at most), not the
    text's."""
    path = Path(path)
    with _open(path) as src:
        try:
            return _parse(src, path)
        except OSError as exc:  # /proc/self/mem: EIO
            raise PfnavError(f"{path}: cannot read: {exc.strerror or exc}") from None


def parse_record(data: bytes, name: str = "<upload>") -> Recording:
    """A record's bytes (the viewer's upload) read as ``read_record`` reads a file: the
    same checks and bounds, the messages naming ``name`` and the line."""
    return _parse(io.BytesIO(data), Path(name))


def _parse(src, path: Path) -> Recording:
    """The record in ``src`` (binary, seekable): the lines counted, then read."""
    lines = _count_lines(src, path)
    if lines > MAX_RECORD_TICKS + 2:
        raise PfnavError(f"{path}: {lines} lines; a record is read up to "
                         f"{MAX_RECORD_TICKS} ticks")
    src.seek(0)
    return _read(src, path, lines)


def _read(src, path: Path, capacity: int) -> Recording:
    times, balls = np.empty(capacity), np.empty((capacity, 2))
    poses, wheels = np.empty((capacity, 6, 3)), np.empty((capacity, 6, 2))
    scores = np.empty((capacity, 2), dtype=np.int64)
    header: dict | None = None
    report: dict | None = None
    rows: list[list] = []
    numbers: list[int] = []
    n = 0

    def flush():
        nonlocal n
        block = as_block(rows, numbers, path)
        if n + len(block) > capacity:
            raise PfnavError(f"{path}: the file changed while it was read")
        s = slice(n, n + len(block))
        times[s], balls[s] = block[:, 0], block[:, 19:21]
        poses[s] = block[:, 1:19].reshape(-1, 6, 3)
        wheels[s] = block[:, 21:33].reshape(-1, 6, 2)
        scores[s] = block[:, 33:35]
        n += len(block)
        rows.clear()
        numbers.clear()

    number = 0
    while raw := src.readline(MAX_LINE_BYTES + 1):
        number += 1
        where = f"{path}:{number}"
        line = _json_line(raw, where)
        if line is None:
            continue
        if header is None:
            header = check_header(line, where)
            continue
        if report is not None:
            raise PfnavError(f"{where}: a line after the report")
        if "report" in line:
            report = check_report(line["report"], where)
            continue
        rows.append(tick_row(line, where))
        numbers.append(number)
        if len(rows) == CHUNK:
            flush()
    if rows:
        flush()
    if header is None:
        raise PfnavError(f"{path}: empty: not a pfnav match record")
    if report is not None and n:
        told = (report["score"]["blue"], report["score"]["yellow"])
        if told != tuple(scores[n - 1].tolist()):
            raise PfnavError(f"{path}: report.score: {told[0]} : {told[1]}, but the last "
                             f"tick's score is {scores[n - 1, 0]} : {scores[n - 1, 1]}")
    return Recording(header, times[:n], poses[:n], balls[:n], wheels[:n], scores[:n],
                     report or {})
