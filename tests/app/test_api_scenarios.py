"""Scenarios over HTTP: create, read, list, versions, diff, validate, delete."""

from __future__ import annotations

from support.scenarios import small


def _create(client, m, content=None, name=None):
    r = client.post("/api/v1/scenarios", json={"name": name, "content": content or small()},
                    headers=m.headers)
    assert r.status_code == 201, r.text
    return r.json()


def test_create_read_update_versions_diff(client, member):
    m = member()
    s = _create(client, m, name="two-stage")
    assert s["version"]["number"] == 1 and len(s["version"]["content_hash"]) == 64
    got = client.get(f"/api/v1/scenarios/{s['id']}", headers=m.headers).json()
    assert got["content"] == s["content"]
    changed = small()
    changed["vehicle"]["elements"][1]["dry_mass_kg"] = 250
    r = client.put(f"/api/v1/scenarios/{s['id']}", json={"content": changed}, headers=m.headers)
    assert r.status_code == 200 and r.json()["version"]["number"] == 2
    vs = client.get(f"/api/v1/scenarios/{s['id']}/versions", headers=m.headers).json()
    assert [v["number"] for v in vs] == [1, 2]
    assert vs[0]["content_hash"] != vs[1]["content_hash"]
    d = client.get(f"/api/v1/scenarios/{s['id']}/diff?a=1&b=2", headers=m.headers).json()
    assert d["changes"] == [{"path": "vehicle.elements[1].dry_mass_kg", "op": "changed",
                             "a": 240, "b": 250}]
    v1 = client.get(f"/api/v1/scenarios/{s['id']}?version=1", headers=m.headers).json()
    assert v1["content"]["vehicle"]["elements"][1]["dry_mass_kg"] == 240


def test_same_content_keeps_version(client, member):
    m = member()
    s = _create(client, m)
    r = client.put(f"/api/v1/scenarios/{s['id']}", json={"content": small()}, headers=m.headers)
    assert r.json()["version"]["number"] == 1


def test_list_filter_and_paginate(client, member):
    m = member()
    for name in ("alpha one", "alpha two", "beta"):
        _create(client, m, name=name)
    page = client.get("/api/v1/scenarios?q=ALPHA&limit=1", headers=m.headers).json()
    assert page["total"] == 2 and len(page["items"]) == 1
    page2 = client.get("/api/v1/scenarios?q=alpha&limit=1&offset=1", headers=m.headers).json()
    assert page2["items"][0]["id"] != page["items"][0]["id"]
    assert client.get("/api/v1/scenarios", headers=m.headers).json()["total"] == 3


def test_delete_hides(client, member):
    m = member()
    s = _create(client, m)
    assert client.delete(f"/api/v1/scenarios/{s['id']}", headers=m.headers).status_code == 204
    assert client.get(f"/api/v1/scenarios/{s['id']}", headers=m.headers).status_code == 404


def test_validate_without_saving(client, member):
    m = member()
    bad = small()
    bad["vehicle"]["elements"][1]["engines"][0]["isp_vac_s"] = 0
    r = client.post("/api/v1/scenarios/validate", json=bad, headers=m.headers)
    assert r.status_code == 200
    body = r.json()
    assert body["valid"] is False
    assert {"path": "vehicle.elements[1].engines[0].isp_vac_s", "message": "must be >= 1"} in \
        body["errors"]
    ok = client.post("/api/v1/scenarios/validate", json=small(), headers=m.headers).json()
    assert ok["valid"] is True
    assert client.get("/api/v1/scenarios", headers=m.headers).json()["total"] == 0


def test_schema(client):
    schema = client.get("/api/v1/schema").json()
    assert "properties" in schema and "vehicle" in schema["properties"]


def test_scenario_read_is_the_stored_version_as_scenario_out(client, member, db_engine):
    """The read route splices a cached content JSON into the head: the body is exactly what
    ``ScenarioOut`` writes for the stored rows, on the first read, a cached read, after an
    update and for an older version."""
    from sqlmodel import Session

    from app.api.routes.scenarios import _out
    from app.services import scenarios as svc

    m = member()
    s = client.post("/api/v1/scenarios", json={"content": small()}, headers=m.headers).json()
    url = f"/api/v1/scenarios/{s['id']}"

    def expected(number=None) -> bytes:
        with Session(db_engine) as db:
            return _out(*svc.get_with_version(db, m.team_id, s["id"], number)).model_dump_json()

    first = client.get(url, headers=m.headers)
    assert first.headers["content-type"] == "application/json"
    assert first.content == expected().encode()
    assert client.get(url, headers=m.headers).content == first.content
    client.put(url, json={"content": small(output_step_s=2.0)}, headers=m.headers)
    latest = client.get(url, headers=m.headers)
    assert latest.content == expected().encode()
    assert latest.json()["content"]["simulation"]["output_step_s"] == 2.0
    assert client.get(url, params={"version": 1}, headers=m.headers).content == \
        expected(1).encode()


def test_post_a_bare_scenario_document(client, member):
    """A scenario file posted as it is becomes the content, named by its own name (a user
    posting `examples/*.json` got 422 "content: Field required")."""
    m = member()
    doc = small()
    r = client.post("/api/v1/scenarios", json=doc, headers=m.headers)
    assert r.status_code == 201, r.text
    assert r.json()["name"] == doc["name"] and r.json()["content"] == doc
    r = client.put(f"/api/v1/scenarios/{r.json()['id']}", json={**doc, "description": "b"},
                   headers=m.headers)
    assert r.status_code == 200 and r.json()["version"]["number"] == 2
    bad = client.post("/api/v1/scenarios", json={"nonsense": 1}, headers=m.headers)
    assert bad.status_code == 422


def test_names_are_unique_per_team(client, member):
    """A second live scenario of a team may not take a name (409 problem+json at the field
    ``name``), on create and on rename; deleting a scenario frees its name, and another team
    may use it."""
    m = member()
    first = _create(client, m, name="same")
    r = client.post("/api/v1/scenarios", json={"name": "same", "content": small()},
                    headers=m.headers)
    assert r.status_code == 409, r.text
    assert r.headers["content-type"].startswith("application/problem+json")
    assert "same" in r.json()["detail"]
    assert r.json()["errors"][0]["path"] == "name"
    other = _create(client, m, name="other")
    r = client.put(f"/api/v1/scenarios/{other['id']}", json={"name": "same", "content": small()},
                   headers=m.headers)
    assert r.status_code == 409 and r.json()["errors"][0]["path"] == "name"
    r = client.put(f"/api/v1/scenarios/{first['id']}", json={"name": "same", "content": small()},
                   headers=m.headers)
    assert r.status_code == 200, r.text  # keeping its own name is no clash
    _create(client, member(), name="same")  # another team
    assert client.delete(f"/api/v1/scenarios/{first['id']}", headers=m.headers).status_code == 204
    _create(client, m, name="same")
