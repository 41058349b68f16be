"""Request dependencies: database session, settings, the caller and the team they act for."""

from __future__ import annotations

from collections.abc import AsyncIterator, Callable
from dataclasses import dataclass
from typing import Annotated, TypeVar

from fastapi import Depends, Header, Query, Request
from fastapi import Path as PathParam
from sqlmodel import Session
from starlette.concurrency import run_in_threadpool

from app.problems import Problem
from app.services import accounts
from app.services.accounts import Principal
from contract.settings import Settings, setting_maximum
from storage.db import reads_inline
from storage.models.auth import ROLE_RANK, Role

SESSION_COOKIE = "ascent_session"
T = TypeVar("T")


async def get_settings_dep(request: Request) -> Settings:
    return request.app.state.settings


async def get_db(request: Request) -> AsyncIterator[Session]:
    """A session for a (sync) route. It connects at its first query, in the route's thread;
    closing returns the connection: inline on SQLite, in the threadpool otherwise."""
    db = Session(request.app.state.engine, expire_on_commit=False)
    try:
        yield db
    finally:
        if db.in_transaction() and not reads_inline(db.get_bind()):
            await run_in_threadpool(db.close)
        else:
            db.close()


async def run_read(request: Request, fn: Callable[..., T], *args) -> T:
    """Run a short read ``fn(*args)``: inline on SQLite, in the threadpool otherwise. Each
    threadpool hop costs more than a SQLite query, so the hot routes take at most one."""
    if reads_inline(request.app.state.engine):
        return fn(*args)
    return await run_in_threadpool(fn, *args)


SettingsDep = Annotated[Settings, Depends(get_settings_dep)]
DB = Annotated[Session, Depends(get_db)]


def _unauthorized(detail: str) -> Problem:
    return Problem(401, detail, headers={"WWW-Authenticate": "Bearer"})


@dataclass(frozen=True)
class Credential:
    """What a request presents: an API key (``Authorization: Bearer``) or a session cookie."""

    kind: str  # "api_key" or "session"
    secret: str


def credential(request: Request) -> Credential:
    """The request's credential, read from its headers (no query)."""
    auth = request.headers.get("authorization", "")
    if auth:
        scheme, _, key = auth.partition(" ")
        if scheme.lower() != "bearer" or not key.strip():
            raise _unauthorized("use 'Authorization: Bearer <api key>'")
        return Credential("api_key", key.strip())
    token = request.cookies.get(SESSION_COOKIE)
    if not token:
        raise _unauthorized("sign in or pass an API key")
    return Credential("session", token)


def principal_of(conn, settings: Settings, cred: Credential) -> Principal:
    """The live owner of ``cred``: one query on ``conn``."""
    if cred.kind == "api_key":
        principal = accounts.principal_for_api_key(conn, cred.secret)
        if principal is None:
            raise _unauthorized("unknown or revoked API key")
        return principal
    principal = accounts.principal_for_session(conn, settings.secret, cred.secret)
    if principal is None:
        raise _unauthorized("sign in or pass an API key")
    return principal


def authenticate(request: Request) -> Principal:
    """The caller: one query on a connection of its own, returned to the pool at once."""
    cred = credential(request)
    with request.app.state.engine.connect() as conn:
        return principal_of(conn, request.app.state.settings, cred)


async def current_user(request: Request) -> Principal:
    return await run_read(request, authenticate, request)


UserDep = Annotated[Principal, Depends(current_user)]


@dataclass(frozen=True)
class Caller:
    user: Principal
    team_id: int
    role: Role

    def require(self, role: Role) -> None:
        if ROLE_RANK[self.role] < ROLE_RANK[role]:
            raise Problem(403, f"this needs the {role.value} role in the team")


def in_team(user: Principal, wanted: str | None) -> Caller:
    """The user acting in team ``wanted`` (id or name; default: their first team)."""
    for t in user.teams:
        if wanted is None or wanted in (str(t.team_id), t.team_name):
            return Caller(user, t.team_id, Role(t.role))
    if wanted is None:
        raise Problem(403, "you belong to no team")
    raise Problem(404, f"no team {wanted!r} among yours")


TeamHeader = Annotated[str | None, Header(description="team id or name")]
TeamQuery = Annotated[str | None, Query(description="team id or name")]


async def caller(request: Request, x_team: TeamHeader = None, team: TeamQuery = None) -> Caller:
    """The caller in the team chosen by ``X-Team`` or ``?team=`` (default: their first team).
    One query (user and teams), inline on SQLite."""
    return in_team(await run_read(request, authenticate, request), x_team or team)


CallerDep = Annotated[Caller, Depends(caller)]


async def editor(c: CallerDep) -> Caller:
    c.require(Role.editor)
    return c


async def admin(c: CallerDep) -> Caller:
    c.require(Role.admin)
    return c


EditorDep = Annotated[Caller, Depends(editor)]
AdminDep = Annotated[Caller, Depends(admin)]
Limit = Annotated[int, Query(ge=1, le=500)]
Offset = Annotated[int, Query(ge=0, le=10**9)]
MAX_ID = 2**31 - 1
Id = Annotated[int, PathParam(ge=1, le=MAX_ID)]

# A time window's ends (s): the scenarios' largest time (engine.spec.base.MAX_MAGNITUDE["s"])
WINDOW_S = 1e6
TimeQuery = Annotated[float | None, Query(ge=-WINDOW_S, le=WINDOW_S, allow_inf_nan=False)]


def samples_query(default: int) -> Callable[..., object]:
    """A dependency reading ``?n=`` (default ``default``): at least 3 samples and at most
    ``MAX_SAMPLES``, a 422 at ``n`` beyond it (the OpenAPI states the app's limit)."""

    async def samples(settings: SettingsDep, n: Annotated[int, Query(
            ge=3, json_schema_extra=setting_maximum("max_samples"),
            description="about this many samples (at most MAX_SAMPLES)")] = default) -> int:
        if n > settings.max_samples:
            raise Problem(422, f"n = {n} exceeds the limit of {settings.max_samples} samples",
                          errors=[{"path": "n", "message": f"must be <= {settings.max_samples}"}])
        return n

    return samples
