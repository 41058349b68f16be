"""Access control: team scoping (404), roles (403), API keys (401), sessions, token login."""

from __future__ import annotations

from pathlib import Path

from fastapi.testclient import TestClient
from sqlmodel import Session

from app.main import create_app
from app.services.bootstrap import ensure_admin
from contract.settings import Settings
from storage.db import make_engine
from storage.migrate import upgrade
from storage.models import Job, Result
from support.scenarios import small


def _scenario(client, m):
    r = client.post("/api/v1/scenarios", json={"content": small()}, headers=m.headers)
    assert r.status_code == 201, r.text
    return r.json()


def _fake_result(engine, team_id, version_id):
    with Session(engine) as db:
        job = Job(team_id=team_id, type="simulate", scenario_version_id=version_id,
                  state="succeeded")
        db.add(job)
        db.flush()
        db.add(Result(job_id=job.id, summary={"ok": True}))
        db.commit()
        return job.id


def test_other_team_gets_404(client, member, db_engine):
    a, b = member(), member()
    s = _scenario(client, a)
    job_id = _fake_result(db_engine, a.team_id, s["version"]["id"])
    for path in (f"/scenarios/{s['id']}", f"/scenarios/{s['id']}/versions", f"/jobs/{job_id}",
                 f"/results/{job_id}", f"/results/{job_id}/artifacts",
                 f"/results/{job_id}/artifacts/trajectory.csv", f"/jobs/{job_id}/events"):
        assert client.get("/api/v1" + path, headers=b.headers).status_code == 404, path
        assert client.get("/api/v1" + path, headers=a.headers).status_code != 404 or \
            "artifacts/" in path, path
    r = client.post("/api/v1/jobs", json={"type": "simulate",
                                          "scenario_version": s["version"]["id"]},
                    headers=b.headers)
    assert r.status_code == 404
    assert client.put(f"/api/v1/scenarios/{s['id']}", json={"content": small()},
                      headers=b.headers).status_code == 404
    assert client.get("/api/v1/scenarios", headers=b.headers).json()["total"] == 0


def test_viewer_cannot_edit(client, member):
    ed = member("editor")
    viewer = member("viewer", ed.team_id)
    s = _scenario(client, ed)
    assert client.get(f"/api/v1/scenarios/{s['id']}", headers=viewer.headers).status_code == 200
    for method, path, body in (
        ("post", "/api/v1/scenarios", {"content": small()}),
        ("put", f"/api/v1/scenarios/{s['id']}", {"content": small()}),
        ("delete", f"/api/v1/scenarios/{s['id']}", None),
        ("post", "/api/v1/jobs", {"type": "simulate", "scenario_version": s["version"]["id"]}),
    ):
        r = client.request(method, path, json=body, headers=viewer.headers)
        assert r.status_code == 403, (method, path)
        assert r.headers["content-type"].startswith("application/problem+json")


def test_api_keys_and_revocation(client, member):
    m = member()
    r = client.post("/api/v1/auth/api-keys", json={"name": "ci"}, headers=m.headers)
    assert r.status_code == 201
    key = r.json()["key"]
    assert r.json()["prefix"] == key[:12]
    h = {"Authorization": f"Bearer {key}"}
    assert client.get("/api/v1/auth/me", headers=h).json()["username"] == m.username
    listed = client.get("/api/v1/auth/api-keys", headers=h).json()
    assert all("key" not in k for k in listed) and len(listed) == 2
    assert client.delete(f"/api/v1/auth/api-keys/{r.json()['id']}", headers=h).status_code == 204
    r = client.get("/api/v1/auth/me", headers=h)
    assert r.status_code == 401 and r.json()["status"] == 401
    assert client.get("/api/v1/auth/me").status_code == 401
    assert client.get("/api/v1/auth/me", headers={"Authorization": "Bearer nope"}).status_code \
        == 401


def test_password_login_logout(client, member):
    m = member()
    assert client.post("/api/v1/auth/login",
                       json={"username": m.username, "password": "wrong"}).status_code == 401
    r = client.post("/api/v1/auth/login", json={"username": m.username, "password": m.password})
    assert r.status_code == 200 and r.json()["teams"][0]["id"] == m.team_id
    assert client.get("/api/v1/auth/me").status_code == 200
    assert client.post("/api/v1/auth/logout").status_code == 204
    client.cookies.clear()
    assert client.get("/api/v1/auth/me").status_code == 401


