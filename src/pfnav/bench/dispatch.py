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


def check_address(scheduler: str) -> str:
    """``scheduler`` if it is ``tcp://HOST:PORT`` (a port from 1 to 65535); a PfnavError
    naming ``--scheduler`` otherwise (on ``inproc://x`` Dask's own parser fails with
    ``ValueError: not enough values to unpack``)."""
    example = "e.g. tcp://127.0.0.1:8786"
    if not scheduler.startswith("tcp://"):
        raise PfnavError(f"--scheduler: expected tcp://HOST:PORT, {example} (got "
                         f"{scheduler!r}); other schemes (inproc://, tls://) are not taken")
    host, sep, port = scheduler[len("tcp://"):].rpartition(":")
    if (not sep or not host or not port.isascii() or not port.isdigit()
            or not 1 <= int(port) <= 65535 or not host.isprintable()
            or any(c in host for c in "/ @?#")):
        raise PfnavError(f"--scheduler: expected tcp://HOST:PORT, a port from 1 to 65535, "
                         f"{example} (got {scheduler!r})")
    return scheduler


def connect(scheduler: str):
    """A ``distributed.Client`` for ``scheduler`` (``tcp://HOST:PORT``, or a
    ``LocalCluster``); a PfnavError naming ``--scheduler`` within CONNECT_S when there is
    none there, or when dask.distributed is not installed."""
    if isinstance(scheduler, str):
        check_address(scheduler)
    try:
        from distributed import Client
    except ImportError:
        raise PfnavError('--scheduler: needs dask.distributed: pip install ".[tune]"') \
            from None
    try:
        return Client(scheduler, timeout=CONNECT_S)
    except (OSError, TimeoutError, ValueError) as exc:
        raise PfnavError(f"--scheduler: cannot reach {scheduler} ({exc})") from None


def run_chunks(fn: Callable[[list], list], items: Sequence, *, chunk: int = 50,
               jobs: int = 1, scheduler: Any = None,
               progress: Callable[[int], None] | None = None) -> list:
    """``fn`` over ``items`` by chunks (``fn`` takes a list and returns its results; it
    must be a module-level function, to be sent to other processes). In order;
    ``progress(k)`` as each chunk of k items is done (in the order they finish, on a pool
    or a cluster)."""
    parts = chunks(items, chunk)
    results: list = [None] * len(parts)
    if scheduler is not None:
        from distributed import as_completed

        client = scheduler if hasattr(scheduler, "map") else connect(scheduler)
        try:
            futures = client.map(fn, parts, pure=False)
            index = {f.key: k for k, f in enumerate(futures)}
            for future in as_completed(futures):
                k = index[future.key]
                results[k] = future.result()
                if progress:
                    progress(len(parts[k]))
        finally:
            if client is not scheduler:
                client.close()
    elif jobs <= 1 or len(parts) <= 1:
        for k, part in enumerate(parts):
            results[k] = fn(part)
            if progress:
                progress(len(part))
    else:
        import concurrent.futures as cf

        with cf.ProcessPoolExecutor(max_workers=jobs) as pool:
            pending = {pool.submit(fn, part): k for k, part in enumerate(parts)}
            for done in cf.as_completed(pending):
                k = pending[done]
                results[k] = done.result()
                if progress:
                    progress(len(parts[k]))
    return [row for part in results for row in part]
