"""``ascent api --workers N`` serves from N uvicorn worker processes; uvicorn replaces one that
dies, and SIGTERM stops them all."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import httpx
import pytest

from app.serve import settings_env
from contract.settings import Settings
from support.live import ROOT, free_port, kill_worker, wait_for

pytestmark = pytest.mark.skipif(not Path("/proc").is_dir(), reason="reads /proc")


def _workers(pid: int) -> set[int]:
    """The uvicorn worker processes of ``pid``: its children started by multiprocessing."""
    out = set()
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                ppid = int((entry / "stat").read_text().rpartition(")")[2].split()[1])
                cmd = (entry / "cmdline").read_bytes()
            except (OSError, IndexError):
                continue
            if ppid == pid and b"multiprocessing" in cmd and b"resource_tracker" not in cmd:
                out.add(int(entry.name))
    return out


def _two(pids: set[int]) -> set[int] | None:
    return pids if len(pids) == 2 else None


def _healthy(port: int) -> bool:
    try:
        return httpx.get(f"http://127.0.0.1:{port}/api/v1/health", timeout=2).status_code == 200
    except httpx.HTTPError:
        return False


def test_api_workers_serve_restart_and_stop(tmp_path):
    settings = Settings(var_dir=tmp_path / "var")
    port = free_port()
    env = {**os.environ, **settings_env(settings)}
    api = subprocess.Popen([sys.executable, "-m", "app.cli", "api", "--port", str(port),
                            "--workers", "2"], env=env, cwd=ROOT, start_new_session=True)
    try:
        wait_for(lambda: _healthy(port), 60, "the API")
        procs = wait_for(lambda: _two(_workers(api.pid)), 30, "two API processes")
        victim = min(procs)
        os.kill(victim, signal.SIGKILL)
        survivors = wait_for(lambda: _two(_workers(api.pid) - {victim}), 30,
                             "a process in place of the dead one")
        wait_for(lambda: _healthy(port), 60, "the API again")
        api.send_signal(signal.SIGTERM)
        assert api.wait(30) == 0
        wait_for(lambda: not any(Path(f"/proc/{p}").exists() for p in survivors), 15,
                 "the API processes to stop")
    finally:
        kill_worker(api)
