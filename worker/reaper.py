"""The reaper: running jobs whose heartbeat stopped are re-queued, or failed after N attempts."""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable
from datetime import timedelta

from sqlalchemy import and_, update
from sqlalchemy.engine import Engine
from sqlmodel import Session, select

from app.models import Job, JobState
from app.models.base import utcnow
from app.settings import Settings

log = logging.getLogger(__name__)


def reap_once(engine: Engine, settings: Settings, enqueue: Callable[[int], None]) -> list[int]:
    """One pass; returns the ids of the jobs re-queued or failed."""
    stale = utcnow() - timedelta(seconds=settings.heartbeat_timeout_s)
    with Session(engine) as db:
        rows = db.exec(select(Job.id, Job.attempts).where(
            Job.state == JobState.running.value, Job.heartbeat_at < stale)).all()
    touched = []
    for job_id, attempts in rows:
        where = and_(Job.id == job_id, Job.attempts == attempts,
                     Job.state == JobState.running.value, Job.heartbeat_at < stale)
        if attempts >= settings.max_attempts:
            values = {"state": JobState.failed.value, "finished_at": utcnow(),
                      "message": "failed", "error": f"worker lost: no heartbeat for "
                      f"{settings.heartbeat_timeout_s:g} s after {attempts} attempt(s)"}
        else:
            values = {"state": JobState.queued.value, "message": "re-queued after worker loss"}
        with Session(engine) as db:
            changed = db.execute(update(Job).where(where).values(**values)).rowcount
            db.commit()
        if changed:
            touched.append(job_id)
            if values["state"] == JobState.queued.value:
                log.warning("job %s: heartbeat stopped, re-queued (attempt %s)", job_id, attempts)
                enqueue(job_id)
            else:
                log.warning("job %s: heartbeat stopped, failed after %s attempts", job_id, attempts)
    return touched


def reaper_loop(engine: Engine, settings: Settings, enqueue: Callable[[int], None],
                stop: threading.Event) -> None:
    while not stop.wait(settings.reaper_interval_s):
        try:
            reap_once(engine, settings, enqueue)
        except Exception:  # keep the loop alive across transient database errors
            log.exception("reaper pass failed")


def start_reaper_thread(engine: Engine, settings: Settings,
                        enqueue: Callable[[int], None]) -> threading.Event:
    stop = threading.Event()
    threading.Thread(target=reaper_loop, args=(engine, settings, enqueue, stop),
                     name="ascent-reaper", daemon=True).start()
    return stop
