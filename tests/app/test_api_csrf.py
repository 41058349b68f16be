"""Cross-origin requests with the session cookie are refused; the cookie's Secure flag.

A same-site page on another port (or a sibling subdomain) gets the ``SameSite=Lax`` cookie
attached to its form POST, so the server checks where a state-changing request came from
(``app/api/csrf.py``).
"""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient

from app.main import create_app
from support.jobs import make_job
from support.scenarios import small

OWN = "http://testserver"
OTHER_PORT = "http://testserver:8081"
FORM = {"Content-Type": "application/x-www-form-urlencoded"}


def _signed_in(client, m) -> None:
    r = client.post("/api/v1/auth/login", json={"username": m.username, "password": m.password},
                    headers={"Origin": OWN})
    assert r.status_code == 200, r.text


def _refused(r) -> None:
    assert r.status_code == 403, r.text
    assert r.headers["content-type"].startswith("application/problem+json")
    assert r.json()["status"] == 403 and "cross-origin" in r.json()["detail"]


def _state(client, m, job_id) -> bool:
    return client.get(f"/api/v1/jobs/{job_id}", headers=m.headers).json()["cancel_requested"]


@pytest.mark.parametrize("headers", [
    {"Origin": OTHER_PORT, "Sec-Fetch-Site": "same-site"},  # another port: the same site
    {"Origin": "http://lab.testserver"},  # a sibling subdomain, an older browser
    {"Origin": "null", "Sec-Fetch-Site": "cross-site"},  # a sandboxed or no-referrer page
    {"Referer": f"{OTHER_PORT}/attack.html"},  # no Origin: the Referer's origin is checked
    {"Sec-Fetch-Site": "same-site"},  # a browser that withheld both
], ids=["other-port", "subdomain", "null", "referer", "no-origin"])
def test_cross_origin_form_posts_with_the_cookie_are_refused(client, member, db_engine,
                                                             headers):
    m = member()
    job_id = make_job(db_engine, m.team_id, small())
    _signed_in(client, m)
    _refused(client.post(f"/api/v1/jobs/{job_id}/cancel", content=b"", headers={**FORM,
                                                                                  **headers}))
    assert not _state(client, m, job_id)
    _refused(client.post("/api/v1/auth/logout", content=b"", headers={**FORM, **headers}))
    _refused(client.post("/api/v1/jobs", json={"type": "simulate", "scenario_version": 1},
                         headers=headers))
    _refused(client.delete(f"/api/v1/scenarios/{job_id}", headers=headers))
    assert client.get("/api/v1/auth/me").status_code == 200  # still signed in


def test_same_origin_requests_pass(client, member, db_engine):
    m = member()
    job_id = make_job(db_engine, m.team_id, small())
    _signed_in(client, m)
    r = client.post(f"/api/v1/jobs/{job_id}/cancel", headers={"Origin": OWN})
    assert r.status_code == 202 and r.json()["cancel_requested"]
    # a browser's own word (a proxy may have rewritten Host), and a request with no browser
    # headers at all (the CLI, curl) pass as well
    r = client.post(f"/api/v1/jobs/{job_id}/cancel",
                    headers={"Origin": "https://ascent.example.org",
                             "Sec-Fetch-Site": "same-origin"})
    assert r.status_code == 202
    assert client.post(f"/api/v1/jobs/{job_id}/cancel").status_code == 202
    assert client.post("/api/v1/auth/logout", headers={"Origin": OWN,
                                                       "Referer": f"{OWN}/ui/"}).status_code \
        == 204
    assert client.get("/api/v1/auth/me").status_code == 401


def test_bearer_requests_are_exempt(client, member, db_engine):
    m = member()
    job_id = make_job(db_engine, m.team_id, small())
    r = client.post(f"/api/v1/jobs/{job_id}/cancel",
                    headers={**m.headers, "Origin": OTHER_PORT, "Sec-Fetch-Site": "same-site"})
    assert r.status_code == 202 and r.json()["cancel_requested"]


def test_trusted_origins_setting(settings, member, db_engine):
    m = member()
    job_id = make_job(db_engine, m.team_id, small())
    cfg = settings.model_copy(update={"trusted_origins": f"{OTHER_PORT}/, https://x.example"})
    with TestClient(create_app(cfg)) as client:
        _signed_in(client, m)
        assert client.post(f"/api/v1/jobs/{job_id}/cancel",
                           headers={"Origin": OTHER_PORT}).status_code == 202
        _refused(client.post(f"/api/v1/jobs/{job_id}/cancel",
                             headers={"Origin": "http://testserver:9999"}))


def _cookie_header(client, m, **headers) -> str:
    r = client.post("/api/v1/auth/login", json={"username": m.username, "password": m.password},
                    headers=headers)
    assert r.status_code == 200, r.text
    return r.headers["set-cookie"]


@pytest.mark.parametrize(("forced", "base", "forwarded", "secure"), [
    (None, "http://testserver", None, False),
    (None, "https://testserver", None, True),
    (None, "http://testserver", "https", True),  # behind a proxy that ends TLS
    (True, "http://testserver", None, True),
    (False, "https://testserver", "https", False),
])
def test_secure_cookie(settings, member, forced, base, forwarded, secure):
    m = member()
    cfg = settings.model_copy(update={"session_cookie_secure": forced})
    with TestClient(create_app(cfg), base_url=base) as client:
        headers = {"X-Forwarded-Proto": forwarded} if forwarded else {}
        cookie = _cookie_header(client, m, **headers).lower()
        assert "httponly" in cookie and "samesite=lax" in cookie
        assert ("; secure" in cookie) is secure, cookie
        r = client.post("/api/v1/auth/logout", headers=headers)
        assert r.status_code == 204
        assert ("; secure" in r.headers["set-cookie"].lower()) is secure
