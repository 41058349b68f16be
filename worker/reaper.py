"""The reaper: running jobs whose heartbeat stopped are re-queued, or failed after N attempts.

A Monte Carlo parent that has fanned out beats only while one of its chunks runs. When every
worker is busy with other work its chunks wait in the broker's queue and the parent's heartbeat
stops although nothing is lost; re-queueing it would send its chunks again, and after N attempts
fail a campaign that was only waiting. So a stale fanned-out parent with chunks to do is kept
alive while the broker's queue holds messages, and re-queued (which re-sends its undone chunks)
only once the queue is empty: then its chunks can no longer be waiting, they were lost.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable
from datetime import timedelta

from sqlalchemy import and_, update
from sqlalchemy.engine import Engine
from sqlmodel import Session, select

from app.models import Job, JobState, McCampaign
from app.models.base import utcnow
from app.settings import Settings

log = logging.getLogger(__name__)


QueueDepth = Callable[[], "int | None"]


def queue_depth(app, queue: str) -> int | None:
    """Messages waiting in the broker's ``queue`` (None when the broker cannot tell). On Redis
    an empty queue is no key at all, and the passive declare answers NOT_FOUND: that is a
    depth of 0, not an error (it was logged with a traceback at every reaper pass)."""
    from kombu.exceptions import ChannelError

    try:
        with app.connection_for_write() as conn:
            return int(conn.default_channel.queue_declare(queue=queue, passive=True)[1])
    except ChannelError as err:
        if "NOT_FOUND" in str(err):
            return 0
        log.warning("reaper: cannot read the depth of queue %r: %s", queue, err)
        return None
    except Exception:  # noqa: BLE001 - an unknown depth only disables the wait
        log.warning("reaper: cannot read the depth of queue %r", queue, exc_info=True)
        return None


def _waiting_chunks(db: Session, job_id: int) -> tuple[int, int] | None:
    """(chunks done, chunks total) of a fanned-out campaign with chunks still to do."""
    camp = db.get(McCampaign, job_id)
    if camp is None or camp.chunks_done >= camp.chunks_total:
        return None
    return camp.chunks_done, camp.chunks_total


def _keep_waiting(engine: Engine, job_id: int, where, depth: int) -> bool:
    """Refresh the heartbeat of a campaign whose chunks wait for a worker."""
    with Session(engine) as db:
        waiting = _waiting_chunks(db, job_id)
        if waiting is None:
            return False
        done, total = waiting
        msg = (f"waiting for a worker: {done} of {total} chunk(s) done, "
               f"{depth} message(s) queued")
        changed = db.execute(update(Job).where(where).values(heartbeat_at=utcnow(),
                                                             message=msg)).rowcount
        db.commit()
    if changed:
        log.info("job %s: chunks queued behind other work (%s messages), kept", job_id, depth)
    return changed > 0


def reap_once(engine: Engine, settings: Settings, enqueue: Callable[[int], None],
              depth: QueueDepth | None = None) -> list[int]:
    """One pass; returns the ids of the jobs re-queued or failed. ``depth`` reads how many
    messages wait in the broker (see the module's note on Monte Carlo parents)."""
    stale = utcnow() - timedelta(seconds=settings.heartbeat_timeout_s)
    with Session(engine) as db:
        rows = db.exec(select(Job.id, Job.attempts, Job.type).where(
            Job.state == JobState.running.value, Job.heartbeat_at < stale)).all()
    touched = []
    queued: int | None = None
    for job_id, attempts, kind in rows:
        where = and_(Job.id == job_id, Job.attempts == attempts,
                     Job.state == JobState.running.value, Job.heartbeat_at < stale)
        if kind == "montecarlo" and depth is not None:
            queued = depth() if queued is None else queued
            if queued and _keep_waiting(engine, job_id, where, queued):
                continue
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
                stop: threading.Event, depth: QueueDepth | None = None) -> None:
    while not stop.wait(settings.reaper_interval_s):
        try:
            reap_once(engine, settings, enqueue, depth)
        except Exception:  # keep the loop alive across transient database errors
            log.exception("reaper pass failed")


def start_reaper_thread(engine: Engine, settings: Settings, enqueue: Callable[[int], None],
                        depth: QueueDepth | None = None) -> threading.Event:
    stop = threading.Event()
    threading.Thread(target=reaper_loop, args=(engine, settings, enqueue, stop, depth),
                     name="ascent-reaper", daemon=True).start()
    return stop
