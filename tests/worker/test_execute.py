"""The task body in-process: idempotent re-runs, failures, the reaper's re-queue and give-up."""

from __future__ import annotations

from datetime import timedelta

from sqlmodel import Session, select

from contract.jobtypes import JOB_TYPES
from storage.models import Job, Result
from storage.models.base import utcnow
from support.accounts import make_member
from support.jobs import make_job
from support.scenarios import small
from worker.execute import execute_job
from worker.reaper import reap_once


def test_rerun_is_idempotent(fs_settings, engine_of):
    engine = engine_of(fs_settings)
    m = make_member(engine)
    job_id = make_job(engine, m.team_id, small())
    # succeeded, or succeeded_with_findings while the example has an audit error
    outcome = execute_job(engine, fs_settings, job_id)
    assert outcome in ("succeeded", "succeeded_with_findings")
    assert execute_job(engine, fs_settings, job_id) == "skipped"
    with Session(engine) as db:
        assert len(db.exec(select(Result).where(Result.job_id == job_id)).all()) == 1
        job = db.get(Job, job_id)
        assert job.state == outcome and job.attempts == 1 and job.progress == 1.0
    out = fs_settings.artifact_root / str(m.team_id) / str(job_id)
    assert {p.name for p in out.iterdir()} >= set(JOB_TYPES["simulate"].artifacts)


def test_engine_failure_fails_the_job(fs_settings, engine_of):
    engine = engine_of(fs_settings)
    m = make_member(engine)
    bad = small()
    bad["vehicle"]["elements"][0]["engines"][0]["thrust_vac_N"] = 1.0  # cannot lift off
    job_id = make_job(engine, m.team_id, bad)
    outcome = execute_job(engine, fs_settings, job_id)
    with Session(engine) as db:
        job = db.get(Job, job_id)
    # a vehicle that cannot lift off is never a plain success: the engine fails it, or the
    # flight audit finds it never reached orbit (engine.audit)
    assert outcome in ("failed", "succeeded_with_findings") and job.state == outcome


def test_reaper_requeues_then_fails(fs_settings, engine_of):
    engine = engine_of(fs_settings)
    m = make_member(engine)
    job_id = make_job(engine, m.team_id, small())
    old = utcnow() - timedelta(seconds=fs_settings.heartbeat_timeout_s + 5)
    queued = []
    send = lambda name, args: queued.append(args[0])  # noqa: E731
    with Session(engine) as db:
        job = db.get(Job, job_id)
        job.state, job.attempts, job.heartbeat_at = "running", 1, old
        db.add(job)
        db.commit()
    assert reap_once(engine, fs_settings, send) == [job_id] and queued == [job_id]
    with Session(engine) as db:
        job = db.get(Job, job_id)
        assert job.state == "queued"
        job.state, job.attempts, job.heartbeat_at = "running", fs_settings.max_attempts, old
        db.add(job)
        db.commit()
    assert reap_once(engine, fs_settings, send) == [job_id] and queued == [job_id]
    with Session(engine) as db:
        job = db.get(Job, job_id)
        assert job.state == "failed" and "no heartbeat" in job.error
