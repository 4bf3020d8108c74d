"""Where a sweep's work runs: in this process, on a local process pool, or on a Dask
cluster (``dask.distributed``), by chunks of items, so that a worker does many scenes a
task, not one. The results come back in the items' order, and each item's result depends
on the item alone, so the same seed gives the same numbers whichever runs them.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from pfnav.errors import PfnavError

#: How long to wait for a scheduler before calling it unreachable (s).
CONNECT_S = 5.0


def chunks(items: Sequence, size: int) -> list[list]:
    """``items`` cut into lists of ``size`` (the last shorter)."""
    size = max(1, int(size))
    return [list(items[k:k + size]) for k in range(0, len(items), size)]


def connect(scheduler: str):
    """A ``distributed.Client`` for ``scheduler`` (``tcp://HOST:PORT``, or a
    ``LocalCluster``); a PfnavError naming ``--scheduler`` within CONNECT_S when there is
    none there, or when dask.distributed is not installed."""
    try:
        from distributed import Client
    except ImportError:
        raise PfnavError('--scheduler: needs dask.distributed: pip install ".[tune]"') \
            from None
    if isinstance(scheduler, str) and not scheduler.startswith(("tcp://", "tls://",
                                                                "inproc://")):
        raise PfnavError(f"--scheduler: expected tcp://HOST:PORT (got '{scheduler}')")
    try:
        return Client(scheduler, timeout=CONNECT_S)
    except (OSError, TimeoutError) as exc:
        raise PfnavError(f"--scheduler: cannot reach {scheduler} ({exc})") from None


def run_chunks(fn: Callable[[list], list], items: Sequence, *, chunk: int = 50,
               jobs: int = 1, scheduler: Any = None,
               progress: Callable[[int], None] | None = None) -> list:
    """``fn`` over ``items`` by chunks (``fn`` takes a list and returns its results; it
    must be a module-level function, to be sent to other processes). In order;
    ``progress(k)`` after each chunk of k items."""
    parts = chunks(items, chunk)
    out: list = []
    if scheduler is not None:
        client = scheduler if hasattr(scheduler, "map") else connect(scheduler)
        try:
            futures = client.map(fn, parts, pure=False)
            for part, result in zip(parts, client.gather(futures)):
                out.extend(result)
                if progress:
                    progress(len(part))
        finally:
            if client is not scheduler:
                client.close()
        return out
    if jobs <= 1 or len(parts) <= 1:
        for part in parts:
            out.extend(fn(part))
            if progress:
                progress(len(part))
        return out
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(max_workers=jobs) as pool:
        for part, result in zip(parts, pool.map(fn, parts)):
            out.extend(result)
            if progress:
                progress(len(part))
    return out
