"""A small HTTP/1.1 keep-alive load generator for the API benchmark, and its ceiling.

httpx is convenient but costs about a millisecond of client CPU per request, which on a
two-core machine caps what a benchmark can measure at a few hundred requests per second. This
client writes each request as prebuilt bytes over one persistent connection per simulated
client and parses only the status line and ``content-length``, so it measures the server.
``ceiling`` measures the client itself against a server that answers fixed bytes.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import os
import socket
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

FIXED = b"HTTP/1.1 200 OK\r\ncontent-type: application/json\r\ncontent-length: 2\r\n\r\n{}"


def run(coro):
    """Run ``coro`` on uvloop when it is installed (as uvicorn does), else on asyncio."""
    try:
        import uvloop
    except ImportError:
        return asyncio.run(coro)
    return uvloop.run(coro)


def request_bytes(method: str, path: str, headers: dict[str, str], body=None,
                  content_type: str = "application/json") -> bytes:
    data = b"" if body is None else json.dumps(body).encode()
    lines = [f"{method} {path} HTTP/1.1", "Host: 127.0.0.1", "Connection: keep-alive",
             *(f"{k}: {v}" for k, v in headers.items())]
    if body is not None:
        lines += [f"Content-Type: {content_type}", f"Content-Length: {len(data)}"]
    return ("\r\n".join(lines) + "\r\n\r\n").encode() + data


async def _exchange(reader, writer, raw: bytes) -> int:
    writer.write(raw)
    head = await reader.readuntil(b"\r\n\r\n")
    status = int(head[9:12])
    length = None
    for line in head.split(b"\r\n")[1:]:
        name, _, value = line.partition(b":")
        if name.strip().lower() == b"content-length":
            length = int(value)
    if length is None:
        raise RuntimeError("response without content-length")
    await reader.readexactly(length)
    return status


@dataclass
class Load:
    latencies: list[float]
    rate: float


async def hammer(port: int, raw: bytes, total: int, clients: int) -> Load:
    """``clients`` connections, each sending ``raw`` ``total // clients`` times in a row."""
    lat: list[float] = []

    async def one_client(n: int) -> None:
        reader, writer = await asyncio.open_connection("127.0.0.1", port)
        try:
            for _ in range(n):
                t = time.perf_counter()
                status = await _exchange(reader, writer, raw)
                lat.append(time.perf_counter() - t)
                if status >= 400:
                    raise RuntimeError(f"HTTP {status}")
        finally:
            writer.close()

    t0 = time.perf_counter()
    await asyncio.gather(*(one_client(total // clients) for _ in range(clients)))
    return Load(lat, len(lat) / (time.perf_counter() - t0))


async def _serve_fixed(port: int) -> None:
    async def handle(reader, writer) -> None:
        with contextlib.suppress(ConnectionError, asyncio.IncompleteReadError):
            while True:
                await reader.readuntil(b"\r\n\r\n")
                writer.write(FIXED)
        writer.close()

    server = await asyncio.start_server(handle, "127.0.0.1", port)
    await server.serve_forever()


def cpu_seconds(root_pid: int) -> float | None:
    """User + system CPU of a process and its descendants (Linux ``/proc``; None elsewhere).
    Per request, it is the server's cost whatever else the machine runs."""
    proc = Path("/proc")
    if not proc.is_dir():
        return None
    stats = {}
    for entry in proc.iterdir():
        if entry.name.isdigit():
            with contextlib.suppress(OSError):
                fields = (entry / "stat").read_text().rpartition(")")[2].split()
                stats[int(entry.name)] = (int(fields[1]), int(fields[11]) + int(fields[12]))
    tree, grew = {root_pid}, True
    while grew:
        more = {pid for pid, (ppid, _) in stats.items() if ppid in tree} - tree
        tree |= more
        grew = bool(more)
    return sum(stats[p][1] for p in tree if p in stats) / os.sysconf("SC_CLK_TCK")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def ceiling(total: int, clients: int) -> Load:
    """The client's own limit: the same load against a fixed-answer server in another process."""
    port = free_port()
    proc = subprocess.Popen([sys.executable, __file__, "serve-fixed", str(port)])
    try:
        for _ in range(200):
            with contextlib.suppress(OSError), socket.create_connection(("127.0.0.1", port)):
                break
            time.sleep(0.02)
        return run(hammer(port, request_bytes("GET", "/", {}), total, clients))
    finally:
        proc.kill()
        proc.wait()


if __name__ == "__main__" and sys.argv[1:2] == ["serve-fixed"]:
    run(_serve_fixed(int(sys.argv[2])))
