"""The reaper's pass over a fanned-out Monte Carlo campaign whose parent job went quiet.

Once a parent has fanned out, its work is its chunk tasks and its aggregation, and each claims
and beats its own attempt (``worker.campaign``, ``worker.beats``). The parent is never
re-queued, and a lost task never costs it one of its attempts:

- a claimed chunk (or aggregation) whose heartbeat stopped was lost with its worker: it is
  sent again at once, whatever the queue holds, and fails the campaign only after its own
  ``max_attempts``;
- a chunk (or aggregation) never claimed is waiting in the broker's queue, or its message was
  lost (a worker killed between taking and claiming it, a broker that lost it). While the
  queue holds messages it may be waiting behind other work, and the parent is kept alive;
  once the queue is empty (or its depth unknown) it is sent again. A duplicate message is
  harmless: the claim lets one attempt run.

The parent's ``heartbeat_at`` is the campaign's last sign of life (every task's beat refreshes
it); the reaper refreshes it too after acting, so it acts at most once per heartbeat timeout.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from datetime import datetime, timedelta
from typing import Any

from sqlmodel import Session, select

from app.models import JobState, McCampaign, McChunk
from app.models.base import utcnow
from app.settings import Settings
from worker import campaign as mc
from worker.celery_app import MC_AGGREGATE, MC_CHUNK

log = logging.getLogger(__name__)

Send = Callable[[str, list[Any]], None]
Depth = Callable[[], "int | None"]


def fanned_out(engine, job_id: int) -> bool:
    with Session(engine) as db:
        return db.get(McCampaign, job_id) is not None


def _is_lost(heartbeat_at: datetime | None, stale: datetime) -> bool:
    return heartbeat_at is not None and heartbeat_at < stale


def reap_campaign(engine, settings: Settings, job_id: int, send: Send, depth: Depth) -> str:
    """Recover the lost tasks of campaign ``job_id``; what was done."""
    stale = utcnow() - timedelta(seconds=settings.heartbeat_timeout_s)
    with Session(engine) as db:
        camp = db.get(McCampaign, job_id)
        chunks = db.exec(select(McChunk.a, McChunk.b, McChunk.attempts, McChunk.heartbeat_at)
                         .where(McChunk.job_id == job_id, McChunk.done.is_(False))
                         .order_by(McChunk.a)).all()
    if chunks:
        tasks = [((MC_CHUNK, [job_id, int(a), int(b)]), f"chunk {a}-{b}", n, hb)
                 for a, b, n, hb in chunks]
    else:
        tasks = [((MC_AGGREGATE, [job_id]), "aggregation", camp.aggregate_attempts,
                  camp.aggregate_heartbeat_at)]
    lost = [t for t in tasks if _is_lost(t[3], stale)]
    exhausted = [t for t in lost if t[2] >= settings.max_attempts]
    if exhausted:
        _, what, attempts, _ = exhausted[0]
        mc.end(engine, job_id, JobState.failed, "failed",
               error=f"worker lost: {what} had no heartbeat for "
                     f"{settings.heartbeat_timeout_s:g} s after {attempts} attempt(s)")
        log.warning("montecarlo job %s: %s lost after %s attempts; failed", job_id, what,
                    attempts)
        return "failed"
    unclaimed = [t for t in tasks if t[3] is None]
    queued = depth() if unclaimed else None
    resend = lost + (unclaimed if not queued else [])
    for (name, args), what, attempts, _ in resend:
        log.warning("montecarlo job %s: %s %s, sent again", job_id, what,
                    "lost" if attempts else "never claimed")
        send(name, args)
    message = None
    if unclaimed and queued:
        message = (f"waiting for a worker: {camp.chunks_done} of {camp.chunks_total} "
                   f"chunk(s) done, {queued} message(s) queued")
    mc.touch(engine, job_id, **({"message": message} if message else {}))
    return f"sent {len(resend)}" if resend else "waiting"
