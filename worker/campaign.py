"""Monte Carlo fan-out. The parent job's task creates the counters and the chunk rows and
enqueues one chunk task per range of samples; each chunk runs its samples, writes its part
under ``<job>/chunks/<a>-<b>/`` and counts itself done in SQL (once: the chunk row's ``done``
flips in the same transaction as the counters' increment); the chunk that makes the count
complete enqueues the aggregation, which merges the parts, stores the result once and sets
the parent succeeded. No task waits on another.

The parent row stays the truth: its ``progress`` is samples done / total, its ``message``
carries the running mean and σ of a few outputs, its ``cancel_requested`` stops every chunk.
"""

from __future__ import annotations

import logging
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass
from datetime import timedelta
from typing import Any

from sqlalchemy import and_, or_, update
from sqlalchemy.engine import Engine
from sqlalchemy.exc import IntegrityError
from sqlmodel import Session, select

from contract.settings import Settings
from contract.tasks import MC_AGGREGATE, MC_CHUNK
from storage.artifacts import ArtifactStore
from storage.models import TERMINAL_STATES, Job, JobState, McCampaign, McChunk, ScenarioVersion
from storage.models.base import utcnow
from storage.models.montecarlo import pooled
from worker.monitor import LostOwnership

log = logging.getLogger(__name__)

Send = Callable[[str, list[Any]], None]
MESSAGE_OUTPUTS = ("injection.perigee_alt_m", "injection.apogee_alt_m", "max_q.value_Pa")
_LIVE = (JobState.queued.value, JobState.running.value)


@dataclass(frozen=True)
class Parent:
    team_id: int
    state: str
    cancel_requested: bool
    options: dict[str, Any]
    content: dict[str, Any]


def chunk_ranges(samples: int, size: int) -> list[tuple[int, int]]:
    return [(a, min(a + size, samples)) for a in range(0, samples, max(size, 1))]


def load_parent(engine: Engine, job_id: int) -> Parent | None:
    with Session(engine) as db:
        job = db.get(Job, job_id)
        if job is None:
            return None
        version = db.get(ScenarioVersion, job.scenario_version_id)
        return Parent(job.team_id, job.state, bool(job.cancel_requested), dict(job.options),
                      version.content)


def touch(engine: Engine, job_id: int, **values) -> bool:
    """Heartbeat (and progress) of a live parent, whichever task holds it."""
    with Session(engine) as db:
        rc = db.execute(update(Job).where(Job.id == job_id, Job.state.in_(_LIVE))
                        .values(heartbeat_at=utcnow(), **values)).rowcount
        db.commit()
    return rc > 0


def end(engine: Engine, job_id: int, state: JobState, message: str, *,
        error: str | None = None, progress: float | None = None) -> bool:
    """Set a live parent's terminal state (no-op when it already ended)."""
    values: dict[str, Any] = {"state": state.value, "finished_at": utcnow(),
                              "message": message[:500], "error": error}
    if progress is not None:
        values["progress"] = progress
    with Session(engine) as db:
        rc = db.execute(update(Job).where(Job.id == job_id, Job.state.in_(_LIVE))
                        .values(**values)).rowcount
        db.commit()
    return rc > 0


def start(engine: Engine, job_id: int, send: Send) -> str:
    """Fan out a claimed parent: rows once, then a chunk task for every chunk not yet done
    (a re-delivered or re-queued parent re-sends only those)."""
    parent = load_parent(engine, job_id)
    n, size = int(parent.options["samples"]), int(parent.options["chunk_size"])
    ranges = chunk_ranges(n, size)
    _create_rows(engine, job_id, n, ranges)
    with Session(engine) as db:
        todo = db.exec(select(McChunk.a, McChunk.b).where(
            McChunk.job_id == job_id, McChunk.done.is_(False)).order_by(McChunk.a)).all()
        done = db.get(McCampaign, job_id).samples_done
    touch(engine, job_id, message=f"{done} of {n} samples; {len(todo)} chunk(s) queued")
    for a, b in todo:
        send(MC_CHUNK, [job_id, int(a), int(b)])
    if not todo:
        send(MC_AGGREGATE, [job_id])
    return "fanned out"


def _create_rows(engine: Engine, job_id: int, n: int, ranges: list[tuple[int, int]]) -> None:
    try:
        with Session(engine) as db:
            db.add(McCampaign(job_id=job_id, samples_total=n, chunks_total=len(ranges)))
            db.flush()
            db.add_all([McChunk(job_id=job_id, a=a, b=b) for a, b in ranges])
            db.commit()
    except IntegrityError:
        log.info("campaign %s: rows already there", job_id)


