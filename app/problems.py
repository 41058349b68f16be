"""RFC 9457 problem details: every error the API returns is application/problem+json."""

from __future__ import annotations

import logging
from http import HTTPStatus
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from sqlalchemy.exc import DataError
from starlette.exceptions import HTTPException as StarletteHTTPException

log = logging.getLogger(__name__)
MEDIA_TYPE = "application/problem+json"


class Problem(Exception):
    """An error to answer with problem+json. ``errors`` are ``{path, message}`` items."""

    def __init__(self, status: int, detail: str = "", *, title: str | None = None,
                 errors: list[dict[str, str]] | None = None, type_: str = "about:blank",
                 headers: dict[str, str] | None = None):
        super().__init__(detail)
        self.status = status
        self.detail = detail
        self.title = title or HTTPStatus(status).phrase
        self.errors = errors
        self.type = type_
        self.headers = headers


def problem_response(status: int, detail: str = "", *, title: str | None = None,
                     errors: list[dict[str, str]] | None = None, type_: str = "about:blank",
                     headers: dict[str, str] | None = None) -> JSONResponse:
    body: dict[str, Any] = {"type": type_, "title": title or HTTPStatus(status).phrase,
                            "status": status, "detail": detail}
    if errors is not None:
        body["errors"] = errors
    return JSONResponse(body, status_code=status, media_type=MEDIA_TYPE, headers=headers)


def loc_path(loc: tuple[Any, ...] | list[Any]) -> str:
    """('body', 'options', 0, 'dof') -> 'options[0].dof' (the request part is dropped)."""
    parts = list(loc)
    if parts and parts[0] in ("body", "query", "path", "header", "cookie"):
        parts = parts[1:]
    out = ""
    for part in parts:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def known_response(exc: Exception) -> JSONResponse | None:
    """The problem+json answer to an error the API knows (a ``Problem``, an HTTP error, a
    validation error, a value the database refused); None for any other (a bug: a 500)."""
    if isinstance(exc, Problem):
        return problem_response(exc.status, exc.detail, title=exc.title, errors=exc.errors,
                                type_=exc.type, headers=exc.headers)
    if isinstance(exc, StarletteHTTPException):
        return problem_response(exc.status_code, str(exc.detail or ""),
                                headers=getattr(exc, "headers", None))
    if isinstance(exc, RequestValidationError):
        errors = [{"path": loc_path(e.get("loc", ())), "message": str(e.get("msg", ""))}
                  for e in exc.errors()]
        return problem_response(422, "the request is not valid", errors=errors)
    if isinstance(exc, DataError):
        log.info("value refused by the database: %s", exc.orig)
        return problem_response(
            422, "a value cannot be stored (out of range or invalid characters)")
    return None


def allowed_methods(request: Request) -> str:
    """The ``Allow`` of a 405: every method that some route of the request's path answers
    (Starlette names those of the first route whose path matched only: ``OPTIONS /jobs``
    answered ``Allow: POST`` although ``GET /jobs`` lists the jobs)."""
    from fastapi.routing import iter_route_contexts

    path, root = request.scope["path"], request.scope.get("root_path", "")
    if root and path.startswith(root):
        path = path[len(root):]
    methods: set[str] = set()
    for route in iter_route_contexts(request.app.routes):
        regex = getattr(route, "path_regex", None)
        if regex is not None and route.methods and regex.match(path):
            methods |= route.methods
    return ", ".join(sorted(methods))


async def _known(request: Request, exc: Exception) -> JSONResponse:
    response = known_response(exc)
    if response.status_code == 405:
        response.headers["Allow"] = allowed_methods(request)
    return response


async def _unhandled(request: Request, exc: Exception) -> JSONResponse:
    log.exception("unhandled error on %s %s", request.method, request.url.path)
    return problem_response(500, "internal error")


def install(app: FastAPI) -> None:
    for known in (Problem, StarletteHTTPException, RequestValidationError, DataError):
        app.add_exception_handler(known, _known)
    app.add_exception_handler(Exception, _unhandled)
