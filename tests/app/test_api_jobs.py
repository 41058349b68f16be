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

    from storage.models import Job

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


def test_job_types_serve_their_options_schemas(client, member):
    """GET /jobs/types gives each type's description and the JSON Schema of its options, the
    run dialog's fields: Monte Carlo samples, seed (their defaults from the scenario's
    dispersions), chunk size and DoF; simulate DoF; optimize method; linearize times, step and
    verification; loads cases."""
    m = member()
    types = client.get("/api/v1/jobs/types", headers=m.headers).json()
    props = {name: t["options"]["properties"] for name, t in types.items()}
    assert all(t["description"] for t in types.values())
    assert {"samples", "seed", "chunk_size", "dof"} <= props["montecarlo"].keys()
    assert props["montecarlo"]["samples"]["scenario_default"] == "dispersions.samples"
    assert props["montecarlo"]["seed"]["scenario_default"] == "dispersions.seed"
    assert props["simulate"]["dof"]["enum"] == [3, 6]
    assert props["optimize"]["method"]["scenario_default"] == "optimization.method"
    assert {"times_s", "step_s", "verify"} <= props["linearize"].keys()
    assert "cases" in props["loads"]
    assert all(p.get("title") for opts in props.values() for p in opts.values())
    # the table's other columns: fan-out, the Run menu's entries (simulate: 3-DoF and 6-DoF)
    assert [n for n, t in types.items() if t["fan_out"]] == ["montecarlo"]
    assert [(e["key"], e["preset"]) for e in types["simulate"]["menu"]] == [
        ("simulate", {}), ("simulate-6dof", {"dof": 6})]
    assert all(t["figures"] and t["artifacts"] for t in types.values())


def test_loads_cases_are_checked_at_submit(client, member):
    """A loads case the scenario lacks is a 422 at options.cases, naming the cases it has; a
    case it has is queued."""
    import json

    from support.scenarios import EXAMPLES

    m = member()
    content = json.loads((EXAMPLES / "small_launcher_2stage.json").read_text())
    s = client.post("/api/v1/scenarios", json={"content": content}, headers=m.headers).json()
    body = {"type": "loads", "scenario_version": s["version"]["id"]}
    bad = client.post("/api/v1/jobs", json={**body, "options": {"cases": ["nope"]}},
                      headers=m.headers)
    assert bad.status_code == 422, bad.text
    assert bad.json()["errors"][0]["path"] == "options.cases"
    assert "nope" in bad.json()["errors"][0]["message"]
    names = [g.get("name") for g in content["loads"].get("gusts", [])] or ["NASA discrete gust"]
    ok = client.post("/api/v1/jobs", json={**body, "options": {"cases": names[:1]}},
                     headers=m.headers)
    assert ok.status_code == 201, ok.text
    assert ok.json()["options"]["cases"] == names[:1]


def test_loads_runner_keeps_the_chosen_cases():
    """The loads job flies only the chosen gust cases (all of them without a choice)."""
    import pytest

    from contract.options import with_cases
    from engine.spec import scenario_from_dict

    scn = scenario_from_dict(small())
    every = [g.name for g in scn.loads.gusts]
    assert [g.name for g in with_cases(scn, None).loads.gusts] == every
    assert [g.name for g in with_cases(scn, every[1:2]).loads.gusts] == every[1:2]
    with pytest.raises(ValueError, match="options.cases: no gust case 'x'"):
        with_cases(scn, ["x"])
