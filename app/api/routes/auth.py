"""Sign-in (password or one-time token), sign-out, the caller, API keys."""

from __future__ import annotations

from fastapi import APIRouter, Query, Request, Response
from fastapi.responses import RedirectResponse
from sqlmodel import delete, select

from app.api.deps import DB, SESSION_COOKIE, Id, SettingsDep, UserDep
from app.api.openapi import problem_responses
from app.api.schemas.auth import ApiKeyCreate, ApiKeyCreated, ApiKeyOut, Login, Me, TeamRole
from app.problems import Problem
from app.security import token_hash, verify_password
from app.services import accounts
from contract.settings import Settings
from storage.models import ApiKey, User, UserSession
from storage.models.base import utcnow

router = APIRouter(prefix="/auth", tags=["auth"])


def cookie_secure(request: Request, settings: Settings) -> bool:
    """The session cookie's ``Secure`` flag: ``SESSION_COOKIE_SECURE`` when set, else on for a
    request that came over https (its scheme, or the ``X-Forwarded-Proto`` of a proxy that ends
    TLS). A forged header can only add the flag, which keeps the cookie off plain http."""
    if settings.session_cookie_secure is not None:
        return settings.session_cookie_secure
    forwarded = request.headers.get("x-forwarded-proto", "").split(",")[0].strip().lower()
    return request.url.scheme == "https" or forwarded == "https"


def _set_cookie(request: Request, response: Response, settings: Settings, token: str) -> None:
    response.set_cookie(SESSION_COOKIE, token, max_age=settings.session_max_age_s, httponly=True,
                        samesite="lax", secure=cookie_secure(request, settings))


def _me(db, user: User) -> Me:
    teams = [TeamRole(id=t.id, name=t.name, role=m.role)
             for m, t in accounts.memberships(db, user.id)]
    return Me(id=user.id, username=user.username, teams=teams)


@router.post("/login", responses=problem_responses(401))
def login(body: Login, request: Request, response: Response, db: DB,
          settings: SettingsDep) -> Me:
    user = db.exec(select(User).where(User.username == body.username)).first()
    if user is None or not verify_password(body.password, user.password_hash):
        raise Problem(401, "wrong user name or password")
    token = accounts.create_session(db, settings.secret, user.id, settings.session_max_age_s)
    db.commit()
    _set_cookie(request, response, settings, token)
    return _me(db, user)


@router.get("/token-login", response_class=RedirectResponse, status_code=303,
            responses=problem_responses(401))
def token_login(request: Request, db: DB, settings: SettingsDep,
                token: str = Query(min_length=1, max_length=200)) -> RedirectResponse:
    """One-time sign-in link (printed by ``ascent serve``); sets the session, then redirects."""
    user_id = accounts.redeem_signin(db, settings.secret, token)
    if user_id is None:
        raise Problem(401, "this sign-in link is invalid, used or expired")
    session = accounts.create_session(db, settings.secret, user_id, settings.session_max_age_s)
    db.commit()
    resp = RedirectResponse("/ui/", status_code=303)
    _set_cookie(request, resp, settings, session)
    return resp


@router.post("/logout", status_code=204)
def logout(request: Request, response: Response, db: DB, settings: SettingsDep) -> None:
    token = request.cookies.get(SESSION_COOKIE)
    if token:
        db.exec(delete(UserSession).where(
            UserSession.token_hash == token_hash(settings.secret, token)))
        db.commit()
    response.delete_cookie(SESSION_COOKIE, httponly=True, samesite="lax",
                           secure=cookie_secure(request, settings))


@router.get("/me")
def me(db: DB, user: UserDep) -> Me:
    return _me(db, user)


@router.post("/api-keys", status_code=201)
def create_key(body: ApiKeyCreate, db: DB, user: UserDep) -> ApiKeyCreated:
    new = accounts.create_api_key(db, user.id, body.name)
    db.commit()
    return ApiKeyCreated(**new.row.model_dump(), key=new.key)


@router.get("/api-keys")
def list_keys(db: DB, user: UserDep) -> list[ApiKeyOut]:
    rows = db.exec(select(ApiKey).where(ApiKey.user_id == user.id).order_by(ApiKey.id)).all()
    return [ApiKeyOut(**r.model_dump()) for r in rows]


@router.delete("/api-keys/{key_id:int}", status_code=204)
def revoke_key(key_id: Id, db: DB, user: UserDep) -> None:
    row = db.get(ApiKey, key_id)
    if row is None or row.user_id != user.id:
        raise Problem(404, "no such API key")
    if row.revoked_at is None:
        row.revoked_at = utcnow()
        db.add(row)
        db.commit()
