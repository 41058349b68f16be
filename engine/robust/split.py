"""Per-point work of a robust analysis on two cores.

The worst-case searches of the points are independent of each other. ``on_two_cores`` runs
the second half of them in a forked child process, which inherits the analysis (the family's
compiled plant functions, the sampled table) without pickling it and sends back only its
results through a pipe, while this process runs the first half. It stays in one process
where a child cannot be started: in a daemonic process (a Celery prefork worker's pool
child), on one core, or where the platform has no ``fork``. The results are the same either
way: each point's search keeps its own caches.
"""

from __future__ import annotations

import logging
import multiprocessing as mp
import os
from collections.abc import Callable, Sequence
from typing import Any

log = logging.getLogger(__name__)


def can_fork() -> bool:
    """Whether a second process may be started here (module docstring)."""
    return ((os.cpu_count() or 1) >= 2 and not mp.current_process().daemon
            and "fork" in mp.get_all_start_methods())


def _child(conn, work: Callable[[int], Any], items: Sequence[int]) -> None:
    try:
        conn.send(("ok", [work(i) for i in items]))
    except BaseException as err:  # noqa: BLE001 - sent to the parent, raised there
        conn.send(("error", err))
    finally:
        conn.close()


def on_two_cores(work: Callable[[int], Any], items: Sequence[int],
                 tick: Callable[[int], None] | None = None) -> list:
    """``[work(i) for i in items]``, the second half in a forked child where one may be
    started; ``tick(done)`` after each item done here (the child's count at its end)."""
    items = list(items)
    half = (len(items) + 1) // 2
    if len(items) < 2 or not can_fork():
        return _here(work, items, tick, 0)
    ctx = mp.get_context("fork")
    parent, child = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(child, work, items[half:]), daemon=True)
    proc.start()
    child.close()
    try:
        first = _here(work, items[:half], tick, 0)
        try:
            status, payload = parent.recv()
        except EOFError:
            log.warning("the second process ended without its results: running them here")
            status, payload = "ok", _here(work, items[half:], None, half)
        if status == "error":
            raise payload
    finally:
        if proc.is_alive():
            proc.terminate()
        proc.join()
        parent.close()
    if tick is not None:
        tick(len(items))
    return first + payload


def _here(work, items, tick, offset: int) -> list:
    out = []
    for k, i in enumerate(items):
        out.append(work(i))
        if tick is not None:
            tick(offset + k + 1)
    return out
