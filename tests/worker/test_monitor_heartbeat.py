"""The attempt's heartbeat thread: the job row stays fresh while the engine calls back seldom
(a compile, a long set-up), and a lost ownership stops the attempt at its next callback."""

from __future__ import annotations

import time

import pytest
from sqlmodel import Session

from app.models import Job
from support.accounts import make_member
from support.jobs import make_job
from support.scenarios import small
from worker import lifecycle
from worker.monitor import LostOwnership, Monitor


def _heartbeat(engine, job_id: int):
    with Session(engine) as db:
        return db.get(Job, job_id).heartbeat_at


def test_beating_keeps_the_row_fresh_without_callbacks(fs_settings, engine_of):
    engine = engine_of(fs_settings)
    job_id = make_job(engine, make_member(engine).team_id, small())
    attempt = lifecycle.claim(engine, job_id, 30.0, 3)
    mon = Monitor(engine, job_id, attempt, 0.05, 60.0)
    first = _heartbeat(engine, job_id)
    with mon.beating():
        time.sleep(0.5)  # the engine busy without a callback
        assert _heartbeat(engine, job_id) > first
    stopped = _heartbeat(engine, job_id)
    time.sleep(0.3)
    assert _heartbeat(engine, job_id) == stopped  # no beat once the body has ended


def test_a_lost_ownership_stops_the_attempt_at_its_next_callback(fs_settings, engine_of):
    engine = engine_of(fs_settings)
    job_id = make_job(engine, make_member(engine).team_id, small())
    attempt = lifecycle.claim(engine, job_id, 30.0, 3)
    mon = Monitor(engine, job_id, attempt, 0.05, 60.0)
    with mon.beating():
        with Session(engine) as db:  # the reaper gave the job to another attempt
            job = db.get(Job, job_id)
            job.attempts += 1
            db.add(job)
            db.commit()
        time.sleep(0.3)
        with pytest.raises(LostOwnership):
            mon.should_cancel()
