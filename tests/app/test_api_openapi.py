"""The OpenAPI document states the errors, bounds and methods the server has (app/api/openapi.py)."""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient

from app.main import create_app
from contract.jobtypes import JOB_TYPES


@pytest.fixture(scope="module")
def doc(tmp_path_factory):
    from contract.settings import Settings

    settings = Settings(var_dir=tmp_path_factory.mktemp("var"), max_samples=4321)
    with TestClient(create_app(settings)) as c:
        return c.get("/openapi.json").json()


def _operations(doc):
    for path, ops in doc["paths"].items():
        for method, op in ops.items():
            yield f"{method.upper()} {path}", op


def test_every_error_is_problem_json(doc):
    assert "HTTPValidationError" not in doc["components"]["schemas"]
    assert {"type", "title", "status", "detail"} <= set(
        doc["components"]["schemas"]["Problem"]["properties"])
    for name, op in _operations(doc):
        for status, response in op["responses"].items():
            if int(status) >= 400:
                assert response["content"] == {"application/problem+json": {
                    "schema": {"$ref": "#/components/schemas/Problem"}}}, (name, status)


@pytest.mark.parametrize(("operation", "statuses"), [
    ("GET /api/v1/jobs/{job_id}", {401, 403, 404, 422}),
    ("POST /api/v1/jobs", {400, 401, 403, 404, 413, 422, 503}),
    ("POST /api/v1/jobs/{job_id}/cancel", {401, 403, 404, 422}),
    ("POST /api/v1/auth/logout", {403}),
    ("POST /api/v1/auth/login", {400, 401, 403, 413, 422}),
    ("POST /api/v1/scenarios", {400, 401, 403, 404, 409, 413, 422}),
    ("DELETE /api/v1/teams/{team_id}/members/{user_id}", {401, 403, 404, 409, 422}),
    ("GET /api/v1/health", set()),
])
def test_declared_statuses(doc, operation, statuses):
    op = dict(_operations(doc))[operation]
    assert {int(s) for s in op["responses"] if int(s) >= 400} == statuses


def test_job_type_is_an_enum_and_options_follow_it(doc):
    job_in = doc["components"]["schemas"]["JobIn"]
    assert job_in["properties"]["type"]["enum"] == list(JOB_TYPES)
    branches = {b["properties"]["type"]["const"]: b["properties"]["options"]
                for b in job_in["oneOf"]}
    assert branches.keys() == JOB_TYPES.keys()
    assert branches["montecarlo"]["properties"]["samples"]["maximum"] == 4321
    listed = dict(_operations(doc))["GET /api/v1/jobs"]["parameters"]
    kinds = next(p for p in listed if p["name"] == "type")["schema"]["anyOf"][0]
    assert kinds["enum"] == list(JOB_TYPES)


def test_job_types_route_states_the_table(doc):
    """GET /jobs/types answers each table entry: options schema, fan-out, figures, files and
    Run menu entries, as its OpenAPI schema says."""
    op = dict(_operations(doc))["GET /api/v1/jobs/types"]
    answer = op["responses"]["200"]["content"]["application/json"]["schema"]
    assert answer["additionalProperties"] == {"$ref": "#/components/schemas/JobTypeOut"}
    schemas = doc["components"]["schemas"]
    assert {"description", "options", "fan_out", "figures", "artifacts", "menu"} <= set(
        schemas["JobTypeOut"]["required"])
    assert set(schemas["JobMenuEntryOut"]["required"]) == {"key", "title", "description",
                                                           "preset"}


def test_sample_counts_are_bounded_by_the_setting(doc):
    for path in ("/api/v1/results/{job_id}/series", "/api/v1/results/{job_id}/figures"):
        params = {p["name"]: p["schema"] for p in doc["paths"][path]["get"]["parameters"]}
        assert (params["n"]["minimum"], params["n"]["maximum"]) == (3, 4321), path
        assert params["t0"]["anyOf"][0]["maximum"] == 1e6


@pytest.mark.parametrize(("method", "path", "allow"), [
    ("OPTIONS", "/api/v1/jobs", "GET, POST"),
    ("PATCH", "/api/v1/jobs", "GET, POST"),
    ("PUT", "/api/v1/scenarios/validate", "POST"),
    ("DELETE", "/api/v1/scenarios/validate", "POST"),
    ("POST", "/api/v1/scenarios/1", "DELETE, GET, PUT"),
    ("DELETE", "/api/v1/jobs/1/cancel", "POST"),
])
def test_405_names_every_allowed_method(client, member, method, path, allow):
    r = client.request(method, path, headers=member().headers)
    assert r.status_code == 405, r.text
    assert r.headers["allow"] == allow
    assert r.headers["content-type"].startswith("application/problem+json")
