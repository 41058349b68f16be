"""Several API processes on one port, each with a listening socket of its own.

uvicorn's ``--workers`` shares one listening socket among its processes, and whichever process
wakes first accepts. A burst of keep-alive connections (twenty clients connecting at once) then
mostly lands on one process, and the others idle. Here each process listens on its own socket,
bound with ``SO_REUSEPORT``, so the kernel spreads new connections over them by a hash of the
connection's addresses. The sockets are bound before any process starts, so no connection lands
on a socket nobody serves. A process that dies is started again on its socket.
"""

from __future__ import annotations

import logging
import multiprocessing
import signal
import socket
import time

from contract.settings import Settings

log = logging.getLogger(__name__)

RESTART_PAUSE_S = 1.0


def supported() -> bool:
    return hasattr(socket, "SO_REUSEPORT")


def listening_socket(host: str, port: int) -> socket.socket:
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEPORT, 1)
    sock.bind((host, port))
    sock.listen(2048)
    return sock


def _serve(settings: Settings, sock: socket.socket, opts: dict) -> None:
    """One API process on ``sock`` (runs in the child)."""
    import uvicorn

    from app.main import create_app

    signal.signal(signal.SIGINT, signal.SIG_DFL)
    uvicorn.Server(uvicorn.Config(create_app(settings), **opts)).run(sockets=[sock])


def run(settings: Settings, host: str, port: int, workers: int, opts: dict) -> None:
    """Serve until SIGINT or SIGTERM, then stop every process."""
    ctx = multiprocessing.get_context("fork")
    socks = [listening_socket(host, port) for _ in range(workers)]
    stopping = False

    def stop(*_args) -> None:
        nonlocal stopping
        stopping = True

    previous = {s: signal.signal(s, stop) for s in (signal.SIGINT, signal.SIGTERM)}
    start = lambda sock: ctx.Process(target=_serve, args=(settings, sock, opts))  # noqa: E731
    procs = [start(s) for s in socks]
    for p in procs:
        p.start()
    try:
        while not stopping:
            time.sleep(0.2)
            for k, p in enumerate(procs):
                if not p.is_alive() and not stopping:
                    log.warning("API process %s exited (%s); starting another", p.pid, p.exitcode)
                    time.sleep(RESTART_PAUSE_S)
                    procs[k] = start(socks[k])
                    procs[k].start()
    finally:
        for p in procs:
            if p.is_alive():
                p.terminate()  # uvicorn shuts down gracefully on SIGTERM
        for p in procs:
            p.join(timeout=10)
            if p.is_alive():
                p.kill()
        for s in socks:
            s.close()
        for s, handler in previous.items():
            signal.signal(s, handler)
