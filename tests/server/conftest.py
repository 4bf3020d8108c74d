import socket
import threading
import time

import pytest

from pfnav.net import free_port


@pytest.fixture
def a_free_port() -> int:
    """A TCP port of 127.0.0.1 free just now."""
    return free_port(socket.SOCK_STREAM)


@pytest.fixture(scope="session")
def server_url():
    """The viewer on a free port of 127.0.0.1, in a thread, for the session (its Host and
    Origin checks set for that port, as ``pfnav serve`` sets them)."""
    import uvicorn

    from pfnav.server.app import create_app

    port = free_port(socket.SOCK_STREAM)
    web = create_app(host="127.0.0.1", port=port)
    server = uvicorn.Server(uvicorn.Config(web, host="127.0.0.1", port=port,
                                           log_level="warning"))
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    deadline = time.monotonic() + 20.0
    while not server.started:
        if time.monotonic() > deadline:
            raise RuntimeError("the viewer did not start")
        time.sleep(0.05)
    yield f"http://127.0.0.1:{port}"
    server.should_exit = True
    thread.join(timeout=10.0)
    web.state.pool.close()
