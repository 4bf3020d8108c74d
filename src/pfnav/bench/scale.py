"""How a sweep scales: the quality benchmark's work (the exact reference and the paper's
method, a scene at a time) on N scenes, in this process, on 2 local processes, and on a
Dask ``LocalCluster`` of 1 and 2 workers; and Dask's overhead per task (an empty task's
round trip)."""

from __future__ import annotations

import time
from collections.abc import Callable

from pfnav.bench.dispatch import run_chunks
from pfnav.bench.quality import scene_chunk, scenes


def _nothing(part: list) -> list:
    return part


#: The timed runs of the N scenes: this process, 2 local processes, Dask 1 and 2 workers.
WAYS = 4


def units(n: int) -> int:
    """The scenes ``run`` counts for its ``progress``: the N scenes each way."""
    return WAYS * n


def run(n: int = 400, seed: int = 0, chunk: int = 25, tasks: int = 200,
        progress: Callable[[int], None] | None = None) -> dict:
    """Scenes a second each way, and the overhead per Dask task (ms); ``progress(k)`` as
    each task of k scenes of the timed runs is done (``units(n)`` in all)."""
    from distributed import Client, LocalCluster

    work = [(i, s, ["paper"]) for i, s in enumerate(scenes(n, seed))]
    rows: list[dict] = []

    def timed(label: str, **where) -> None:
        started = time.perf_counter()
        out = run_chunks(scene_chunk, work, chunk=chunk, progress=progress, **where)
        wall = time.perf_counter() - started
        key = [(r["index"], r["outcome"], r["length_m"]) for r in out]
        rows.append({"where": label, "scenes": n, "wall_s": wall, "scenes_per_s": n / wall,
                     "result": key})

    run_chunks(scene_chunk, work[:chunk], chunk=chunk)  # compile the kernel here first
    timed("this process")
    timed("2 local processes", jobs=2)
    overhead = None
    for workers in (1, 2):
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                          dashboard_address=None) as cluster, Client(cluster) as client:
            run_chunks(scene_chunk, work[:workers * chunk], chunk=chunk, scheduler=client)
            timed(f"Dask, {workers} worker{'s' if workers > 1 else ''}", scheduler=client)
            if workers == 2:
                started = time.perf_counter()
                run_chunks(_nothing, list(range(tasks)), chunk=1, scheduler=client)
                overhead = 1e3 * (time.perf_counter() - started) / tasks
    same = all(r["result"] == rows[0]["result"] for r in rows)
    base = rows[0]["scenes_per_s"]
    dask1 = next(r for r in rows if r["where"] == "Dask, 1 worker")["scenes_per_s"]
    for r in rows:
        r["speedup"] = r["scenes_per_s"] / base
        del r["result"]
    dask2 = rows[-1]["scenes_per_s"]
    return {"n": n, "seed": seed, "chunk": chunk, "rows": rows, "same_results": same,
            "dask_2_over_1": dask2 / dask1, "dask_overhead_ms_per_task": overhead}


def render(data: dict, console) -> None:
    """The table and the line of what was the same, printed on ``console`` (rich's)."""
    from rich.table import Table

    t = Table(title=f"the quality benchmark's work (reference + paper) on {data['n']} scenes, "
                    f"{data['chunk']} a task")
    for col in ("where", "wall", "scenes/s", "× this process"):
        t.add_column(col, justify="left" if col == "where" else "right")
    for r in data["rows"]:
        t.add_row(r["where"], f"{r['wall_s']:.2f} s", f"{r['scenes_per_s']:.1f}",
                  f"{r['speedup']:.2f}")
    console.print(t)
    console.out(f"same results each way: {data['same_results']}; Dask 2 workers / 1: "
                f"{data['dask_2_over_1']:.2f}x; Dask overhead "
                f"{data['dask_overhead_ms_per_task']:.2f} ms a task", highlight=False)