def test_several_teams_choose_with_header(client, member, db_engine):
    a = member("admin")
    b = member("admin")
    r = client.post(f"/api/v1/teams/{b.team_id}/members",
                    json={"username": a.username, "role": "viewer"}, headers=b.headers)
    assert r.status_code == 201
    teams = client.get("/api/v1/teams", headers=a.headers).json()
    assert {t["id"] for t in teams} == {a.team_id, b.team_id}
    _scenario(client, b)
    assert client.get("/api/v1/scenarios", headers=a.headers).json()["total"] == 0
    hb = {**a.headers, "X-Team": str(b.team_id)}
    assert client.get("/api/v1/scenarios", headers=hb).json()["total"] == 1
    assert client.get(f"/api/v1/scenarios?team={b.team_id}", headers=a.headers).json()[
        "total"] == 1
    assert client.post("/api/v1/scenarios", json={"content": small()}, headers=hb).status_code \
        == 403
    assert client.get("/api/v1/scenarios", headers={**a.headers, "X-Team": "nope"}).status_code \
        == 404


def test_member_management(client, member):
    adm = member("admin", site_admin=True)
    r = client.post(f"/api/v1/teams/{adm.team_id}/members",
                    json={"username": "newcomer-" + adm.username, "role": "viewer",
                          "password": "long enough"}, headers=adm.headers)
    assert r.status_code == 201
    uid = r.json()["user_id"]
    r = client.patch(f"/api/v1/teams/{adm.team_id}/members/{uid}", json={"role": "editor"},
                     headers=adm.headers)
    assert r.json()["role"] == "editor"
    members = client.get(f"/api/v1/teams/{adm.team_id}/members", headers=adm.headers).json()
    assert {m["role"] for m in members} == {"admin", "editor"}
    assert client.patch(f"/api/v1/teams/{adm.team_id}/members/{adm.user_id}",
                        json={"role": "viewer"}, headers=adm.headers).status_code == 409
    assert client.delete(f"/api/v1/teams/{adm.team_id}/members/{uid}",
                         headers=adm.headers).status_code == 204
    ed = member("editor", adm.team_id)
    assert client.post(f"/api/v1/teams/{adm.team_id}/members", json={"username": "x"},
                       headers=ed.headers).status_code == 403


def test_token_login_bootstrap(tmp_path):
    """Embedded first start on a fresh database: admin, examples, one-time sign-in link."""
    url = f"sqlite:///{tmp_path / 'fresh.db'}"
    upgrade(url)
    settings = Settings(var_dir=tmp_path / "var", database_url=url)
    engine = make_engine(url)
    token = ensure_admin(engine, settings.secret)
    assert token and ensure_admin(engine, settings.secret) is None
    engine.dispose()
    with TestClient(create_app(settings)) as client:
        r = client.get(f"/api/v1/auth/token-login?token={token}", follow_redirects=False)
        assert r.status_code == 303
        assert client.get("/api/v1/auth/me").json()["username"] == "admin"
        n_examples = len(list((Path(__file__).resolve().parents[2] / "examples").glob("*.json")))
        assert client.get("/api/v1/scenarios").json()["total"] == n_examples
        client.cookies.clear()
        again = client.get(f"/api/v1/auth/token-login?token={token}", follow_redirects=False)
        assert again.status_code == 401


def test_report_opens_in_the_browser_sandboxed(client, member, db_engine, settings):
    """report.html is served as HTML, inline, with a CSP that sandboxes it and lets it load
    nothing (it was an application/octet-stream attachment); other artifacts stay downloads."""
    import hashlib

    from sqlmodel import select

    from storage.models import Artifact

    m = member()
    s = _scenario(client, m)
    job_id = _fake_result(db_engine, m.team_id, s["version"]["id"])
    body = b"<!doctype html><title>r</title><script>1</script>"
    rel = f"{m.team_id}/{job_id}/report.html"
    (settings.artifact_root / rel).parent.mkdir(parents=True, exist_ok=True)
    (settings.artifact_root / rel).write_bytes(body)
    (settings.artifact_root / rel).with_name("summary.json").write_bytes(b"{}")
    with Session(db_engine) as db:
        res = db.exec(select(Result).where(Result.job_id == job_id)).one()
        for name in ("report.html", "summary.json"):
            data = (settings.artifact_root / rel).with_name(name).read_bytes()
            db.add(Artifact(result_id=res.id, name=name, kind=name.split(".")[1],
                            path=str(Path(rel).with_name(name)), size=len(data),
                            sha256=hashlib.sha256(data).hexdigest()))
        db.commit()
    r = client.get(f"/api/v1/results/{job_id}/artifacts/report.html", headers=m.headers)
    assert r.status_code == 200 and r.content == body
    assert r.headers["content-type"].startswith("text/html")
    assert r.headers["content-disposition"].startswith("inline")
    csp = r.headers["content-security-policy"]
    assert "sandbox" in csp and "default-src 'none'" in csp and "connect-src" not in csp
    j = client.get(f"/api/v1/results/{job_id}/artifacts/summary.json", headers=m.headers)
    assert j.headers["content-disposition"].startswith("attachment")
    assert "content-security-policy" not in j.headers
