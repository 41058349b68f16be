"""The heartbeat: a small child process that beats the row of the task its parent runs.

Why a process. The engine calls its ``progress`` and ``should_cancel`` callbacks only while it
steps a flight. It makes none while it builds its functions, generates their C and compiles it,
nor while the runner writes its files and figures. A heartbeat written from those callbacks
alone stopped for longer than the timeout, and the reaper re-queued jobs that were running
(``benchmarks/heartbeat_gaps.py`` measures the gaps and the longest GIL hold). A child process
beats every interval whatever its parent does: a native call that holds the parent's GIL
cannot delay it, and a parent that dies closes the child's stdin, so the child ends with it
(``kill -9``, a hard time limit, a recycled pool process).

The protocol is one JSON line per change on the child's stdin: first ``{"url", "interval_s"}``,
then ``{"beat": target}`` or ``{"beat": null}``. A target is a ``worker.beats`` dict. The beat
is conditional on ownership: once a target is no longer owned by its attempt, the child stops
beating it, and the task notices at its next check (``worker.monitor``).

Run as ``python -m worker.heartbeat``. One child serves a whole process
(``shared_heartbeat``), so a task pays one JSON line, not a process start.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import select
import subprocess
import sys
from collections.abc import Iterator
from functools import lru_cache
from typing import Any

log = logging.getLogger(__name__)

READY_TIMEOUT_S = 60.0


class Heartbeat:
    """The parent's side: starts the child on first use, and again if it died."""

    def __init__(self, database_url: str, interval_s: float):
        self.database_url, self.interval_s = database_url, interval_s
        self._proc: subprocess.Popen | None = None
        self._ready = False

    def start(self) -> None:
        """Start the child now, without waiting for it (a pool process does at its start:
        Celery gives a new pool process a few seconds to report, and the child's imports
        take that long on a loaded machine)."""
        self._spawn()

    def _spawn(self) -> subprocess.Popen:
        if self._proc is None or self._proc.poll() is not None:
            proc = subprocess.Popen([sys.executable, "-m", "worker.heartbeat"],
                                    stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                    close_fds=True)
            self._write(proc, {"url": self.database_url, "interval_s": self.interval_s})
            self._proc, self._ready = proc, False
        return self._proc

    def _child(self) -> subprocess.Popen:
        proc = self._spawn()
        if not self._ready:
            self._wait_ready(proc)
            self._ready = True
        return proc

    @staticmethod
    def _wait_ready(proc: subprocess.Popen) -> None:
        """Wait until the child can beat (its imports and first connection take a second,
        and several on a loaded machine: a claim beaten only after that looks stale)."""
        ready, _, _ = select.select([proc.stdout], [], [], READY_TIMEOUT_S)
        if not ready or proc.stdout.readline() != b"ready\n":
            log.warning("the heartbeat process is not ready after %g s", READY_TIMEOUT_S)

    @staticmethod
    def _write(proc: subprocess.Popen, message: dict[str, Any]) -> None:
        proc.stdin.write(json.dumps(message).encode() + b"\n")
        proc.stdin.flush()

    def _send(self, message: dict[str, Any]) -> None:
        try:
            self._write(self._child(), message)
        except OSError:  # the child died between the check and the write: once more
            self._proc = None
            self._write(self._child(), message)

    @contextlib.contextmanager
    def beating(self, target: dict[str, Any]) -> Iterator[None]:
        """Beat ``target`` every interval while the block runs."""
        self._send({"beat": target})
        try:
            yield
        finally:
            with contextlib.suppress(OSError):
                self._send({"beat": None})

    def close(self) -> None:
        if self._proc is not None:
            with contextlib.suppress(OSError):
                self._proc.stdin.close()
            try:
                self._proc.wait(5)
            except subprocess.TimeoutExpired:
                self._proc.kill()
            self._proc = None


@lru_cache(maxsize=4)
def _shared(database_url: str, interval_s: float, pid: int) -> Heartbeat:
    return Heartbeat(database_url, interval_s)


def shared_heartbeat(database_url: str, interval_s: float) -> Heartbeat:
    """The heartbeat of this process (a forked child gets its own)."""
    return _shared(database_url, interval_s, os.getpid())


class _Lines:
    """Lines of a file descriptor, read unbuffered so that ``select`` sees every one."""

    def __init__(self, fd: int):
        self.fd, self.buf = fd, b""

    def next(self, timeout_s: float | None) -> bytes | None:
        """The next line; None when none came within ``timeout_s``; b"" at end of file."""
        while b"\n" not in self.buf:
            ready, _, _ = select.select([self.fd], [], [], timeout_s)
            if not ready:
                return None
            chunk = os.read(self.fd, 4096)
            if not chunk:
                return b""
            self.buf += chunk
        line, _, self.buf = self.buf.partition(b"\n")
        return line + b"\n"


def run_child(fd: int) -> None:
    """The child's loop: beat the current target every interval until end of file."""
    from storage.db import make_engine
    from worker.beats import beat

    lines = _Lines(fd)
    config = json.loads(lines.next(None) or b"{}")
    if "url" not in config:
        return
    engine, interval = make_engine(config["url"]), float(config["interval_s"])
    with engine.connect():
        pass
    os.write(sys.stdout.fileno(), b"ready\n")
    target = None
    try:
        while True:
            line = lines.next(interval)
            if line == b"":
                return
            if line is not None:
                target = json.loads(line)["beat"]
            if target is not None and not _beat_once(beat, engine, target):
                target = None
    finally:
        engine.dispose()


def _beat_once(beat, engine, target: dict[str, Any]) -> bool:
    """One beat; False once the target is no longer owned. A database error is logged and
    the target kept (the next beat may go through)."""
    try:
        return beat(engine, target)
    except Exception:  # noqa: BLE001 - a transient database error must not end the beat
        log.warning("heartbeat of %s failed", target, exc_info=True)
        return True


if __name__ == "__main__":
    logging.basicConfig(level=logging.WARNING, format="%(asctime)s heartbeat %(message)s")
    run_child(sys.stdin.fileno())
