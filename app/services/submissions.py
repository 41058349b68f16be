"""Job submission with group commit: the submissions that arrive together are written together.

The route (``app.api.routes.jobs.submit``) authenticates and parses each request; here, while
one batch is in the threadpool (check, insert, commit, publish), the submissions that arrive
queue up and go as the next batch. A lone client is a batch of one. Twenty concurrent clients
share one threadpool hop, one transaction, one commit and one broker producer per batch instead
of one each. Kept because measured needed (``benchmarks/api.py``, 20 clients, the route with
and without it in one run): it cuts the server CPU per submission by 1.9x with 1 API process
and 2.1x with 2, and the p50 latency by 2.2x and 2.0x; without it a submission costs about
4 ms of CPU, which on two cores cannot keep a 25 ms p50 for 20 clients. The writers of
several API processes wait on SQLite's own busy timeout (WAL mode): a file lock that queued
them measured no better (p50 2.4x longer, same run), so there is none.

Each submission keeps its own answer: one refused (404, 422) or failing does not affect the
others of its batch. The rows are committed before their messages are published, so a worker
that takes a message finds its row. When the broker does not take the messages, the batch's
jobs are failed (not left queued: a retry submits once) and each answers 503 with
``Retry-After``; a message lost after a publish is sent again by the reaper
(``worker.outbox``).
"""

from __future__ import annotations

import asyncio
import logging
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
    """One authorized request: who submits for which team, and the job."""

    team_id: int
    user_id: int
    job_type: str
    version_id: int
    options: dict[str, Any]


class Submissions:
    """The submission queue of one API process (``app.state.submissions``)."""

    def __init__(self, engine: Engine, settings: Settings, validated: ValidatedVersions,
                 dispatcher: Dispatcher):
        self.engine, self.settings = engine, settings
        self.validated, self.dispatcher = validated, dispatcher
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
            db.rollback()  # end the reads: a SQLite writer starts its transaction with the insert
            self._insert(db, ready, out)
        done = [(k, row) for k, row in ready if row["id"] is not None]
        try:
            self.dispatcher.enqueue_many([row["id"] for _, row in done])
        except Exception as err:
            log.warning("publishing %d jobs failed: %s", len(done), err)
            with Session(self.engine) as db:
                failed = set(jobs.not_published(db, [row["id"] for _, row in done], err))
                db.commit()
            for k, row in done:
                out[k] = broker_unavailable() if row["id"] in failed else row
        else:
            for k, row in done:
                out[k] = row
        return out

    def _prepare(self, db: Session, batch, out) -> list[tuple[int, dict[str, Any]]]:
        """The rows of the accepted submissions, by batch index; refusals go into ``out``."""
        refs: dict = {}
        ready = []
        for k, sub in enumerate(batch):
            try:
                row, ref = jobs.prepare(db, self.settings, sub.team_id, sub.user_id,
                                        sub.job_type, sub.version_id, sub.options,
                                        self.validated, refs)
                ready.append((k, {**row, **ref}))
            except Exception as err:
                out[k] = err
        return ready

    def _insert(self, db: Session, ready, out) -> None:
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
