"""Fault injection: kill -9 of a worker three times, spaced, during a Monte Carlo campaign on
Redis and PostgreSQL. Two workers share the campaign; each kill takes the whole of a worker
that runs a chunk, and a new worker takes its place. The chunk it ran is sent again on its own
attempts (``worker.campaign_reaper``), the parent job keeps its one attempt, and the campaign's
table equals an undisturbed local run of the same seed, bit for bit."""

from __future__ import annotations

from sqlmodel import Session, select

from app.models import Job, McChunk
from app.services.dispatch import Dispatcher
from support.accounts import make_member
from support.jobs import make_job
from support.live import kill_worker, start_worker, wait_for
from support.montecarlo import assert_same_table
from support.scenarios import montecarlo_small

OPTIONS = {"samples": 16, "seed": 11, "chunk_size": 2, "dof": 3}
KILLS = 3


def _chunks(engine, job_id):
    with Session(engine) as db:
        return db.exec(select(McChunk).where(McChunk.job_id == job_id)
                       .order_by(McChunk.a)).all()


def test_three_worker_kills_during_a_redis_campaign(redis_settings, engine_of, tmp_path):
    s = redis_settings
    engine = engine_of(s)
    m = make_member(engine)
    content = montecarlo_small()
    job_id = make_job(engine, m.team_id, content, "montecarlo", OPTIONS, name="mc")
    logs = [tmp_path / f"worker{i}.log" for i in range(KILLS + 2)]
    workers = {logs[i]: start_worker(s, logs[i]) for i in range(2)}
    try:
        Dispatcher(s).enqueue_many([job_id])
        for kill in range(KILLS):
            def victim(done_at_least=2 * kill):  # spaced: more chunks done before each
                chunks = _chunks(engine, job_id)
                if sum(c.done for c in chunks) < done_at_least or not any(
                        c.heartbeat_at is not None and not c.done for c in chunks):
                    return None
                return next((log for log in workers if _running(log)), None)

            log = wait_for(victim, 120, f"a worker running a chunk before kill {kill + 1}")
            kill_worker(workers.pop(log))  # kill -9 of the whole worker, mid-chunk
            workers[logs[kill + 2]] = start_worker(s, logs[kill + 2])

        def ended():
            with Session(engine) as db:
                job = db.get(Job, job_id)
            return job.state not in ("queued", "running") and job

        job = wait_for(ended, 180, "the campaign to end")
    finally:
        for w in workers.values():
            kill_worker(w)
    text = "".join(p.read_text()[-3000:] for p in logs if p.exists())
    assert job.state == "succeeded", (job.error, text)
    assert job.attempts == 1  # no chunk re-queue cost the parent an attempt
    chunks = _chunks(engine, job_id)
    assert all(c.done for c in chunks) and len(chunks) == 8
    assert sum(c.attempts for c in chunks) >= len(chunks) + 1, [c.attempts for c in chunks]
    assert "sent again" in text
    out = s.artifact_root / str(m.team_id) / str(job_id)
    assert_same_table(out / "samples.parquet", content, OPTIONS)


def _running(log) -> bool:
    """Whether the worker writing ``log`` is running a chunk: it logged more chunks received
    than chunks finished."""
    lines = log.read_text().splitlines()
    received = sum("montecarlo_chunk[" in x and x.endswith("received") for x in lines)
    finished = sum("montecarlo_chunk[" in x and "succeeded in" in x for x in lines)
    return received > finished
