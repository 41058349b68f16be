"""The OpenAPI document states every answer the server gives, errors included.

FastAPI documents a route's success and a 422 in its own JSON shape; the server answers every
error as ``application/problem+json`` (``app.problems``), and some errors come from the
route's dependencies and the app's middleware rather than from the route. The document is
therefore finished here, once per app, from what each route is made of:

- a body: 400 (not JSON), 413 (too large), 422 (invalid);
- any parameter: 422;
- a credential (``current_user``, ``caller``): 401;
- a team (``caller``): 403 (no team, or a role too low) and 404 (``X-Team`` names none of
  the caller's teams);
- a path parameter: 404 (no such resource in the team);
- POST, PUT, PATCH, DELETE: 403 (a cross-origin browser request, ``app.api.csrf``);
- and what a route declares itself with ``responses=problem_responses(409, ...)``.

Each is a problem+json response with the ``Problem`` schema. A parameter or field whose largest
value is a setting (``contract.settings.setting_maximum``) gets that app's value as its ``maximum``.
"""

from __future__ import annotations

from http import HTTPStatus
from typing import Any

from fastapi import FastAPI
from fastapi.openapi.utils import get_openapi
from fastapi.routing import APIRoute, RouteContext, iter_route_contexts
from pydantic import BaseModel, Field

from app.problems import MEDIA_TYPE
from contract.settings import resolve_maxima

PROBLEM_REF = {"$ref": "#/components/schemas/Problem"}
UNSAFE = frozenset({"POST", "PUT", "PATCH", "DELETE"})
_UNUSED = ("HTTPValidationError", "ValidationError")


class FieldError(BaseModel):
    path: str = Field(description="field path, such as content.vehicle.elements[0].dry_mass_kg")
    message: str


class Problem(BaseModel):
    """RFC 9457 problem details."""

    type: str = Field(default="about:blank")
    title: str
    status: int = Field(ge=400, le=599)
    detail: str
    errors: list[FieldError] | None = Field(default=None,
                                            description="the invalid fields, by path")


def problem_responses(*statuses: int) -> dict[int | str, dict[str, Any]]:
    """``responses=`` of a route: problem+json answers with these statuses."""
    return {status: {"description": HTTPStatus(status).phrase,
                     "content": {MEDIA_TYPE: {"schema": PROBLEM_REF}}} for status in statuses}


def _calls(dependant) -> set[Any]:
    out = set()
    for dep in dependant.dependencies:
        out.add(dep.call)
        out |= _calls(dep)
    return out


def _params(dependant) -> bool:
    if (dependant.path_params or dependant.query_params or dependant.header_params
            or dependant.cookie_params or dependant.body_params):
        return True
    return any(_params(dep) for dep in dependant.dependencies)


def implied_statuses(route: RouteContext, method: str) -> set[int]:
    """The error statuses that ``route`` answers by what it is made of (see the module)."""
    from app.api.deps import caller, current_user

    calls = _calls(route.dependant)
    out: set[int] = set()
    if route.body_field is not None:
        out |= {400, 413, 422}
    if _params(route.dependant):
        out.add(422)
    if calls & {current_user, caller}:
        out.add(401)
    if caller in calls:
        out |= {403, 404}
    if route.param_convertors:
        out.add(404)
    if method in UNSAFE:
        out.add(403)
    return out


def build(app: FastAPI) -> dict[str, Any]:
    """The app's OpenAPI document, finished as the module says."""
    doc = get_openapi(title=app.title, version=app.version, openapi_version=app.openapi_version,
                      description=app.description, routes=app.routes)
    schemas = doc.setdefault("components", {}).setdefault("schemas", {})
    problem = Problem.model_json_schema(ref_template="#/components/schemas/{model}")
    schemas.update(problem.pop("$defs", {}))
    schemas["Problem"] = problem
    for route in iter_route_contexts(app.routes):
        if not isinstance(route.original_route, APIRoute) or not route.include_in_schema:
            continue
        for method in route.methods:
            operation = doc["paths"][route.path_format][method.lower()]
            responses = operation.setdefault("responses", {})
            for status in implied_statuses(route, method):
                responses[str(status)] = problem_responses(status)[status]
            operation["responses"] = dict(sorted(responses.items()))
    for name in _UNUSED:
        schemas.pop(name, None)
    resolve_maxima(doc, app.state.settings)
    return doc


def install(app: FastAPI) -> None:
    """Serve ``build(app)`` at /openapi.json (built on first use, then kept)."""

    def openapi() -> dict[str, Any]:
        if app.openapi_schema is None:
            app.openapi_schema = build(app)
        return app.openapi_schema

    app.openapi = openapi
