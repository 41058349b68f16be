"""Job submission under concurrency: submissions that arrive together are written together
(one transaction, one commit, one broker producer per batch), each keeps its own answer, a
job's message is published once its row is committed, and a broker that does not take the
message fails the job with a 503."""

from __future__ import annotations

import asyncio
import subprocess
import sys

import httpx
from sqlalchemy.exc import OperationalError
from sqlmodel import Session, select

from app.main import create_app
from app.services import jobs, submissions
from storage.models import Job
from support.live import ROOT
from support.scenarios import small


class Spy:
    """Records the batches written and the job ids published, with whether each job's row was
    committed by then (a worker taking the message must find it), and publishes nothing."""

    def __init__(self, monkeypatch, app, db_engine):
        self.batches: list[int] = []
        self.published: list[int] = []
        self.committed: list[bool] = []
        real = submissions.Submissions.write

        def write(s, batch):
            self.batches.append(len(batch))
            return real(s, batch)

        def enqueue_many(job_ids: list[int]) -> None:
            self.published += job_ids
            with Session(db_engine) as db:
                self.committed += [db.get(Job, i) is not None for i in job_ids]

        monkeypatch.setattr(submissions.Submissions, "write", write)
        monkeypatch.setattr(app.state.dispatcher, "enqueue_many", enqueue_many)


async def _post_all(app, requests: list[tuple[dict, dict]]) -> list[httpx.Response]:
    transport = httpx.ASGITransport(app=app, raise_app_exceptions=False)
    async with httpx.AsyncClient(transport=transport, base_url="http://api") as http:
        return await asyncio.gather(*(http.post("/api/v1/jobs", json=body, headers=headers)
                                      for body, headers in requests))


def _scenario_version(app, m) -> int:
    transport = httpx.ASGITransport(app=app)

    async def post():
        async with httpx.AsyncClient(transport=transport, base_url="http://api") as http:
            r = await http.post("/api/v1/scenarios", json={"content": small()}, headers=m.headers)
            return r.json()["version"]["id"]

    return asyncio.run(post())


def _jobs_of(db_engine, team_id: int) -> list[Job]:
    with Session(db_engine) as db:
        return list(db.exec(select(Job).where(Job.team_id == team_id)).all())


def test_concurrent_submissions_share_batches_and_keep_their_own_answers(
        settings, member, db_engine, monkeypatch):
    app = create_app(settings)
    spy = Spy(monkeypatch, app, db_engine)
    editor = member()
    viewer = member("viewer", editor.team_id)
    outsider = member()
    version = _scenario_version(app, editor)
    ok = {"type": "simulate", "scenario_version": version}
    requests = [(ok, editor.headers)] * 8 + [
        ({"type": "simulate", "scenario_version": 10**9}, editor.headers),  # no such version
        (ok, viewer.headers),  # a viewer may not submit
        (ok, outsider.headers),  # another team's version
        (ok, {"Authorization": "Bearer not-a-key"}),
        ({"type": "simulate", "scenario_version": version, "options": {"dof": 5}},
         editor.headers),  # invalid options
        (ok, {**editor.headers, "X-Team": "no-such-team"}),  # not a team of theirs
    ] + [(ok, editor.headers)] * 8
    answers = asyncio.run(_post_all(app, requests))
    codes = [r.status_code for r in answers]
    assert codes == [201] * 8 + [404, 403, 404, 401, 422, 404] + [201] * 8, [
        r.text for r in answers]
    assert all(r.headers["content-type"] == "application/problem+json" for r in answers[8:14])
    assert answers[12].json()["errors"][0]["path"].startswith("options")
    ids = [r.json()["id"] for r in answers if r.status_code == 201]
    assert len(set(ids)) == 16
    assert all(r.json()["state"] == "queued" and r.json()["scenario_version_id"] == version
               and r.json()["scenario_version"] == 1 for r in answers if r.status_code == 201)
    assert sorted(j.id for j in _jobs_of(db_engine, editor.team_id)) == sorted(ids)
    assert sorted(spy.published) == sorted(ids)  # each accepted job published once
    assert all(spy.committed)  # after its row was committed
    assert _jobs_of(db_engine, outsider.team_id) == []
    assert max(spy.batches) > 1, spy.batches  # they did go together


