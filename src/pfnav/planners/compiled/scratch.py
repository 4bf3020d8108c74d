"""The Python side of the compiled loops: reusable tracks, and θ from the chords.

A compiled loop writes each pose's chord (dx, dy) into its track; θ = atan2 of it is
computed afterwards in one vectorised pass (``ChordHeading``'s heading, the same bits).
"""

from __future__ import annotations

import threading

import numpy as np

_SCRATCH = threading.local()

#: Poses a thread's reusable track holds at most (1 MiB); a longer path gets its own.
SCRATCH_POSES = 1 << 15


def scratch_track(size: int) -> np.ndarray:
    """A C-contiguous (4, size) track.

    Up to SCRATCH_POSES, a view of this thread's reusable buffer (a fresh one costs page
    faults each plan); past it a new array, so that no thread keeps a huge one.
    """
    if size > SCRATCH_POSES:
        return np.empty((4, size))
    last = getattr(_SCRATCH, "last", None)  # the view handed out last, and its size
    if last is not None and last[0] == size:
        return last[1]
    buf = getattr(_SCRATCH, "buf", None)
    if buf is None or buf.size < 4 * size:
        buf = _SCRATCH.buf = np.empty(4 * SCRATCH_POSES)
    view = buf[: 4 * size].reshape(4, size)
    _SCRATCH.last = (size, view)
    return view


def headings(start_theta: float, first_chord: int, chord: np.ndarray, out=None) -> np.ndarray:
    """θ: atan2(dy, dx) of each row's chord (``chord`` is (2, N)).

    θ_0 before the first chord (row 0 and any whose chord is still too short); into
    ``out`` if given (it may be ``chord[0]``).
    """
    theta = np.arctan2(chord[1], chord[0], out=out)
    theta[: len(theta) if first_chord < 0 else first_chord] = start_theta
    return theta


def headings_many(paths, dxy, starts, start_theta) -> None:
    """``headings`` for a batch's gathered paths (path k starts at row ``starts[k]``)."""
    theta = np.arctan2(dxy[1], dxy[0])
    unset = np.isnan(dxy[0])
    counts = np.diff(np.append(starts, len(paths)))
    theta[unset] = np.repeat(start_theta, counts)[unset]
    paths[:, 2] = theta
