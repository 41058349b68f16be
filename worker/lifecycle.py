"""State changes of a job row, each one conditional so that concurrent workers cannot collide.

A worker *owns* a job while ``state == running`` and ``attempts`` equals the attempt it claimed.
"""

from __future__ import annotations

from datetime import timedelta

from sqlalchemy import and_, or_, update
from sqlalchemy.engine import Engine
from sqlmodel import Session

from storage.models import Job, JobState
from storage.models.base import utcnow


def _update(engine: Engine, where, **values) -> int:
    with Session(engine) as db:
        rc = db.execute(update(Job).where(where).values(**values)).rowcount
        db.commit()
        return rc


def claim(engine: Engine, job_id: int, heartbeat_timeout_s: float, max_attempts: int) -> int | None:
    """Mark the job running for a new attempt; the attempt number, or None if not claimable."""
    now = utcnow()
    stale = now - timedelta(seconds=heartbeat_timeout_s)
    where = and_(Job.id == job_id, Job.cancel_requested.is_(False), Job.attempts < max_attempts,
                 or_(Job.state == JobState.queued.value,
                     and_(Job.state == JobState.running.value, Job.heartbeat_at < stale)))
    with Session(engine) as db:
        rc = db.execute(update(Job).where(where).values(
            state=JobState.running.value, attempts=Job.attempts + 1, heartbeat_at=now,
            started_at=now, message="started", error=None)).rowcount
        db.commit()
        if rc == 0:
            return None
        return db.get(Job, job_id).attempts


def cancel_if_queued(engine: Engine, job_id: int) -> bool:
    return _update(engine, and_(Job.id == job_id, Job.state == JobState.queued.value,
                                Job.cancel_requested.is_(True)),
                   state=JobState.cancelled.value, finished_at=utcnow(),
                   message="cancelled before start") > 0


def beat(engine: Engine, job_id: int, attempt: int, **values) -> bool:
    """Heartbeat (and progress); False when this attempt no longer owns the job."""
    return _update(engine, _owned(job_id, attempt), heartbeat_at=utcnow(), **values) > 0


def finish(engine: Engine, job_id: int, attempt: int, state: JobState, *, message: str = "",
           error: str | None = None, progress: float | None = None) -> bool:
    values = {"state": state.value, "finished_at": utcnow(), "message": message[:500],
              "error": error}
    if progress is not None:
        values["progress"] = progress
    return _update(engine, _owned(job_id, attempt), **values) > 0


def _owned(job_id: int, attempt: int):
    return and_(Job.id == job_id, Job.attempts == attempt, Job.state == JobState.running.value)
