"""Job submission through the one route: concurrent submissions each keep their own answer,
a job's message is published once its row is committed, and a broker that does not take the
message fails the job with a 503."""

from __future__ import annotations

import asyncio

import httpx
from sqlmodel import Session, select

from app.main import create_app
from app.models import Job
from support.scenarios import small


class Spy:
    """Records the job ids published, with whether each job's row was committed by then (a
    worker taking the message must find it), and publishes nothing."""

    def __init__(self, monkeypatch, app, db_engine):
        self.published: list[int] = []
        self.committed: list[bool] = []

        def enqueue(job_id: int) -> None:
            self.published.append(job_id)
            with Session(db_engine) as db:
                self.committed.append(db.get(Job, job_id) is not None)

        monkeypatch.setattr(app.state.dispatcher, "enqueue", enqueue)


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


def test_concurrent_submissions_keep_their_own_answers(settings, member, db_engine,
                                                       monkeypatch):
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