class ParentWatch:
    """``should_cancel()`` for a chunk: at most once per interval it reads the parent's cancel
    flag and state and the chunk's owner; True once the parent is cancelled or ended, and
    ``LostOwnership`` once another attempt took the chunk (the heartbeat process beats)."""

    def __init__(self, engine: Engine, job_id: int, a: int, attempt: int, interval_s: float,
                 clock=time.monotonic):
        self.engine, self.job_id, self.a, self.attempt = engine, job_id, a, attempt
        self.interval_s, self.clock = interval_s, clock
        self._last = -float("inf")
        self.cancel_requested = False
        self.ended = False

    def should_cancel(self) -> bool:
        now = self.clock()
        if now - self._last >= self.interval_s:
            self._last = now
            with Session(self.engine) as db:
                state, flag = db.exec(select(Job.state, Job.cancel_requested)
                                      .where(Job.id == self.job_id)).one()
                owner = db.exec(select(McChunk.attempts).where(
                    McChunk.job_id == self.job_id, McChunk.a == self.a)).one()
            self.cancel_requested = bool(flag)
            self.ended = state in TERMINAL_STATES
            if owner != self.attempt:
                raise LostOwnership(f"chunk {self.a} taken by attempt {owner}")
        return self.cancel_requested or self.ended


def claim_chunk(engine: Engine, job_id: int, a: int, timeout_s: float,
                max_attempts: int) -> int | None:
    """Claim chunk ``a`` for a new attempt of its own: it is not done, no live attempt holds
    it (its heartbeat is older than ``timeout_s``) and it has attempts left. The attempt
    number, or None."""
    stale = utcnow() - timedelta(seconds=timeout_s)
    free = or_(McChunk.heartbeat_at.is_(None), McChunk.heartbeat_at < stale)
    return _claim(engine, update(McChunk).where(
        McChunk.job_id == job_id, McChunk.a == a, McChunk.done.is_(False),
        McChunk.attempts < max_attempts, free).values(
        attempts=McChunk.attempts + 1, heartbeat_at=utcnow()).returning(McChunk.attempts))


def claim_aggregate(engine: Engine, job_id: int, timeout_s: float,
                    max_attempts: int) -> int | None:
    """Claim the aggregation of a fully counted campaign, as ``claim_chunk`` claims a chunk."""
    stale = utcnow() - timedelta(seconds=timeout_s)
    free = or_(McCampaign.aggregate_heartbeat_at.is_(None),
               McCampaign.aggregate_heartbeat_at < stale)
    return _claim(engine, update(McCampaign).where(
        McCampaign.job_id == job_id, McCampaign.chunks_done == McCampaign.chunks_total,
        McCampaign.aggregate_attempts < max_attempts, free).values(
        aggregate_attempts=McCampaign.aggregate_attempts + 1,
        aggregate_heartbeat_at=utcnow()).returning(McCampaign.aggregate_attempts))


def _claim(engine: Engine, statement) -> int | None:
    with Session(engine) as db:
        row = db.execute(statement).first()
        db.commit()
    return None if row is None else int(row[0])


@dataclass(frozen=True)
class Count:
    chunks_done: int
    chunks_total: int
    samples_done: int
    samples_total: int

    @property
    def last(self) -> bool:
        return self.chunks_done == self.chunks_total


def count_done(engine: Engine, job_id: int, a: int, b: int,
               stats: dict[str, Any]) -> Count | None:
    """Count chunk [a, b) done, atomically and once; None if it was already counted. The
    counters' row is updated with RETURNING under its row lock, so exactly one chunk sees the
    count complete."""
    with Session(engine) as db:
        flipped = db.execute(update(McChunk).where(and_(
            McChunk.job_id == job_id, McChunk.a == a, McChunk.done.is_(False))).values(
            done=True, stats=stats, finished_at=utcnow())).rowcount
        if flipped == 0:
            db.rollback()
            return None
        row = db.execute(update(McCampaign).where(McCampaign.job_id == job_id).values(
            chunks_done=McCampaign.chunks_done + 1,
            samples_done=McCampaign.samples_done + (b - a)).returning(
            McCampaign.chunks_done, McCampaign.chunks_total, McCampaign.samples_done,
            McCampaign.samples_total)).one()
        count = Count(*row)
        all_stats = db.exec(select(McChunk.stats).where(McChunk.job_id == job_id,
                                                        McChunk.done.is_(True))).all()
        db.execute(update(Job).where(Job.id == job_id, Job.state.in_(_LIVE)).values(
            heartbeat_at=utcnow(), progress=count.samples_done / max(count.samples_total, 1),
            message=progress_message(count, pooled(list(all_stats)))))
        db.commit()
    return count


def progress_message(count: Count, partial: dict[str, dict[str, Any]]) -> str:
    """``8 of 12 samples; injection.perigee_alt_m mean 4.99e+05 σ 1.2e+03; ...``"""
    names = [n for n in MESSAGE_OUTPUTS if n in partial] or list(partial)[:3]
    parts = [f"{count.samples_done} of {count.samples_total} samples"]
    for name in names:
        s = partial[name]
        std = "n/a" if s["std"] is None else f"{s['std']:.4g}"
        parts.append(f"{name} mean {s['mean']:.6g} \u03c3 {std}")
    return "; ".join(parts)[:500]


def fail(engine: Engine, job_id: int, what: str, err: Exception) -> str:
    log.info("montecarlo job %s: %s failed: %s", job_id, what, err)
    end(engine, job_id, JobState.failed, "failed",
        error=f"{what}: {type(err).__name__}: {err}\n{traceback.format_exc(limit=5)}")
    return "failed"


def job_dir(settings: Settings, parent: Parent, job_id: int):
    return ArtifactStore(settings.artifact_root).job_dir(parent.team_id, job_id)