def test_a_row_that_fails_to_insert_fails_alone(settings, member, db_engine, monkeypatch):
    """When the batch's insert fails, its rows are inserted one by one: the failing one gets a
    500 and the others are stored and published."""
    app = create_app(settings)
    spy = Spy(monkeypatch, app, db_engine)
    m = member()
    version = _scenario_version(app, m)
    real_insert = jobs.insert

    def insert(db, rows):
        if any(r["options"].get("dof") == 6 for r in rows):
            raise OperationalError("INSERT", {}, Exception("disk I/O error"))
        return real_insert(db, rows)

    monkeypatch.setattr(jobs, "insert", insert)
    good = {"type": "simulate", "scenario_version": version}
    bad = {**good, "options": {"dof": 6}}
    answers = asyncio.run(_post_all(app, [(good, m.headers)] * 3 + [(bad, m.headers)]
                                    + [(good, m.headers)] * 3))
    assert [r.status_code for r in answers] == [201] * 3 + [500] + [201] * 3
    ids = sorted(r.json()["id"] for r in answers if r.status_code == 201)
    assert sorted(j.id for j in _jobs_of(db_engine, m.team_id)) == ids
    assert sorted(spy.published) == ids


def test_a_lone_submission_is_a_batch_of_one(settings, member, db_engine, monkeypatch):
    app = create_app(settings)
    spy = Spy(monkeypatch, app, db_engine)
    m = member()
    version = _scenario_version(app, m)
    for _ in range(3):
        (r,) = asyncio.run(_post_all(app, [({"type": "simulate", "scenario_version": version},
                                           m.headers)]))
        assert r.status_code == 201, r.text
    assert spy.batches == [1, 1, 1]


def test_a_batch_that_breaks_fails_its_own_requests_and_the_next_batch_works(
        settings, member, db_engine, monkeypatch):
    """An unexpected error in a batch (not a refusal) answers that batch's requests with a 500
    and leaves the queue working: the next submission is written."""
    app = create_app(settings)
    spy = Spy(monkeypatch, app, db_engine)
    m = member()
    version = _scenario_version(app, m)
    body = {"type": "simulate", "scenario_version": version}
    real = submissions.Submissions.write
    broken = {"left": 1}

    def write(s, batch):
        if broken["left"]:
            broken["left"] -= 1
            raise RuntimeError("broken batch")
        return real(s, batch)

    monkeypatch.setattr(submissions.Submissions, "write", write)
    first = [r.status_code for r in asyncio.run(_post_all(app, [(body, m.headers)] * 3))]
    # the first batch broke (all three, or the first to arrive after its authentication)
    assert 500 in first and set(first) <= {201, 500}, first
    again = asyncio.run(_post_all(app, [(body, m.headers)] * 3))
    assert [r.status_code for r in again] == [201] * 3
    assert len(spy.published) == first.count(201) + 3
    assert len(_jobs_of(db_engine, m.team_id)) == first.count(201) + 3


def test_a_request_without_credential_is_refused_before_its_body_is_read(client):
    r = client.post("/api/v1/jobs", json={"type": 3})
    assert r.status_code == 401 and r.headers["content-type"] == "application/problem+json"
    r = client.post("/api/v1/jobs", json={"type": 3}, headers={"Authorization": "Basic x"})
    assert r.status_code == 401


def test_broker_down_answers_503_and_leaves_no_job_queued(settings, member, db_engine):
    """No broker listens: the submission answers 503 problem+json with Retry-After, and its
    job is failed, not left queued for ever (it answered 500 and stayed queued)."""
    app = create_app(settings.model_copy(update={"broker_url": "redis://127.0.0.1:1/0"}))
    m = member()
    version = _scenario_version(app, m)
    body = {"type": "simulate", "scenario_version": version}
    (r,) = asyncio.run(_post_all(app, [(body, m.headers)]))
    assert r.status_code == 503, r.text
    assert r.headers["content-type"] == "application/problem+json"
    assert int(r.headers["retry-after"]) > 0
    assert "not queued" in r.json()["detail"]
    (job,) = _jobs_of(db_engine, m.team_id)
    assert job.state == "failed" and "broker is unavailable" in job.error


def test_the_api_sends_by_name_without_the_worker_code(tmp_path):
    """The API builds its Celery app from ``contract`` and publishes by task name: serving
    and submitting import no module of ``worker`` (which imports the engine's runners)."""
    code = ("import sys; from pathlib import Path; from app.main import create_app; "
            "from contract.settings import Settings; "
            f"app = create_app(Settings(var_dir=Path({str(tmp_path)!r}))); "
            "app.state.dispatcher.enqueue_many([1, 2]); "
            "bad = sorted(m for m in sys.modules if m.split('.')[0] == 'worker'); "
            "print(bad); sys.exit(1 if bad else 0)")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=ROOT)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert len(list((tmp_path / "broker" / "queue").glob("*.msg"))) == 2
