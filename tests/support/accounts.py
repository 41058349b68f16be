"""Users, teams and API keys made straight in the database, for tests and benchmarks."""

from __future__ import annotations

import secrets
from dataclasses import dataclass

from sqlalchemy.engine import Engine
from sqlmodel import Session

from app.services import accounts
from storage.models import Role


@dataclass(frozen=True)
class Member:
    user_id: int
    team_id: int
    username: str
    password: str
    key: str

    @property
    def headers(self) -> dict[str, str]:
        return {"Authorization": f"Bearer {self.key}"}


def make_member(engine: Engine, role: Role | str = Role.editor, team_id: int | None = None,
                team_name: str | None = None, site_admin: bool = False) -> Member:
    """A new user (random name, a password, an API key) in a new or given team; a site admin
    may create teams and accounts."""
    name = f"user-{secrets.token_hex(4)}"
    password = secrets.token_urlsafe(12)
    with Session(engine, expire_on_commit=False) as db:
        user = accounts.create_user(db, name, password, site_admin=site_admin)
        if team_id is None:
            team_id = accounts.create_team(db, team_name or f"team-{secrets.token_hex(4)}").id
        accounts.set_membership(db, user.id, team_id, role)
        key = accounts.create_api_key(db, user.id, "test").key
        db.commit()
    return Member(user.id, team_id, name, password, key)
