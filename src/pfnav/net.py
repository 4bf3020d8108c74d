"""The loopback network the tests, benchmarks and examples use: 127.0.0.1 only."""

from __future__ import annotations

import socket


def free_port(kind: int = socket.SOCK_DGRAM) -> int:
    """A port of 127.0.0.1 free now: UDP (FIRASim's), or TCP with ``socket.SOCK_STREAM``
    (the viewer's). The one such helper, the tests' too."""
    s = socket.socket(socket.AF_INET, kind)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port
