"""NaN, Infinity and literals beyond the float range bounce at the JSON door: 422 problem+json
with the path of each (they passed /scenarios/validate; on SQLite a scenario holding one was
saved, served back as null and failed its own validator)."""

from __future__ import annotations

import json

import pytest

from support.scenarios import small

PROBLEM = "application/problem+json"


def _post(client, m, path: str, text: str):
    return client.post(path, content=text.encode(),
                       headers={**m.headers, "Content-Type": "application/json"})


def _with_token(token: str) -> str:
    """The scenario's JSON with ``token`` as the first element's dry mass."""
    marker = 987654.321
    data = small()
    data["vehicle"]["elements"][0]["dry_mass_kg"] = marker
    return json.dumps(data).replace(str(marker), token)


@pytest.mark.parametrize("token", ["NaN", "Infinity", "-Infinity", "1e999", "-2E+400"])
def test_validate_and_save_refuse_nonfinite_numbers(client, member, token):
    m = member()
    scenario = _with_token(token)
    for path, text, where in (
            ("/api/v1/scenarios/validate", scenario, ""),
            ("/api/v1/scenarios", f'{{"content": {scenario}}}', "content.")):
        r = _post(client, m, path, text)
        assert r.status_code == 422, r.text
        assert r.headers["content-type"].startswith(PROBLEM)
        assert r.json()["errors"] == [{"path": f"{where}vehicle.elements[0].dry_mass_kg",
                                       "message": "must be a finite number (NaN and Infinity "
                                                  "are not JSON numbers)"}]
    assert client.get("/api/v1/scenarios", headers=m.headers).json()["total"] == 0


def test_job_options_refuse_nonfinite_numbers(client, member):
    m = member()
    r = _post(client, m, "/api/v1/jobs",
              '{"type": "simulate", "scenario_version": 1, "options": {"a": [1, NaN]}}')
    assert r.status_code == 422 and r.json()["errors"][0]["path"] == "options.a[1]"


def test_the_tokens_inside_text_are_no_numbers(client, member):
    """A description that spells NaN, Infinity or 1e999 is text: the scenario is saved."""
    m = member()
    data = small()
    data["description"] = "NaN, Infinity and 1e999 are not numbers of ours"
    r = _post(client, m, "/api/v1/scenarios", json.dumps({"content": data}))
    assert r.status_code == 201, r.text
