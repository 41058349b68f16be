"""Users, teams, memberships, API keys and sessions."""

from __future__ import annotations

from dataclasses import dataclass
from datetime import timedelta

from sqlmodel import Session, select

from app.models import ApiKey, Membership, Role, Team, User, UserSession
from app.models.base import utcnow
from app.security import hash_password, new_api_key, new_token, sha256_hex, token_hash


def create_user(db: Session, username: str, password: str | None = None) -> User:
    user = User(username=username, password_hash=hash_password(password) if password else "")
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


def user_for_api_key(db: Session, key: str) -> User | None:
    row = db.exec(select(ApiKey).where(ApiKey.key_hash == sha256_hex(key))).first()
    if row is None or row.revoked_at is not None:
        return None
    return db.get(User, row.user_id)


def create_session(db: Session, secret: str, user_id: int, max_age_s: float,
                   kind: str = "session") -> str:
    """A random token whose keyed hash is stored; returns the token."""
    token = new_token()
    db.add(UserSession(user_id=user_id, token_hash=token_hash(secret, token), kind=kind,
                       expires_at=utcnow() + timedelta(seconds=max_age_s)))
    db.flush()
    return token


def session_row(db: Session, secret: str, token: str, kind: str = "session") -> UserSession | None:
    row = db.exec(select(UserSession).where(UserSession.token_hash == token_hash(secret, token),
                                            UserSession.kind == kind)).first()
    if row is None or row.expires_at <= utcnow():
        return None
    return row


def memberships(db: Session, user_id: int) -> list[tuple[Membership, Team]]:
    stmt = (select(Membership, Team).join(Team, Team.id == Membership.team_id)
            .where(Membership.user_id == user_id).order_by(Team.id))
    return list(db.exec(stmt).all())
