"""Team rules: a team always has an admin, whatever the route; teams and accounts are created
by site admins unless the settings open them."""

from __future__ import annotations

import secrets

from fastapi.testclient import TestClient
from sqlmodel import Session, select

from app.main import create_app
from storage.models import User


def _members(client, m) -> dict[str, str]:
    r = client.get(f"/api/v1/teams/{m.team_id}/members", headers=m.headers)
    assert r.status_code == 200, r.text
    return {x["username"]: x["role"] for x in r.json()}


def test_the_last_admin_stays_whatever_the_route(client, member):
    """Re-adding oneself through POST (role viewer by default) left a team with no admin while
    PATCH refused; now POST, PATCH and DELETE all answer 409 and the admin stays."""
    adm = member("admin")
    path = f"/api/v1/teams/{adm.team_id}/members"
    for r in (client.post(path, json={"username": adm.username}, headers=adm.headers),
              client.post(path, json={"username": adm.username, "role": "editor"},
                          headers=adm.headers),
              client.patch(f"{path}/{adm.user_id}", json={"role": "viewer"}, headers=adm.headers),
              client.delete(f"{path}/{adm.user_id}", headers=adm.headers)):
        assert r.status_code == 409, r.text
        assert r.headers["content-type"].startswith("application/problem+json")
        assert "at least one admin" in r.json()["detail"]
    assert _members(client, adm) == {adm.username: "admin"}
    deputy = member("admin", adm.team_id)
    r = client.post(path, json={"username": adm.username}, headers=adm.headers)
    assert r.status_code == 201 and r.json()["role"] == "viewer"
    assert _members(client, deputy) == {adm.username: "viewer", deputy.username: "admin"}
    assert client.delete(f"{path}/{deputy.user_id}", headers=deputy.headers).status_code == 409


def test_team_creation_is_for_site_admins(client, member, settings):
    plain, site = member("admin"), member("admin", site_admin=True)
    name = f"t-{secrets.token_hex(4)}"
    r = client.post("/api/v1/teams", json={"name": name}, headers=plain.headers)
    assert r.status_code == 403 and "site admins" in r.json()["detail"]
    r = client.post("/api/v1/teams", json={"name": name}, headers=site.headers)
    assert r.status_code == 201 and r.json()["role"] == "admin"
    assert client.post("/api/v1/teams", json={"name": name},
                       headers=site.headers).status_code == 409
    with TestClient(create_app(settings.model_copy(update={"open_team_creation": True}))) as c:
        r = c.post("/api/v1/teams", json={"name": name + "-open"}, headers=plain.headers)
        assert r.status_code == 201, r.text


def test_account_creation_is_for_site_admins(client, member, settings, db_engine):
    plain, site = member("admin"), member("admin", site_admin=True)
    name = f"new-{secrets.token_hex(4)}"
    body = {"username": name, "role": "editor", "password": "long enough"}
    r = client.post(f"/api/v1/teams/{plain.team_id}/members", json=body, headers=plain.headers)
    assert r.status_code == 403 and "site admins" in r.json()["detail"]
    with Session(db_engine) as db:
        assert db.exec(select(User).where(User.username == name)).first() is None
    r = client.post(f"/api/v1/teams/{site.team_id}/members", json=body, headers=site.headers)
    assert r.status_code == 201 and r.json()["role"] == "editor"
    opened = settings.model_copy(update={"open_account_creation": True})
    with TestClient(create_app(opened)) as c:
        body["username"] = name + "-open"
        r = c.post(f"/api/v1/teams/{plain.team_id}/members", json=body, headers=plain.headers)
        assert r.status_code == 201, r.text


def test_two_admins_demoting_each_other_at_once_leave_one(settings, member):
    """Two admins demote each other at the same moment (a barrier releases them together):
    one change wins, the other is refused, and the team keeps an admin. The team's row is locked
    for the change (on PostgreSQL; SQLite takes one writer at a time)."""
    import threading
    from concurrent.futures import ThreadPoolExecutor

    import httpx

    from support.live import live_api

    a = member("admin")
    b = member("admin", a.team_id)
    barrier = threading.Barrier(2)
    with live_api(settings) as base:
        def demote(pair) -> int:
            me, other = pair
            with httpx.Client(base_url=base, headers=me.headers) as c:
                barrier.wait(10)
                return c.patch(f"/api/v1/teams/{a.team_id}/members/{other.user_id}",
                               json={"role": "viewer"}).status_code

        for _ in range(5):
            with ThreadPoolExecutor(2) as pool:
                codes = sorted(pool.map(demote, [(a, b), (b, a)]))
            # the loser is refused: 409 by the team rule, or 403 when the winner's change
            # was committed before the loser's request was authenticated
            assert codes in ([200, 403], [200, 409]), codes
            with httpx.Client(base_url=base, headers=a.headers) as c:
                rows = c.get(f"/api/v1/teams/{a.team_id}/members").json()
                roles = sorted(m["role"] for m in rows)
                assert roles == ["admin", "viewer"], roles
                winner = next(m for m in rows if m["role"] == "admin")
                loser = b if winner["user_id"] == a.user_id else a
                boss = a if loser is b else b
                assert c.patch(f"/api/v1/teams/{a.team_id}/members/{loser.user_id}",
                               json={"role": "admin"},
                               headers=boss.headers).status_code == 200
