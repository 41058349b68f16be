"""Job submission: check, store, then publish the job's task message.

The job's row is committed before its message is published, so a worker that takes the message
finds the row. When the broker does not take the message, the job is failed (not left queued:
a retry submits it once) and the submission answers 503 with ``Retry-After``. A message lost
after a successful publish is sent again by the reaper (``worker.outbox``).
"""

from __future__ import annotations

import logging
from typing import Any

from sqlmodel import Session

from app.problems import Problem
from app.services import jobs
from app.services.dispatch import Dispatcher
from app.services.validated import ValidatedVersions
from app.settings import Settings

log = logging.getLogger(__name__)

RETRY_AFTER_S = 5


def broker_unavailable() -> Problem:
    """The answer to a submission whose message could not be published: its job was failed,
    not left queued, so a retry submits it once."""
    return Problem(503, "the job queue is unavailable; the job was not queued, submit it "
                   "again", headers={"Retry-After": str(RETRY_AFTER_S)})


def submit(db: Session, settings: Settings, team_id: int, user_id: int, job_type: str,
           version_id: int, options: dict[str, Any], validated: ValidatedVersions,
           dispatcher: Dispatcher) -> dict[str, Any]:
    """The queued job's columns with its ``id``, ``scenario_id`` and ``scenario_version``;
    a ``Problem`` for a refused submission or a broker that does not take the message."""
    row, ref = jobs.prepare(db, settings, team_id, user_id, job_type, version_id, options,
                            validated)
    (job_id,) = jobs.insert(db, [row])
    db.commit()
    try:
        dispatcher.enqueue(job_id)
    except Exception as err:
        log.warning("publishing job %s failed: %s", job_id, err)
        if jobs.not_published(db, [job_id], err):
            db.commit()
            raise broker_unavailable() from err
        db.commit()  # a worker claimed it meanwhile: it was published after all
    return {**row, **ref, "id": job_id}
