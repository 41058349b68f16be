"""Monte Carlo fan-out in-process: chunks count once, the last enqueues the aggregation, the
merged table equals a local campaign of the same seed, cancel stops the remaining chunks."""

from __future__ import annotations

import contextlib
import threading
from datetime import timedelta

import numpy as np
import pytest
from sqlalchemy import update
from sqlmodel import Session, select

from contract.jobtypes import JOB_TYPES
from contract.tasks import MC_AGGREGATE, MC_CHUNK
from storage.migrate import upgrade
from storage.models import Artifact, Job, McCampaign, McChunk, Result
from storage.models.base import utcnow
from storage.models.montecarlo import pooled
from support.accounts import make_member
from support.jobs import make_job
from support.montecarlo import assert_same_table
from support.scenarios import montecarlo_small
from worker.campaign import chunk_ranges, claim_aggregate, count_done, start
from worker.campaign_run import _runner, aggregate, run_chunk
from worker.execute import execute_job
from worker.reaper import reap_once

OPTIONS = {"samples": 12, "seed": 7, "chunk_size": 5, "dof": 3}


@pytest.fixture(params=["sqlite", "postgres"])
def db_settings(request, fs_settings, tmp_path):
    """SQLite, or the same settings on PostgreSQL (these tests use no broker)."""
    if request.param == "sqlite":
        return fs_settings
    url = request.getfixturevalue("postgres_url")
    upgrade(url)
    return fs_settings.model_copy(update={"database_url": url})


def _job(engine, team_id, content, options) -> int:
    return make_job(engine, team_id, content, "montecarlo", options, name="mc")


def test_fan_out_counts_once_and_aggregates(db_settings, engine_of):
    engine = engine_of(db_settings)
    m = make_member(engine)
    content = montecarlo_small()
    job_id = _job(engine, m.team_id, content, OPTIONS)
    sent: list = []
    send = lambda name, args: sent.append((name, args))  # noqa: E731
    assert execute_job(engine, db_settings, job_id, send=send) == "fanned out"
    assert sent == [(MC_CHUNK, [job_id, 0, 5]), (MC_CHUNK, [job_id, 5, 10]),
                    (MC_CHUNK, [job_id, 10, 12])]
    chunks, sent[:] = list(sent), []
    before = _runner.cache_info()
    for _, (j, a, b) in chunks[:2]:
        assert run_chunk(engine, db_settings, j, a, b, send) == "counted"
    assert run_chunk(engine, db_settings, job_id, 0, 5, send) == "duplicate"  # re-delivered
    assert sent == []
    after = _runner.cache_info()  # the second chunk reused the first one's prepared runner
    assert (after.misses - before.misses, after.hits - before.hits) in ((1, 1), (0, 2))
    with Session(engine) as db:
        job, camp = db.get(Job, job_id), db.get(McCampaign, job_id)
        assert (camp.samples_done, camp.chunks_done) == (10, 2)
        assert job.state == "running" and abs(job.progress - 10 / 12) < 1e-12
        assert job.message.startswith("10 of 12 samples; injection.perigee_alt_m mean")
    assert aggregate(engine, db_settings, job_id) == "not ready"
    assert run_chunk(engine, db_settings, job_id, 10, 12, send) == "counted"
    assert sent == [(MC_AGGREGATE, [job_id])]
    assert aggregate(engine, db_settings, job_id) == "succeeded"
    assert aggregate(engine, db_settings, job_id) == "skipped"
    with Session(engine) as db:
        job = db.get(Job, job_id)
        assert job.state == "succeeded" and job.progress == 1.0
        result = db.exec(select(Result).where(Result.job_id == job_id)).one()
        names = {a.name for a in db.exec(select(Artifact).where(
            Artifact.result_id == result.id)).all()}
    assert set(JOB_TYPES["montecarlo"].artifacts) <= names  # the files the table says it writes
    assert result.summary["samples"] == 12
    out = db_settings.artifact_root / str(m.team_id) / str(job_id)
    assert {p.name for p in (out / "chunks").iterdir()} == {"0-5", "5-10", "10-12"}
    assert_same_table(out / "samples.parquet", content, OPTIONS)


