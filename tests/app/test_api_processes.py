"""Several API processes on one port (``ascent api --workers N``): each listens on a socket of
its own, so the kernel spreads connections over them; a dead one is replaced; SIGTERM stops
all. And the SQLite write gate, which queues writers across processes."""

from __future__ import annotations

import multiprocessing
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import httpx
import pytest

from app.serve import settings_env
from contract.settings import Settings
from storage.db import WriteGate, make_engine
from support.live import free_port, kill_worker, wait_for

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.skipif(not hasattr(socket, "SO_REUSEPORT"), reason="needs SO_REUSEPORT")


def _children(pid: int) -> set[int]:
    out = set()
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                ppid = int((entry / "stat").read_text().rpartition(")")[2].split()[1])
            except (OSError, IndexError):
                continue
            if ppid == pid:
                out.add(int(entry.name))
    return out


def _established_inodes(port: int) -> set[str]:
    """Socket inodes of established TCP connections whose local port is ``port``."""
    out = set()
    for line in Path("/proc/net/tcp").read_text().splitlines()[1:]:
        f = line.split()
        if int(f[1].rsplit(":", 1)[1], 16) == port and f[3] == "01":
            out.add(f[9])
    return out


def _sockets_of(pid: int) -> set[str]:
    out = set()
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        try:
            target = os.readlink(fd)
        except OSError:
            continue
        if target.startswith("socket:["):
            out.add(target[8:-1])
    return out


def _wait_healthy(port: int, timeout: float = 60.0) -> None:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            httpx.get(f"http://127.0.0.1:{port}/api/v1/health", timeout=1).raise_for_status()
            return
        except httpx.HTTPError:
            time.sleep(0.1)
    raise AssertionError("the API did not answer")


def test_api_processes_share_connections_restart_and_stop(tmp_path):
    settings = Settings(var_dir=tmp_path / "var")
    port = free_port()
    env = {**os.environ, **settings_env(settings)}
    api = subprocess.Popen([sys.executable, "-m", "app.cli", "api", "--port", str(port),
                            "--workers", "2"], env=env, cwd=ROOT, start_new_session=True)
    try:
        _wait_healthy(port)
        procs = wait_for(lambda: (c := _children(api.pid)) and len(c) == 2 and c)
        conns = [socket.create_connection(("127.0.0.1", port)) for _ in range(24)]
        for c in conns:  # one request each, so every connection has been accepted
            c.sendall(b"GET /api/v1/health HTTP/1.1\r\nHost: x\r\n\r\n")
            assert c.recv(65536).startswith(b"HTTP/1.1 200")
        held = {pid: len(_sockets_of(pid) & _established_inodes(port)) for pid in procs}
        assert sum(held.values()) == 24 and min(held.values()) >= 1, held  # (2^-23 by chance)
        for c in conns:
            c.close()
        victim = min(procs)
        os.kill(victim, signal.SIGKILL)
        wait_for(lambda: len(_children(api.pid) - {victim}) == 2)
        _wait_healthy(port)
        survivors = _children(api.pid)
        api.send_signal(signal.SIGTERM)
        assert api.wait(30) == 0
        wait_for(lambda: not any(Path(f"/proc/{p}").exists() for p in survivors), 15)
    finally:
        kill_worker(api)


def _hold(path: str, ready, seconds: float) -> None:
    engine = make_engine(f"sqlite:///{path}")
    with WriteGate(engine):
        ready.set()
        time.sleep(seconds)


def test_sqlite_write_gate_queues_writers_of_other_processes(tmp_path):
    path = str(tmp_path / "gate.db")
    ctx = multiprocessing.get_context("spawn")
    ready = ctx.Event()
    holder = ctx.Process(target=_hold, args=(path, ready, 0.8))
    holder.start()
    try:
        assert ready.wait(30)
        t0 = time.monotonic()
        with WriteGate(make_engine(f"sqlite:///{path}")):
            waited = time.monotonic() - t0
        assert waited > 0.3, waited
    finally:
        holder.join(10)
    assert (tmp_path / "gate.db-writers.lock").exists()
