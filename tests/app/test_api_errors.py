"""Bad input answers 4xx application/problem+json, never 500."""

from __future__ import annotations

import json

from support.scenarios import small

PROBLEM = "application/problem+json"


def _is_problem(r, status):
    assert r.status_code == status, r.text
    assert r.headers["content-type"].startswith(PROBLEM)
    body = r.json()
    assert {"type", "title", "status", "detail"} <= body.keys() and body["status"] == status
    return body


def test_invalid_scenario_lists_field_paths(client, member):
    m = member()
    bad = small()
    bad["vehicle"]["elements"][1]["engines"][0]["isp_vac_s"] = 0
    body = _is_problem(client.post("/api/v1/scenarios", json={"content": bad},
                                   headers=m.headers), 422)
    assert {"path": "vehicle.elements[1].engines[0].isp_vac_s", "message": "must be >= 1"} in \
        body["errors"]


def test_malformed_json_and_wrong_types(client, member):
    m = member()
    h = {**m.headers, "Content-Type": "application/json"}
    _is_problem(client.post("/api/v1/scenarios", content=b"{not json", headers=h), 422)
    body = _is_problem(client.post("/api/v1/scenarios", json={"content": "text"},
                                   headers=m.headers), 422)
    assert body["errors"][0]["path"] == "content"
    _is_problem(client.post("/api/v1/jobs", json={"type": "simulate",
                                                  "scenario_version": "x"}, headers=m.headers), 422)
    _is_problem(client.get("/api/v1/scenarios/abc", headers=m.headers), 422)
    _is_problem(client.get("/api/v1/scenarios/99999999999999999999", headers=m.headers), 422)
    _is_problem(client.get("/api/v1/nowhere", headers=m.headers), 404)


def test_oversized_bodies(client, member, settings):
    m = member()
    huge = small()
    huge["description"] = "x" * (settings.max_request_bytes + 10)
    _is_problem(client.post("/api/v1/scenarios", json={"content": huge}, headers=m.headers), 413)

    def chunks():
        payload = json.dumps({"content": huge}).encode()
        for i in range(0, len(payload), 65536):
            yield payload[i:i + 65536]

    r = client.post("/api/v1/scenarios", content=chunks(),
                    headers={**m.headers, "Content-Type": "application/json"})
    _is_problem(r, 413)
    big = small()
    big["description"] = "x" * (settings.max_scenario_bytes + 10)
    _is_problem(client.post("/api/v1/scenarios/validate", json=big, headers=m.headers), 413)


def test_unknown_job_type_and_options(client, member):
    m = member()
    s = client.post("/api/v1/scenarios", json={"content": small()}, headers=m.headers).json()
    vid = s["version"]["id"]
    body = _is_problem(client.post("/api/v1/jobs", json={"type": "teleport",
                                                         "scenario_version": vid},
                                   headers=m.headers), 422)
    assert "simulate" in body["detail"] and body["errors"][0]["path"] == "type"
    body = _is_problem(client.post("/api/v1/jobs", json={"type": "simulate", "scenario_version": vid,
                                                         "options": {"dof": 4}},
                                   headers=m.headers), 422)
    assert body["errors"][0]["path"] == "options.dof"
    body = _is_problem(client.post("/api/v1/jobs", json={"type": "simulate", "scenario_version": vid,
                                                         "options": {"sample": 3}},
                                   headers=m.headers), 422)
    assert "give all three" in body["errors"][0]["message"]


def test_huge_sample_counts(client, member):
    m = member()
    s = client.post("/api/v1/scenarios", json={"content": small(output_step_s=1e-4)},
                    headers=m.headers).json()
    body = _is_problem(client.post("/api/v1/jobs", json={"type": "simulate",
                                                         "scenario_version": s["version"]["id"]},
                                   headers=m.headers), 422)
    assert body["errors"][0]["path"] == "simulation.output_step_s"
    _is_problem(client.get("/api/v1/results/1/series?n=1000000000", headers=m.headers), 422)
