"""The outbox: a queued job whose message may not exist is published again by the reaper, and
publishing again is idempotent with the claim."""

from __future__ import annotations

from datetime import timedelta

from sqlalchemy import update
from sqlmodel import Session

from contract.celery_config import celery_config, visibility_timeout_s
from contract.tasks import RUN_JOB
from storage.models import Job
from storage.models.base import utcnow
from support.accounts import make_member
from support.jobs import make_job
from support.scenarios import small
from worker.execute import execute_job
from worker.reaper import reap_once


def _set(engine, job_id, **values):
    with Session(engine) as db:
        db.execute(update(Job).where(Job.id == job_id).values(**values))
        db.commit()


def test_queued_jobs_without_a_message_are_published_again(fs_settings, engine_of):
    s = fs_settings
    engine = engine_of(s)
    team = make_member(engine).team_id
    old = utcnow() - timedelta(seconds=s.heartbeat_timeout_s + 5)
    never = make_job(engine, team, small())  # committed, never published (the API stopped)
    _set(engine, never, created_at=old)
    fresh = make_job(engine, team, small())  # the API is publishing it now
    taken = make_job(engine, team, small())  # published long ago, not claimed
    _set(engine, taken, published_at=old)
    sent: list = []
    send = lambda name, args: sent.append((name, args))  # noqa: E731
    # messages wait in the queue: the one published long ago may be among them
    assert reap_once(engine, s, send, lambda: 4) == [never]
    assert sent == [(RUN_JOB, [never])]
    sent.clear()
    # the queue is empty: its message cannot be waiting any more
    assert reap_once(engine, s, send, lambda: 0) == [taken]
    assert sent == [(RUN_JOB, [taken])]
    sent.clear()
    assert reap_once(engine, s, send, lambda: 0) == []  # each published just now
    with Session(engine) as db:
        assert db.get(Job, fresh).published_at is None and db.get(Job, never).published_at
    # two messages of one job: one attempt runs it, the other is skipped
    assert execute_job(engine, s, taken) in ("succeeded", "succeeded_with_findings")
    assert execute_job(engine, s, taken) == "skipped"
    with Session(engine) as db:
        assert db.get(Job, taken).attempts == 1


def test_redis_visibility_timeout_outlasts_any_task(tmp_path):
    """Redis hands a taken message out again only after its visibility timeout: it must
    outlast a task reserved behind one running task and then run, each up to the hard time
    limit, or a running task would get a second worker."""
    from contract.settings import Settings

    s = Settings(var_dir=tmp_path, broker_url="redis://127.0.0.1:6379/0", job_time_limit_s=900)
    conf = celery_config(s)
    assert conf["broker_transport_options"]["visibility_timeout"] == visibility_timeout_s(
        s) >= 2 * conf["task_time_limit"] > 2 * s.job_time_limit_s
