"""A match's record: every tick in JSON Lines, written and read back.

The first line is the header (``format``, ``version`` and the match's config); then one
line a tick, ``{"t", "robots": [[x, y, θ], ...6], "ball": [x, y], "wheels": [[left, right],
...6], "score": [blue, yellow]}`` (metres, radians, m/s, positions to the micrometre);
the last line is ``{"report": ...}``, the match's report without its timing. Nothing in
it depends on the machine, so one seed gives one file, byte for byte.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pfnav.errors import PfnavError
from pfnav.files import atomic_path

FORMAT = "pfnav-match"
VERSION = 1
#: The largest record read back (bytes): about five hours of play at 60 Hz.
MAX_RECORD_BYTES = 512 * 1024 * 1024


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


@dataclass(frozen=True)
class Recording:
    """A record read back: the header, times (T,), poses (T, 6, 3), balls (T, 2), wheels
    (T, 6, 2), scores (T, 2) and the report."""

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


def _numbers(value, shape: tuple[int, ...], where: str) -> list:
    arr = np.asarray(value, dtype=float) if _is_nested(value, len(shape)) else None
    if arr is None or arr.shape != shape or not np.all(np.isfinite(arr)):
        dims = " x ".join(map(str, shape))
        raise PfnavError(f"{where}: expected {dims} finite numbers")
    return arr.tolist()


def _is_nested(value, depth: int) -> bool:
    if depth == 0:
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    return isinstance(value, list) and all(_is_nested(v, depth - 1) for v in value)


def read_record(path) -> Recording:
    """Read a record; a PfnavError naming the file, the line and the key where it is not
    one."""
    path = Path(path)
    try:
        size = path.stat().st_size
    except OSError as exc:
        raise PfnavError(f"{path}: cannot read: {exc.strerror or exc}") from None
    if path.is_dir():
        raise PfnavError(f"{path}: is a folder, not a match record")
    if size > MAX_RECORD_BYTES:
        raise PfnavError(f"{path}: {size} bytes; a record is read up to "
                         f"{MAX_RECORD_BYTES} bytes")
    times, poses, balls, wheels, scores = [], [], [], [], []
    header: dict | None = None
    report: dict | None = None
    try:
        with open(path, encoding="utf-8") as src:
            for number, text in enumerate(src, start=1):
                where = f"{path}:{number}"
                if not text.strip():
                    continue
                try:
                    line = json.loads(text)
                except json.JSONDecodeError as exc:
                    raise PfnavError(f"{where}: not JSON ({exc.msg})") from None
                if not isinstance(line, dict):
                    raise PfnavError(f"{where}: expected a JSON object")
                if header is None:
                    if line.get("format") != FORMAT:
                        raise PfnavError(f"{where}: format: expected '{FORMAT}' (not a "
                                         "pfnav match record)")
                    if line.get("version") != VERSION:
                        raise PfnavError(f"{where}: version: expected {VERSION} (got "
                                         f"{line.get('version')!r})")
                    header = line
                    continue
                if report is not None:
                    raise PfnavError(f"{where}: a line after the report")
                if "report" in line:
                    if not isinstance(line["report"], dict):
                        raise PfnavError(f"{where}: report: expected a JSON object")
                    report = line["report"]
                    continue
                for key in ("t", "robots", "ball", "wheels", "score"):
                    if key not in line:
                        raise PfnavError(f"{where}: {key}: missing")
                t = line["t"]
                if (not isinstance(t, (int, float)) or isinstance(t, bool)
                        or not math.isfinite(t)):
                    raise PfnavError(f"{where}: t: expected a finite number")
                times.append(float(t))
                poses.append(_numbers(line["robots"], (6, 3), f"{where}: robots"))
                balls.append(_numbers(line["ball"], (2,), f"{where}: ball"))
                wheels.append(_numbers(line["wheels"], (6, 2), f"{where}: wheels"))
                scores.append(_numbers(line["score"], (2,), f"{where}: score"))
    except UnicodeDecodeError:
        raise PfnavError(f"{path}: not a text file") from None
    if header is None:
        raise PfnavError(f"{path}: empty: not a pfnav match record")
    return Recording(header, np.array(times), np.array(poses).reshape(-1, 6, 3),
                     np.array(balls).reshape(-1, 2), np.array(wheels).reshape(-1, 6, 2),
                     np.array(scores).reshape(-1, 2), report or {})
