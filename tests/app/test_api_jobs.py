"""Job submission: a stored version is validated once per process, then only its bound is read."""

from __future__ import annotations

from app.services import jobs
from support.scenarios import small


def test_submission_validates_a_version_once(client, member, monkeypatch):
    m = member()
    calls = []

    def counting(version, settings):
        calls.append(version.id)
        return jobs.sample_estimate(jobs.scenarios.check_content(version.content, 10**7))

    monkeypatch.setattr(jobs, "sample_bound", counting)
    s = client.post("/api/v1/scenarios", json={"content": small()}, headers=m.headers).json()
    body = {"type": "simulate", "scenario_version": s["version"]["id"]}
    first = client.post("/api/v1/jobs", json=body, headers=m.headers)
    second = client.post("/api/v1/jobs", json=body, headers=m.headers)
    assert first.status_code == second.status_code == 201, second.text
    assert calls == [s["version"]["id"]]
    assert second.json()["id"] > first.json()["id"] and second.json()["state"] == "queued"
    assert client.get(f"/api/v1/jobs/{first.json()['id']}", headers=m.headers).json() == \
        first.json()


def test_scenario_versions_read_by_number(client, member):
    m = member()
    s = client.post("/api/v1/scenarios", json={"content": small()}, headers=m.headers).json()
    changed = small(output_step_s=2.0)
    client.put(f"/api/v1/scenarios/{s['id']}", json={"content": changed}, headers=m.headers)
    url = f"/api/v1/scenarios/{s['id']}"
    assert client.get(url, headers=m.headers).json()["version"]["number"] == 2
    assert client.get(url, params={"version": 1}, headers=m.headers).json()["content"] == \
        s["content"]
    r = client.get(url, params={"version": 3}, headers=m.headers)
    assert r.status_code == 404 and "no version 3" in r.json()["detail"]
    assert client.get("/api/v1/scenarios/999999", headers=m.headers).status_code == 404


def test_jobs_name_their_scenario_and_version_number(client, member):
    """The job page links to the scenario version a job ran: its scenario id and number."""
    m = member()
    s = client.post("/api/v1/scenarios", json={"content": small()}, headers=m.headers).json()
    v2 = client.put(f"/api/v1/scenarios/{s['id']}", json={"content": small(output_step_s=2.0)},
                    headers=m.headers).json()
    job = client.post("/api/v1/jobs", json={"type": "simulate", "options": {"dof": 6},
                                            "scenario_version": v2["version"]["id"]},
                      headers=m.headers)
    assert job.status_code == 201, job.text
    body = job.json()
    assert (body["scenario_id"], body["scenario_version"]) == (s["id"], 2)
    assert body["options"] == {"dof": 6}
    read = client.get(f"/api/v1/jobs/{body['id']}", headers=m.headers).json()
    assert (read["scenario_id"], read["scenario_version"]) == (s["id"], 2)
    listed = client.get("/api/v1/jobs", headers=m.headers).json()["items"]
    assert [(j["scenario_id"], j["scenario_version"]) for j in listed] == [(s["id"], 2)]


def test_jobs_filter_by_succeeded_with_findings(client, member, db_engine):
    """The state succeeded_with_findings (the audit found an error) is a state filter like the
    others, and a plain succeeded filter leaves it out; GET /jobs/types still answers."""
    from sqlmodel import Session

    from app.models import Job

    m = member()
    s = client.post("/api/v1/scenarios", json={"content": small()}, headers=m.headers).json()
    with Session(db_engine) as db:
        for state in ("succeeded", "succeeded_with_findings"):
            db.add(Job(team_id=m.team_id, type="simulate", state=state,
                       scenario_version_id=s["version"]["id"]))
        db.commit()
    got = client.get("/api/v1/jobs", params={"state": "succeeded_with_findings"},
                     headers=m.headers)
    assert got.status_code == 200, got.text
    assert [j["state"] for j in got.json()["items"]] == ["succeeded_with_findings"]
    plain = client.get("/api/v1/jobs", params={"state": "succeeded"}, headers=m.headers).json()
    assert [j["state"] for j in plain["items"]] == ["succeeded"]
    assert client.get("/api/v1/jobs/types", headers=m.headers).status_code == 200
