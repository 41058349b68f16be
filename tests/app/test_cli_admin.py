"""``ascent admin create-user``: the first admin of a deployment whose database has no user
(``ascent api`` creates none), on SQLite and PostgreSQL."""

from __future__ import annotations

import secrets

import pytest
from fastapi.testclient import TestClient

from app.cli import main
from app.main import create_app
from contract.settings import get_settings


@pytest.fixture
def env_db(monkeypatch, database_url, tmp_path):
    """The CLI's settings read from the environment: the test database."""
    monkeypatch.setenv("DATABASE_URL", database_url)
    monkeypatch.setenv("VAR_DIR", str(tmp_path / "var"))
    get_settings.cache_clear()
    yield
    get_settings.cache_clear()


def _name(prefix: str) -> str:
    return f"{prefix}-{secrets.token_hex(4)}"


def test_link_signs_in_a_site_admin(env_db, settings, capsys):
    """--link prints a one-time sign-in link; through it the new admin signs in, sees the
    new team and may create accounts in it (a site admin)."""
    name, team = _name("first"), _name("ops")
    assert main(["admin", "create-user", name, "--team", team, "--role", "admin",
                 "--site-admin", "--link", "--url", "https://ascent.example/"]) == 0
    out = capsys.readouterr().out
    link = next(w for w in out.split() if "token-login" in w)
    assert link.startswith("https://ascent.example/api/v1/auth/token-login?token=")
    with TestClient(create_app(settings)) as client:
        path = link.split("ascent.example", 1)[1]
        assert client.get(path, follow_redirects=False).status_code == 303
        me = client.get("/api/v1/auth/me").json()
        assert me["username"] == name
        assert [(t["name"], t["role"]) for t in me["teams"]] == [(team, "admin")]
        r = client.post(f"/api/v1/teams/{me['teams'][0]['id']}/members",
                        json={"username": _name("second"), "password": "long enough"})
        assert r.status_code == 201, r.text
        assert client.get(path, follow_redirects=False).status_code == 401  # once


def test_password_prompt(env_db, settings, monkeypatch):
    name, team = _name("pw"), _name("lab")
    typed = iter(["correct horse", "correct horse"])
    monkeypatch.setattr("getpass.getpass", lambda _prompt="": next(typed))
    assert main(["admin", "create-user", name, "--team", team, "--role", "admin"]) == 0
    with TestClient(create_app(settings)) as client:
        r = client.post("/api/v1/auth/login", json={"username": name, "password": "correct horse"})
        assert r.status_code == 200 and r.json()["teams"][0]["role"] == "admin"
        # not a site admin: no account creation
        r = client.post(f"/api/v1/teams/{r.json()['teams'][0]['id']}/members",
                        json={"username": _name("x"), "password": "long enough"})
        assert r.status_code == 403


def test_refusals(env_db, monkeypatch, capsys):
    """A taken name, a new team without an admin, passwords that differ: exit 2, a reason."""
    name, team = _name("dup"), _name("t")
    assert main(["admin", "create-user", name, "--team", team, "--role", "admin", "--link"]) == 0
    assert main(["admin", "create-user", name, "--team", team, "--link"]) == 2
    assert "exists" in capsys.readouterr().err
    assert main(["admin", "create-user", _name("v"), "--team", _name("new"), "--link"]) == 2
    assert "at least one admin" in capsys.readouterr().err
    typed = iter(["long enough 1", "long enough 2"])
    monkeypatch.setattr("getpass.getpass", lambda _prompt="": next(typed))
    assert main(["admin", "create-user", _name("p"), "--team", team]) == 2
    assert "differ" in capsys.readouterr().err
