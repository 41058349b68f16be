"""Request dependencies: database session, settings, the caller and the team they act for."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Annotated

from fastapi import Depends, Header, Query, Request
from fastapi import Path as PathParam
from sqlmodel import Session

from app.models import User
from app.models.auth import ROLE_RANK, Role
from app.problems import Problem
from app.services import accounts
from app.settings import Settings

SESSION_COOKIE = "ascent_session"


def get_settings_dep(request: Request) -> Settings:
    return request.app.state.settings


def get_db(request: Request) -> Iterator[Session]:
    with Session(request.app.state.engine, expire_on_commit=False) as db:
        yield db


SettingsDep = Annotated[Settings, Depends(get_settings_dep)]
DB = Annotated[Session, Depends(get_db)]


def _unauthorized(detail: str) -> Problem:
    return Problem(401, detail, headers={"WWW-Authenticate": "Bearer"})


def current_user(request: Request, db: DB, settings: SettingsDep) -> User:
    auth = request.headers.get("authorization", "")
    if auth:
        scheme, _, key = auth.partition(" ")
        if scheme.lower() != "bearer" or not key:
            raise _unauthorized("use 'Authorization: Bearer <api key>'")
        user = accounts.user_for_api_key(db, key.strip())
        if user is None:
            raise _unauthorized("unknown or revoked API key")
        return user
    token = request.cookies.get(SESSION_COOKIE)
    row = accounts.session_row(db, settings.secret, token) if token else None
    if row is None:
        raise _unauthorized("sign in or pass an API key")
    return db.get(User, row.user_id)


UserDep = Annotated[User, Depends(current_user)]


@dataclass(frozen=True)
class Caller:
    user: User
    team_id: int
    role: Role

    def require(self, role: Role) -> None:
        if ROLE_RANK[self.role] < ROLE_RANK[role]:
            raise Problem(403, f"this needs the {role.value} role in the team")


def caller(db: DB, user: UserDep,
           x_team: Annotated[str | None, Header(description="team id or name")] = None,
           team: Annotated[str | None, Query(description="team id or name")] = None) -> Caller:
    """The caller in the team chosen by ``X-Team`` or ``?team=`` (default: their first team)."""
    wanted = x_team or team
    rows = accounts.memberships(db, user.id)
    for m, t in rows:
        if wanted is None or wanted in (str(t.id), t.name):
            return Caller(user, t.id, Role(m.role))
    if wanted is None:
        raise Problem(403, "you belong to no team")
    raise Problem(404, f"no team {wanted!r} among yours")


CallerDep = Annotated[Caller, Depends(caller)]


def editor(c: CallerDep) -> Caller:
    c.require(Role.editor)
    return c


def admin(c: CallerDep) -> Caller:
    c.require(Role.admin)
    return c


EditorDep = Annotated[Caller, Depends(editor)]
AdminDep = Annotated[Caller, Depends(admin)]
Limit = Annotated[int, Query(ge=1, le=500)]
Offset = Annotated[int, Query(ge=0, le=10**9)]
MAX_ID = 2**31 - 1
Id = Annotated[int, PathParam(ge=1, le=MAX_ID)]
