"""The reaper and a fanned-out Monte Carlo campaign: each chunk and the aggregation claim and
beat their own attempts, so a lost one is sent again on its own count and never costs the
parent job an attempt; a chunk never claimed may be waiting behind other work and is sent
again only once the queue is empty."""

from __future__ import annotations

import logging
from datetime import timedelta

from sqlalchemy import update
from sqlmodel import Session, select

from contract.celery_config import create_celery
from contract.tasks import MC_AGGREGATE, MC_CHUNK
from storage.models import Job, McCampaign, McChunk
from storage.models.base import utcnow
from support.accounts import make_member
from support.jobs import make_job
from support.scenarios import small
from worker.campaign import chunk_ranges, claim_chunk, start
from worker.reaper import queue_depth, reap_once


def _campaign(engine, settings, samples: int = 40, size: int = 10) -> int:
    """A fanned-out campaign whose parent is at its last attempt and went quiet."""
    m = make_member(engine)
    job_id = make_job(engine, m.team_id, small(), "montecarlo",
                      {"samples": samples, "chunk_size": size}, name="mc")
    with Session(engine) as db:
        db.execute(update(Job).where(Job.id == job_id).values(
            state="running", attempts=settings.max_attempts, heartbeat_at=utcnow()))
        db.commit()
    start(engine, job_id, lambda name, args: None)
    _age(engine, settings, job_id)
    return job_id


def _age(engine, settings, job_id: int, *chunks: int) -> None:
    """Make the parent's heartbeat (and those of ``chunks``) older than the timeout."""
    old = utcnow() - timedelta(seconds=settings.heartbeat_timeout_s + 5)
    with Session(engine) as db:
        db.execute(update(Job).where(Job.id == job_id).values(heartbeat_at=old))
        for a in chunks:
            db.execute(update(McChunk).where(McChunk.job_id == job_id, McChunk.a == a)
                       .values(heartbeat_at=old))
        db.commit()


def _recorder():
    sent: list = []
    return sent, lambda name, args: sent.append((name, args))


def test_waiting_chunks_are_kept_then_sent_again(fs_settings, engine_of):
    engine = engine_of(fs_settings)
    job_id = _campaign(engine, fs_settings)
    sent, send = _recorder()
    assert reap_once(engine, fs_settings, send, lambda: 3) == [] and sent == []
    with Session(engine) as db:
        job = db.get(Job, job_id)
        assert job.state == "running" and "waiting for a worker: 0 of 4" in job.message
        assert job.heartbeat_at > utcnow() - timedelta(seconds=2)
    _age(engine, fs_settings, job_id)
    # the queue is empty: the chunks cannot be waiting. They are sent again, and the parent,
    # at its last attempt, is neither failed nor re-queued
    assert reap_once(engine, fs_settings, send, lambda: 0) == [job_id]
    assert sent == [(MC_CHUNK, [job_id, a, b]) for a, b in chunk_ranges(40, 10)]
    with Session(engine) as db:
        job = db.get(Job, job_id)
        assert (job.state, job.attempts) == ("running", fs_settings.max_attempts)


def test_lost_chunk_is_sent_again_at_once_on_its_own_attempts(fs_settings, engine_of):
    """A claimed chunk whose heartbeat stopped was lost with its worker: it is sent again in
    the same pass, although the queue holds messages (recovery used to wait for an empty
    queue), and only the chunk's own attempts run out."""
    s = fs_settings
    engine = engine_of(s)
    job_id = _campaign(engine, s)
    sent, send = _recorder()
    for attempt in range(1, s.max_attempts + 1):
        assert claim_chunk(engine, job_id, 10, s.heartbeat_timeout_s, s.max_attempts) == attempt
        assert claim_chunk(engine, job_id, 10, s.heartbeat_timeout_s, s.max_attempts) is None
        _age(engine, s, job_id, 10)
        sent.clear()
        assert reap_once(engine, s, send, lambda: 7) == [job_id]
        with Session(engine) as db:
            job = db.get(Job, job_id)
        if attempt < s.max_attempts:
            assert sent == [(MC_CHUNK, [job_id, 10, 20])]
            assert (job.state, job.attempts) == ("running", s.max_attempts)
            # sent again, it waits for a claim: not sent once more while messages wait
            _age(engine, s, job_id)
            assert reap_once(engine, s, send, lambda: 7) == [] and len(sent) == 1
    assert sent == [] and job.state == "failed"
    assert f"chunk 10-20 had no heartbeat for 5 s after {s.max_attempts}" in job.error


def test_lost_aggregation_is_sent_again(fs_settings, engine_of):
    engine = engine_of(fs_settings)
    job_id = _campaign(engine, fs_settings, samples=10, size=10)
    with Session(engine) as db:
        db.execute(update(McChunk).where(McChunk.job_id == job_id).values(done=True))
        old = utcnow() - timedelta(seconds=fs_settings.heartbeat_timeout_s + 5)
        db.execute(update(McCampaign).where(McCampaign.job_id == job_id).values(
            chunks_done=1, samples_done=10, aggregate_attempts=1, aggregate_heartbeat_at=old))
        db.commit()
    sent, send = _recorder()
    assert reap_once(engine, fs_settings, send, lambda: 2) == [job_id]
    assert sent == [(MC_AGGREGATE, [job_id])]
    with Session(engine) as db:
        assert db.get(Job, job_id).state == "running"
        assert db.exec(select(McChunk.attempts).where(McChunk.job_id == job_id)).one() == 0


def test_queue_depth_counts_waiting_messages(broker_settings, caplog):
    """An empty queue has depth 0 and logs nothing (on Redis it logged 'cannot read the depth
    of queue' with a traceback at every pass)."""
    app = create_celery(broker_settings)
    with caplog.at_level(logging.WARNING, logger="worker.reaper"):
        assert queue_depth(app, broker_settings.queue) == 0
    assert caplog.records == []
    for a in range(3):
        app.send_task(MC_CHUNK, args=[0, a, a + 1], queue=broker_settings.queue)
    try:
        assert queue_depth(app, broker_settings.queue) == 3
    finally:
        with app.connection_for_write() as conn:
            conn.default_channel.queue_purge(broker_settings.queue)