def test_cancel_stops_the_remaining_chunks(db_settings, engine_of):
    engine = engine_of(db_settings)
    m = make_member(engine)
    job_id = _job(engine, m.team_id, montecarlo_small(), OPTIONS)
    sent: list = []
    send = lambda name, args: sent.append((name, args))  # noqa: E731
    execute_job(engine, db_settings, job_id, send=send)
    assert run_chunk(engine, db_settings, job_id, 0, 5, send) == "counted"
    with Session(engine) as db:
        db.get(Job, job_id).cancel_requested = True
        db.commit()
    assert run_chunk(engine, db_settings, job_id, 5, 10, send) == "cancelled"
    assert run_chunk(engine, db_settings, job_id, 10, 12, send) == "skipped"
    with Session(engine) as db:
        assert db.get(Job, job_id).state == "cancelled"
        assert db.get(McCampaign, job_id).chunks_done == 1
        assert not db.exec(select(McChunk).where(McChunk.job_id == job_id,
                                                 McChunk.a == 5)).one().done
        assert db.exec(select(Result).where(Result.job_id == job_id)).first() is None


def test_pooled_statistics_match_numpy():
    rng = np.random.default_rng(1)
    x = rng.normal(size=23)
    parts = [x[:5], x[5:6], x[6:]]
    stats = [{"y": {"n": p.size, "mean": float(p.mean()),
                    "m2": float(((p - p.mean()) ** 2).sum())}} for p in parts]
    stats.append({"y": {"n": 0, "mean": None, "m2": None}})
    got = pooled(stats)["y"]
    assert got["n"] == 23
    assert abs(got["mean"] - x.mean()) < 1e-12 and abs(got["std"] - x.std(ddof=1)) < 1e-12


def test_concurrent_chunks_see_the_count_complete_once(db_settings, engine_of):
    engine = engine_of(db_settings)
    m = make_member(engine)
    options = {**OPTIONS, "samples": 40, "chunk_size": 2}
    job_id = _job(engine, m.team_id, montecarlo_small(), options)
    sent: list = []
    start(engine, job_id, lambda name, args: sent.append(args))
    ranges = chunk_ranges(40, 2)
    counts: list = []

    def count(a, b):
        barrier.wait()
        counts.append(count_done(engine, job_id, a, b, {"y": {"n": 1, "mean": a, "m2": 0.0}}))

    threads = [threading.Thread(target=count, args=r) for r in ranges * 2]  # twice each
    barrier = threading.Barrier(len(threads))
    for t in threads:
        t.start()
    for t in threads:
        t.join(60)
    counted = [c for c in counts if c is not None]
    assert len(counts) == 40 and len(counted) == 20
    assert sum(c.last for c in counted) == 1
    with Session(engine) as db:
        camp = db.get(McCampaign, job_id)
        assert (camp.chunks_done, camp.samples_done) == (20, 40)


class _Heart:
    """Records what a task asks its heartbeat to beat."""

    def __init__(self):
        self.targets: list[dict] = []

    @contextlib.contextmanager
    def beating(self, target):
        self.targets.append(target)
        yield


def test_lost_aggregation_reruns_from_the_stored_parts(fs_settings, engine_of):
    """The aggregation claims and beats an attempt of its own: one lost with its worker is
    sent again by the reaper and re-runs from the chunks' stored parts; the parent keeps its
    one attempt."""
    s = fs_settings
    engine = engine_of(s)
    m = make_member(engine)
    content = montecarlo_small()
    job_id = _job(engine, m.team_id, content, OPTIONS)
    sent: list = []
    send = lambda name, args: sent.append((name, args))  # noqa: E731
    heart = _Heart()
    execute_job(engine, s, job_id, send=send, heart=heart)
    for _, (j, a, b) in list(sent):
        assert run_chunk(engine, s, j, a, b, send, heart=heart) == "counted"
    assert sent[-1] == (MC_AGGREGATE, [job_id])
    assert claim_aggregate(engine, job_id, s.heartbeat_timeout_s, s.max_attempts) == 1
    old = utcnow() - timedelta(seconds=s.heartbeat_timeout_s + 5)  # its worker died
    with Session(engine) as db:
        db.execute(update(McCampaign).where(McCampaign.job_id == job_id)
                   .values(aggregate_heartbeat_at=old))
        db.execute(update(Job).where(Job.id == job_id).values(heartbeat_at=old))
        db.commit()
    sent.clear()
    assert reap_once(engine, s, send, lambda: 0) == [job_id]
    assert sent == [(MC_AGGREGATE, [job_id])]
    assert aggregate(engine, s, job_id, heart=heart) == "succeeded"
    assert [t["kind"] for t in heart.targets] == ["job", "chunk", "chunk", "chunk", "aggregate"]
    assert heart.targets[-1]["attempt"] == 2
    with Session(engine) as db:
        assert db.get(Job, job_id).attempts == 1
    assert_same_table(s.artifact_root / str(m.team_id) / str(job_id) / "samples.parquet",
                      content, OPTIONS)
