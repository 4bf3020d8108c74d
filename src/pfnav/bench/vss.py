"""The protocol's latency: a match through real sockets on 127.0.0.1 against the fake
simulator, the client's time from a vision packet received to its three commands sent
(median, p99), and the same match in-process beside it."""

from __future__ import annotations

import math
import threading
import time

from pfnav.net import free_port
from pfnav.soccer.match import MatchConfig, play
from pfnav.vss.client import VssClient
from pfnav.vss.fake import FakeSimulator


def through_sockets(config: MatchConfig, remote: str = "blue", strategy: str = "pfnav"):
    """Play ``config`` with ``remote``'s robots driven by a VssClient over UDP on
    127.0.0.1; (the match result, the fake's counts, the client)."""
    vision, commands = ("127.0.0.1", free_port()), ("127.0.0.1", free_port())
    # Lockstep, unhurried: the client's first frame loads the kernel (2 s seen on a loaded
    # 2-core machine), and a wait only ends early when a reply is lost.
    fake = FakeSimulator(config, remote, vision, commands, wait_s=5.0)
    client = VssClient(remote, strategy, vision, commands, rate_hz=config.rate_hz)
    client.open()
    worker = threading.Thread(target=client.run, kwargs={"until": lambda: fake.done},
                              daemon=True)
    worker.start()
    try:
        result = fake.play(record=True)
    finally:
        worker.join(timeout=5.0)
        client.close()
        fake.close()
    return result, dict(fake.stats), client


def run(seconds: float = 20.0, seed: int = 0, strategy: str = "pfnav",
        opponent: str = "chaser") -> dict:
    """The latency and the two matches' scores and drift."""
    config = MatchConfig(seconds=seconds, seed=seed, blue=strategy, yellow=opponent)
    started = time.perf_counter()
    result, fake_stats, client = through_sockets(config, "blue", strategy)
    wall = time.perf_counter() - started
    local = play(config)
    lat = client.latency
    drift = [max(math.hypot(p[0] - q[0], p[1] - q[1]) for p, q in zip(a[1], b[1]))
             for a, b in zip(result.ticks, local.ticks)]
    return {
        "seconds": seconds, "seed": seed, "frames": fake_stats["frames"],
        "replies": fake_stats["packets"], "waits": fake_stats["waits"],
        "latency_median_ms": 1e3 * lat.median, "latency_p99_ms": 1e3 * lat.quantile(0.99),
        "latency_max_ms": 1e3 * lat.max if lat.count else math.nan,
        "wall_s": wall, "score_sockets": result.score, "score_in_process": local.score,
        "goals_sockets": result.goals, "goals_in_process": local.goals,
        "drift_1s_m": max(drift[:60], default=0.0), "drift_max_m": max(drift, default=0.0),
    }


def render(data: dict, console) -> None:
    """The latency and the two scores, three lines printed on ``console`` (rich's)."""
    for line in (
            f"{data['frames']} frames through the sockets ({data['replies']} replies, "
            f"{data['waits']} frames without one) in {data['wall_s']:.2f} s",
            f"vision packet in to three commands out: median "
            f"{data['latency_median_ms']:.3f} ms, p99 {data['latency_p99_ms']:.3f} ms, "
            f"max {data['latency_max_ms']:.3f} ms",
            f"score through the sockets {data['score_sockets']}, in-process "
            f"{data['score_in_process']}; positions apart by at most "
            f"{data['drift_1s_m']:.2g} m in the first second, {data['drift_max_m']:.2g} m "
            "in all"):
        console.out(line, highlight=False)
