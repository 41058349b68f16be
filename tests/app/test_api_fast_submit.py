"""The fast path of ``POST /api/v1/jobs`` answers exactly as the FastAPI route does.

A body sent as ``application/json`` takes the fast path; the same body sent as
``application/json; charset=utf-8`` is handed to the FastAPI route (the fast path only takes the
exact media type), so one app answers the same request both ways and the answers are compared
byte for byte.
"""

from __future__ import annotations

import json
import re

import pytest

from app.api import fast_submit

FAST = "application/json"
ROUTE = "application/json; charset=utf-8"


@pytest.fixture
def taken(monkeypatch):
    """The submissions the fast path built itself (None: it handed the request on)."""
    seen = []
    real = fast_submit._submission

    def spy(request, body):
        seen.append(real(request, body))
        return seen[-1]

    monkeypatch.setattr(fast_submit, "_submission", spy)
    return seen


def _post(client, body, headers, content_type):
    raw = body if isinstance(body, bytes) else json.dumps(body).encode()
    return client.post("/api/v1/jobs", content=raw,
                       headers={**headers, "Content-Type": content_type})


def _version(client, m) -> int:
    from support.scenarios import small

    r = client.post("/api/v1/scenarios", json={"content": small()}, headers=m.headers)
    return r.json()["version"]["id"]


def _same(fast, route, *, fresh_row=False):
    assert fast.status_code == route.status_code
    assert fast.headers["content-type"] == route.headers["content-type"]
    a, b = fast.content, route.content
    if fresh_row:  # two submissions: their ids and creation times differ, nothing else
        a, b = (re.sub(rb'"(id|created_at)":("[^"]*"|\d+)', rb'"\1":X', x) for x in (a, b))
    assert a == b


def test_an_accepted_submission_answers_as_the_route_does(client, member, taken):
    m = member()
    body = {"type": "simulate", "scenario_version": _version(client, m),
            "options": {"dof": 3}}
    fast, route = (_post(client, body, m.headers, ct) for ct in (FAST, ROUTE))
    assert fast.status_code == 201, fast.text
    _same(fast, route, fresh_row=True)
    assert fast.json()["id"] != route.json()["id"]
    assert [s is not None for s in taken] == [True]  # only the first took the fast path


def test_refusals_from_the_batch_answer_as_the_route_does(client, member, taken):
    m = member()
    viewer = member("viewer", m.team_id)
    version = _version(client, m)
    ok = {"type": "simulate", "scenario_version": version}
    cases = [
        (ok, viewer.headers),  # 403: a viewer
        ({"type": "simulate", "scenario_version": 10**9}, m.headers),  # 404: no such version
        ({"type": "nope", "scenario_version": version}, m.headers),  # 422: unknown type
        ({**ok, "options": {"dof": 5}}, m.headers),  # 422 with a field path
        (ok, {"Authorization": "Bearer not-a-key"}),  # 401: unknown key
        (ok, {**m.headers, "X-Team": "no-such-team"}),  # 404: not a team of theirs
    ]
    for body, headers in cases:
        fast, route = _post(client, body, headers, FAST), _post(client, body, headers, ROUTE)
        assert fast.status_code >= 400, fast.text
        _same(fast, route)
    assert all(s is not None for s in taken) and len(taken) == len(cases)


@pytest.mark.parametrize("body", [
    b"{not json", b"", b"[]", b'{"type": 3, "scenario_version": 1}',
    b'{"type": "simulate", "scenario_version": 1, "extra": 1}',
    b'{"type": "simulate", "scenario_version": 0}', b'{"type": "simulate"}'])
def test_malformed_bodies_are_handed_to_the_route(client, member, taken, body):
    m = member()
    fast, route = _post(client, body, m.headers, FAST), _post(client, body, m.headers, ROUTE)
    assert fast.status_code == 422 and fast.headers["content-type"] == "application/problem+json"
    _same(fast, route)
    assert taken == [None]


def test_no_credential_is_a_401_on_the_fast_path_too(client, taken):
    body = {"type": 3}
    fast, route = _post(client, body, {}, FAST), _post(client, body, {}, ROUTE)
    assert fast.status_code == 401
    _same(fast, route)
    assert taken == [None]
