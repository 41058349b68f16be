"""Job submission with group commit: the submissions that arrive together are written together.

While one batch is in the threadpool (authenticate, check, insert, commit, publish), the
submissions that arrive queue up and go as the next batch. A lone client takes the same path as
before, a batch of one. Twenty concurrent clients share one threadpool hop, one transaction, one
commit and one broker connection per batch instead of one each, which is what bounds submission
latency under load. Each submission keeps its own answer: one refused (401, 403, 404, 422) or
failing does not affect the others of its batch. When the broker cannot take the messages,
the batch's jobs are failed (not left queued) and each answers 503 with ``Retry-After``.
"""

from __future__ import annotations

import asyncio
import logging
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from sqlalchemy.engine import Engine
from sqlalchemy.exc import SQLAlchemyError
from sqlmodel import Session
from starlette.concurrency import run_in_threadpool

from app.problems import Problem
from app.services import jobs
from app.services.dispatch import Dispatcher
from app.services.validated import ValidatedVersions
from contract.settings import Settings

log = logging.getLogger(__name__)

MAX_BATCH = 64
RETRY_AFTER_S = 5


def broker_unavailable() -> Problem:
    """The answer to a submission whose message could not be published: its job was failed,
    not left queued, so a retry submits it once."""
    return Problem(503, "the job queue is unavailable; the job was not queued, submit it "
                   "again", headers={"Retry-After": str(RETRY_AFTER_S)})


@dataclass(frozen=True)
class Submission:
    """One request: its credential and team choice (resolved in the batch) and its job."""

    credential: Any
    team: str | None
    job_type: str
    version_id: int
    options: dict[str, Any]


Authorize = Callable[[Any, Settings, Any, str | None], Any]  # (conn, settings, cred, team) -> Caller


class Submissions:
    """The submission queue of one API process (``app.state.submissions``)."""

    def __init__(self, engine: Engine, settings: Settings, validated: ValidatedVersions,
                 dispatcher: Dispatcher, gate, authorize: Authorize):
        self.engine, self.settings, self.validated = engine, settings, validated
        self.dispatcher, self.gate, self.authorize = dispatcher, gate, authorize
        self._queue: list[tuple[Submission, asyncio.Future]] = []
        self._drainer: asyncio.Task | None = None

    async def submit(self, sub: Submission) -> dict[str, Any]:
        """The queued job's row (with ``scenario_id`` and ``scenario_version``), or the
        submission's own error."""
        fut = asyncio.get_running_loop().create_future()
        self._queue.append((sub, fut))
        if self._drainer is None:
            self._drainer = asyncio.create_task(self._drain())
        return await fut

    async def _drain(self) -> None:
        batch: list[tuple[Submission, asyncio.Future]] = []
        try:
            while self._queue:
                batch, self._queue = self._queue[:MAX_BATCH], self._queue[MAX_BATCH:]
                results = await run_in_threadpool(self.write, [s for s, _ in batch])
                for (_, fut), res in zip(batch, results, strict=True):
                    if fut.done():  # the client went away
                        continue
                    if isinstance(res, BaseException):
                        fut.set_exception(res)
                    else:
                        fut.set_result(res)
        except BaseException as err:  # a bug, or shutdown: fail what waits, keep no queue
            for _, fut in batch + self._queue:
                if not fut.done():
                    fut.set_exception(err)
            self._queue = []
            if not isinstance(err, Exception):
                raise
            log.exception("a batch of %d submissions failed", len(batch))
        finally:
            self._drainer = None

    def write(self, batch: list[Submission]) -> list[dict[str, Any] | BaseException]:
        """Check, insert, commit and publish a batch; per submission its row or its error."""
        out: list[dict[str, Any] | BaseException | None] = [None] * len(batch)
        with Session(self.engine, expire_on_commit=False) as db:
            ready = self._prepare(db, batch, out)
            db.rollback()  # end the reads: only the insert holds the write gate
            with self.gate:
                ids = self._insert(db, ready, out)
        done = [(k, row) for (k, row), job_id in zip(ready, ids, strict=True) if job_id is not None]
        try:
            self.dispatcher.enqueue_many([row["id"] for _, row in done])
        except Exception as err:
            log.warning("publishing %d jobs failed: %s", len(done), err)
            failed = set(self._not_published([row["id"] for _, row in done], err))
            for k, row in done:
                out[k] = broker_unavailable() if row["id"] in failed else row
        else:
            for k, row in done:
                out[k] = row
        return out

    def _not_published(self, job_ids: list[int], err: Exception) -> list[int]:
        with Session(self.engine) as db, self.gate:
            failed = jobs.not_published(db, job_ids, err)
            db.commit()
        return failed

    def _prepare(self, db: Session, batch, out) -> list[tuple[int, dict[str, Any]]]:
        """The rows of the accepted submissions, by batch index; refusals go into ``out``."""
        callers: dict[tuple, Any] = {}
        refs: dict = {}
        ready = []
        for k, sub in enumerate(batch):
            try:
                key = (sub.credential, sub.team)
                if key not in callers:
                    callers[key] = self._caller(db, sub)
                c = callers[key]
                if isinstance(c, BaseException):
                    out[k] = c
                    continue
                row, ref = jobs.prepare(db, self.settings, c.team_id, c.user.id, sub.job_type,
                                        sub.version_id, sub.options, self.validated, refs)
                ready.append((k, {**row, **ref}))
            except Exception as err:
                out[k] = err
        return ready

    def _caller(self, db: Session, sub: Submission):
        try:
            return self.authorize(db.connection(), self.settings, sub.credential, sub.team)
        except Exception as err:
            return err

    def _insert(self, db: Session, ready, out) -> list[int | None]:
        """Insert and commit the rows at once; if that fails, one by one, so that one bad row
        fails alone. Sets each row's ``id``; None where it failed (its error in ``out``)."""
        cols = lambda row: {k: v for k, v in row.items()  # noqa: E731
                            if k not in ("scenario_id", "scenario_version")}
        try:
            ids: list[int | None] = list(jobs.insert(db, [cols(r) for _, r in ready]))
            db.commit()
        except SQLAlchemyError:
            db.rollback()
            log.warning("a batch of %d submissions failed; inserting one by one", len(ready))
            ids = []
            for k, row in ready:
                try:
                    ids += jobs.insert(db, [cols(row)])
                    db.commit()
                except SQLAlchemyError as err:
                    db.rollback()
                    out[k] = err
                    ids.append(None)
        for (_, row), job_id in zip(ready, ids, strict=True):
            row["id"] = job_id
        return ids
