"""``ascent serve`` as a service manager runs it: stdout a pipe, stopped by a signal."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import httpx
import pytest

from support.live import ROOT, free_port, wait_for


def _children() -> dict[int, list[int]]:
    """Parent pid -> child pids, read from /proc."""
    tree: dict[int, list[int]] = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            ppid = int(stat.rsplit(")", 1)[1].split()[1])
            tree.setdefault(ppid, []).append(int(entry.name))
    return tree


def _descendants(pid: int) -> set[int]:
    tree, out, todo = _children(), set(), [pid]
    while todo:
        for child in tree.get(todo.pop(), []):
            out.add(child)
            todo.append(child)
    return out


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


@pytest.mark.skipif(not Path("/proc").is_dir(), reason="reads the process tree from /proc")
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT], ids=["SIGTERM", "SIGINT"])
def test_serve_prints_the_link_at_once_and_stops_its_worker(tmp_path, sig):
    """The sign-in link is readable from a pipe while the service runs (it was held in the
    pipe's buffer until exit), and SIGTERM (what docker stop, systemd and CI send) or SIGINT
    stops the API and the Celery worker with its pool: no process outlives ``ascent serve``
    (SIGTERM used to leave the worker running with parent 1)."""
    port = free_port()
    env = {k: v for k, v in os.environ.items() if k not in ("DATABASE_URL", "BROKER_URL")}
    env.update(VAR_DIR=str(tmp_path / "var"), SHUTDOWN_GRACE_S="10")
    proc = subprocess.Popen([sys.executable, "-m", "app.cli", "serve", "--port", str(port)],
                            cwd=ROOT, env=env, stdout=subprocess.PIPE,
                            stderr=(tmp_path / "serve.log").open("wb"), text=True)
    lines: list[str] = []
    reader = threading.Thread(target=lambda: lines.extend(proc.stdout), daemon=True)
    reader.start()
    family: set[int] = set()
    try:
        link = wait_for(lambda: next((x.strip() for x in lines if "token-login?token=" in x),
                                     None), 60, "the sign-in link on stdout")
        assert link.startswith(f"http://127.0.0.1:{port}/api/v1/auth/token-login?token=")
        wait_for(lambda: _get(f"http://127.0.0.1:{port}/api/v1/health"), 60, "the API")
        # the worker and its pool (one process per core) are up
        family = wait_for(lambda: d if len(d := _descendants(proc.pid)) >= 2 else None, 60,
                          "the Celery worker and its pool")
        proc.send_signal(sig)
        code = proc.wait(40)
    finally:
        if proc.poll() is None:
            proc.kill()
        time.sleep(0.2)
        left = sorted(p for p in family | _descendants(proc.pid) if _alive(p))
        for pid in left:  # do not leave them to the next test
            os.kill(pid, signal.SIGKILL)
    assert code == 0
    assert left == [], (tmp_path / "serve.log").read_text()[-3000:]


def _get(url: str) -> bool:
    try:
        return httpx.get(url, timeout=2).status_code == 200
    except httpx.HTTPError:
        return False
