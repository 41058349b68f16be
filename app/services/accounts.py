"""Users, teams, memberships, API keys and sessions."""

from __future__ import annotations

from dataclasses import dataclass
from datetime import timedelta
from functools import cache

from sqlalchemy import Connection, Select, bindparam
from sqlmodel import Session, delete, select

from app.security import hash_password, new_api_key, new_token, sha256_hex, token_hash
from storage.models import ApiKey, Membership, Role, Team, User, UserSession
from storage.models.base import utcnow


def create_user(db: Session, username: str, password: str | None = None,
                site_admin: bool = False) -> User:
    user = User(username=username, password_hash=hash_password(password) if password else "",
                site_admin=site_admin)
    db.add(user)
    db.flush()
    return user


def create_team(db: Session, name: str) -> Team:
    team = Team(name=name)
    db.add(team)
    db.flush()
    return team


def set_membership(db: Session, user_id: int, team_id: int, role: Role | str) -> Membership:
    m = db.exec(select(Membership).where(Membership.user_id == user_id,
                                         Membership.team_id == team_id)).first()
    if m is None:
        m = Membership(user_id=user_id, team_id=team_id)
    m.role = Role(role).value
    db.add(m)
    db.flush()
    return m


@dataclass(frozen=True)
class NewKey:
    row: ApiKey
    key: str


def create_api_key(db: Session, user_id: int, name: str = "") -> NewKey:
    """A new key; only its sha256 is stored, the key itself is shown once."""
    key = new_api_key()
    row = ApiKey(user_id=user_id, name=name, prefix=key[:12], key_hash=sha256_hex(key))
    db.add(row)
    db.flush()
    return NewKey(row, key)


def create_session(db: Session, secret: str, user_id: int, max_age_s: float,
                   kind: str = "session") -> str:
    """A random token whose keyed hash is stored; returns the token."""
    token = new_token()
    db.add(UserSession(user_id=user_id, token_hash=token_hash(secret, token), kind=kind,
                       expires_at=utcnow() + timedelta(seconds=max_age_s)))
    db.flush()
    return token


def redeem_signin(db: Session, secret: str, token: str) -> int | None:
    """Spend a one-time sign-in token: the id of its user, or None when it is unknown, used or
    expired. One ``DELETE ... RETURNING`` statement, so of concurrent redemptions exactly one
    gets the row (a read then a delete would let each reader of the live row sign in)."""
    stmt = (delete(UserSession)
            .where(UserSession.token_hash == token_hash(secret, token),
                   UserSession.kind == "signin", UserSession.expires_at > utcnow())
            .returning(UserSession.user_id))
    return db.exec(stmt).scalar_one_or_none()


def memberships(db: Session, user_id: int) -> list[tuple[Membership, Team]]:
    stmt = (select(Membership, Team).join(Team, Team.id == Membership.team_id)
            .where(Membership.user_id == user_id).order_by(Team.id))
    return list(db.exec(stmt).all())


@dataclass(frozen=True)
class TeamRole:
    team_id: int
    team_name: str
    role: str


@dataclass(frozen=True)
class Principal:
    """The signed-in user and their teams (ordered by id), read by one query per request."""

    id: int
    username: str
    teams: tuple[TeamRole, ...]
    site_admin: bool = False


@cache
def _principal_stmt(by_session: bool) -> Select:
    """The user owning a live API key or session (bound ``hash``, ``now``), one row per
    membership. Built once per process."""
    cred = UserSession if by_session else ApiKey
    if by_session:
        where = (UserSession.token_hash == bindparam("hash"), UserSession.kind == "session",
                 UserSession.expires_at > bindparam("now"))
    else:
        where = (ApiKey.key_hash == bindparam("hash"), ApiKey.revoked_at.is_(None))
    return (select(User.id, User.username, Team.id, Team.name, Membership.role,
                   User.site_admin)
            .select_from(cred).join(User, User.id == cred.user_id)
            .outerjoin(Membership, Membership.user_id == User.id)
            .outerjoin(Team, Team.id == Membership.team_id)
            .where(*where).order_by(Team.id))


def _principal(rows) -> Principal | None:
    if not rows:
        return None
    teams = tuple(TeamRole(tid, name, role) for _, _, tid, name, role, _ in rows
                  if tid is not None)
    return Principal(rows[0][0], rows[0][1], teams, bool(rows[0][5]))


def principal_for_api_key(db: Session | Connection, key: str) -> Principal | None:
    """The owner of a live API key, found by its sha256 (a fast hash suits random keys)."""
    return _principal(db.execute(_principal_stmt(False), {"hash": sha256_hex(key)}).all())


def principal_for_session(db: Session | Connection, secret: str,
                          token: str) -> Principal | None:
    """The owner of a live browser session (keyed hash of the cookie token)."""
    params = {"hash": token_hash(secret, token), "now": utcnow()}
    return _principal(db.execute(_principal_stmt(True), params).all())
