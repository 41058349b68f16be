"""The outbox: a queued job whose task message may not exist is published again.

A job's row is committed before its message is published, and the two can part: the API may
stop between them, or a broker may lose a message (a worker killed between taking a message
and claiming its job; a Redis without persistence restarted). ``jobs.published_at`` records the
last hand-over to the broker (the API sets it after publishing, the reaper when it publishes).
The reaper publishes again a queued job

- never published, once it is older than the heartbeat timeout (the API had that long);
- published longer than the heartbeat timeout ago and still unclaimed, once the broker's queue
  is empty (or its depth unknown): its message cannot be waiting any more.

Publishing again is idempotent: ``worker.lifecycle.claim`` lets one message run a queued job
and skips the others.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from datetime import timedelta
from typing import Any

from sqlalchemy import or_, update
from sqlalchemy.engine import Engine
from sqlmodel import Session, select

from contract.settings import Settings
from contract.tasks import RUN_JOB
from storage.models import Job, JobState
from storage.models.base import utcnow

log = logging.getLogger(__name__)


def publish(engine: Engine, send: Callable[[str, list[Any]], None], job_id: int) -> None:
    """Send the job's task and record when."""
    send(RUN_JOB, [job_id])
    with Session(engine) as db:
        db.execute(update(Job).where(Job.id == job_id).values(published_at=utcnow()))
        db.commit()


def republish(engine: Engine, settings: Settings, send: Callable[[str, list[Any]], None],
              depth: Callable[[], int | None]) -> list[int]:
    """One outbox pass; the ids of the jobs published again."""
    old = utcnow() - timedelta(seconds=settings.heartbeat_timeout_s)
    queued = Job.state == JobState.queued.value
    with Session(engine) as db:
        never = list(db.exec(select(Job.id).where(queued, Job.published_at.is_(None),
                                                  Job.created_at < old)))
        unclaimed = list(db.exec(select(Job.id).where(queued, Job.published_at < old)))
    if unclaimed and depth():
        unclaimed = []  # their messages may be waiting behind others
    out = []
    for job_id in never + unclaimed:
        with Session(engine) as db:  # still queued and not published meanwhile
            still = db.exec(select(Job.id).where(Job.id == job_id, queued, or_(
                Job.published_at.is_(None), Job.published_at < old))).first()
        if still is None:
            continue
        log.warning("job %s: queued, its message %s; published again", job_id,
                    "never sent" if job_id in never else "not taken")
        publish(engine, send, job_id)
        out.append(job_id)
    return out
