"""The reaper's pass over a fanned-out Monte Carlo campaign whose parent job went quiet.

Once a parent has fanned out, its work is its chunk tasks and its aggregation, and each claims
and beats its own attempt (``worker.campaign``, ``worker.beats``). The parent is never
re-queued, and a lost task never costs it one of its attempts:

- a claimed chunk (or aggregation) whose heartbeat stopped was lost with its worker: it is
  sent again at once, whatever the queue holds, and fails the campaign only after its own
  ``max_attempts``; then it counts as never claimed (below) until a worker claims it;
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
from dataclasses import dataclass
from datetime import datetime, timedelta
from typing import Any

from sqlalchemy import update
from sqlmodel import Session, select

from contract.settings import Settings
from contract.tasks import MC_AGGREGATE, MC_CHUNK
from storage.models import JobState, McCampaign, McChunk
from storage.models.base import utcnow
from worker import campaign as mc

log = logging.getLogger(__name__)

Send = Callable[[str, list[Any]], None]
Depth = Callable[[], "int | None"]


def fanned_out(engine, job_id: int) -> bool:
    with Session(engine) as db:
        return db.get(McCampaign, job_id) is not None


@dataclass(frozen=True)
class _Task:
    name: str
    args: list[Any]
    what: str
    attempts: int
    heartbeat_at: datetime | None


def _tasks(engine, job_id: int) -> tuple[McCampaign, list[_Task]]:
    """The campaign and its tasks still to do: the chunks not done, or else the aggregation."""
    with Session(engine) as db:
        camp = db.get(McCampaign, job_id)
        chunks = db.exec(select(McChunk.a, McChunk.b, McChunk.attempts, McChunk.heartbeat_at)
                         .where(McChunk.job_id == job_id, McChunk.done.is_(False))
                         .order_by(McChunk.a)).all()
    if chunks:
        return camp, [_Task(MC_CHUNK, [job_id, int(a), int(b)], f"chunk {a}-{b}", n, hb)
                      for a, b, n, hb in chunks]
    return camp, [_Task(MC_AGGREGATE, [job_id], "aggregation", camp.aggregate_attempts,
                        camp.aggregate_heartbeat_at)]


def _release(engine, job_id: int, task: _Task, stale: datetime) -> None:
    """A lost task, sent again, counts as unclaimed until a worker claims it: it is not sent
    once more while its message may be waiting."""
    with Session(engine) as db:
        if task.name == MC_CHUNK:
            db.execute(update(McChunk).where(
                McChunk.job_id == job_id, McChunk.a == task.args[1],
                McChunk.heartbeat_at < stale).values(heartbeat_at=None))
        else:
            db.execute(update(McCampaign).where(
                McCampaign.job_id == job_id, McCampaign.aggregate_heartbeat_at < stale)
                .values(aggregate_heartbeat_at=None))
        db.commit()


def reap_campaign(engine, settings: Settings, job_id: int, send: Send, depth: Depth) -> str:
    """Recover the lost tasks of campaign ``job_id``; what was done."""
    stale = utcnow() - timedelta(seconds=settings.heartbeat_timeout_s)
    camp, tasks = _tasks(engine, job_id)
    lost = [t for t in tasks if t.heartbeat_at is not None and t.heartbeat_at < stale]
    exhausted = [t for t in lost if t.attempts >= settings.max_attempts]
    if exhausted:
        t = exhausted[0]
        mc.end(engine, job_id, JobState.failed, "failed",
               error=f"worker lost: {t.what} had no heartbeat for "
                     f"{settings.heartbeat_timeout_s:g} s after {t.attempts} attempt(s)")
        log.warning("montecarlo job %s: %s lost after %s attempts; failed", job_id, t.what,
                    t.attempts)
        return "failed"
    unclaimed = [t for t in tasks if t.heartbeat_at is None]
    queued = depth() if unclaimed else None
    for t in lost:
        log.warning("montecarlo job %s: %s lost (attempt %s), sent again", job_id, t.what,
                    t.attempts)
        send(t.name, t.args)
        _release(engine, job_id, t, stale)
    resent = [] if queued else unclaimed
    for t in resent:
        log.warning("montecarlo job %s: %s not claimed and the queue empty, sent again",
                    job_id, t.what)
        send(t.name, t.args)
    message = None
    if unclaimed and queued:
        message = (f"waiting for a worker: {camp.chunks_done} of {camp.chunks_total} "
                   f"chunk(s) done, {queued} message(s) queued")
    mc.touch(engine, job_id, **({"message": message} if message else {}))
    return f"sent {len(lost) + len(resent)}" if lost or resent else "waiting"
