"""The reaper and a fanned-out Monte Carlo parent: its chunks may wait behind other work.

A parent whose chunks wait in the broker's queue must not be re-queued (that would send the
chunks again) nor failed after N attempts; once the queue is empty its chunks were lost, and the
re-queue that re-sends them is the recovery.
"""

from __future__ import annotations

import logging
from datetime import timedelta

from sqlmodel import Session

from app.models import Job, McCampaign, Scenario, ScenarioVersion
from app.models.base import utcnow
from support.accounts import make_member
from support.scenarios import small
from worker.celery_app import MC_CHUNK, create_celery
from worker.reaper import queue_depth, reap_once


def _stale_campaign(engine, settings, done: int = 1, total: int = 4) -> int:
    m = make_member(engine)
    old = utcnow() - timedelta(seconds=settings.heartbeat_timeout_s + 5)
    with Session(engine) as db:
        scn = Scenario(team_id=m.team_id, name="mc", latest_version=1)
        db.add(scn)
        db.flush()
        ver = ScenarioVersion(scenario_id=scn.id, number=1, content=small(), content_hash="h")
        db.add(ver)
        db.flush()
        job = Job(team_id=m.team_id, type="montecarlo", scenario_version_id=ver.id,
                  state="running", attempts=settings.max_attempts, heartbeat_at=old,
                  options={"samples": 40, "chunk_size": 10})
        db.add(job)
        db.flush()
        db.add(McCampaign(job_id=job.id, samples_total=40, chunks_total=total,
                          samples_done=10 * done, chunks_done=done))
        db.commit()
        return job.id


def test_waiting_campaign_is_kept_then_recovered(fs_settings, engine_of):
    engine = engine_of(fs_settings)
    job_id = _stale_campaign(engine, fs_settings)
    sent = []
    assert reap_once(engine, fs_settings, sent.append, lambda: 3) == []
    with Session(engine) as db:
        job = db.get(Job, job_id)
        assert job.state == "running" and "waiting for a worker: 1 of 4" in job.message
        assert job.heartbeat_at > utcnow() - timedelta(seconds=2)
        job.heartbeat_at = utcnow() - timedelta(seconds=fs_settings.heartbeat_timeout_s + 5)
        db.add(job)
        db.commit()
    # the queue is empty: the chunks cannot be waiting; at the attempt limit the parent fails
    assert reap_once(engine, fs_settings, sent.append, lambda: 0) == [job_id]
    with Session(engine) as db:
        assert db.get(Job, job_id).state == "failed"


def test_unknown_depth_and_finished_chunks_reap_as_before(fs_settings, engine_of):
    engine = engine_of(fs_settings)
    unknown = _stale_campaign(engine, fs_settings)
    counted = _stale_campaign(engine, fs_settings, done=4)
    assert sorted(reap_once(engine, fs_settings, [].append, lambda: None)) == [unknown, counted]
    all_done = _stale_campaign(engine, fs_settings, done=4)
    assert reap_once(engine, fs_settings, [].append, lambda: 5) == [all_done]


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
