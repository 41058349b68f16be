"""Progress and cancel callbacks for the engine, throttled, backed by the job row."""

from __future__ import annotations

import logging
import time

from sqlalchemy.engine import Engine
from sqlmodel import Session, select

from storage.models import Job, JobState
from worker import lifecycle

log = logging.getLogger(__name__)


class LostOwnership(InterruptedError):
    """The job was re-queued or finished elsewhere while this attempt ran."""


class JobTimeLimit(TimeoutError):
    pass


class Monitor:
    """``progress(fraction, message)`` writes at most ``1/interval`` times per second;
    ``should_cancel()`` reads ``cancel_requested`` and the job's owner at the same rate, and
    raises when the attempt lost the job or ran past the job time limit. The heartbeat is the
    heartbeat process's (``worker.heartbeat``): these run only while the engine steps."""

    def __init__(self, engine: Engine, job_id: int, attempt: int, interval_s: float,
                 time_limit_s: float, clock=time.monotonic):
        self.engine, self.job_id, self.attempt = engine, job_id, attempt
        self.interval_s, self.clock = interval_s, clock
        self.deadline = clock() + time_limit_s
        self._last_progress = -float("inf")
        self._last_check = clock()
        self._cancel = False

    def progress(self, fraction: float, message: str = "") -> None:
        now = self.clock()
        if now - self._last_progress < self.interval_s and fraction < 1.0:
            return
        self._last_progress = now
        frac = min(max(float(fraction), 0.0), 1.0)
        if not lifecycle.beat(self.engine, self.job_id, self.attempt, progress=frac,
                              message=str(message)[:500]):
            raise LostOwnership("job no longer owned by this attempt")

    def should_cancel(self) -> bool:
        now = self.clock()
        if now > self.deadline:
            raise JobTimeLimit("job time limit exceeded")
        if now - self._last_check < self.interval_s:
            return self._cancel
        self._last_check = now
        with Session(self.engine) as db:
            state, attempts, cancel = db.exec(select(Job.state, Job.attempts,
                                                     Job.cancel_requested)
                                              .where(Job.id == self.job_id)).one()
        if state != JobState.running.value or attempts != self.attempt:
            raise LostOwnership("job no longer owned by this attempt")
        self._cancel = bool(cancel)
        return self._cancel
