"""Embedded mode's first start: a local admin, their team, the examples, a sign-in link."""

from __future__ import annotations

import json
import logging
from pathlib import Path

from sqlalchemy.engine import Engine
from sqlmodel import Session, func, select

from app.services import accounts, scenarios
from storage.models import Role, User

log = logging.getLogger(__name__)
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
ADMIN = "admin"
SIGNIN_TTL_S = 24 * 3600


def load_examples(db: Session, team_id: int, user_id: int, folder: Path = EXAMPLES) -> int:
    from engine.spec import scenario_from_dict

    count = 0
    for path in sorted(folder.glob("*.json")):
        content = json.loads(path.read_text(encoding="utf-8"))
        spec = scenario_from_dict(content)
        scenarios.create(db, team_id, spec.name, content, spec.content_hash(), user_id)
        count += 1
    return count


def ensure_admin(engine: Engine, secret: str) -> str | None:
    """On an empty database create the admin, team 'local' and the examples, and return a
    one-time sign-in token; None when users exist already."""
    with Session(engine, expire_on_commit=False) as db:
        if db.exec(select(func.count()).select_from(User)).one() > 0:
            return None
        user = accounts.create_user(db, ADMIN, site_admin=True)
        team = accounts.create_team(db, "local")
        accounts.set_membership(db, user.id, team.id, Role.admin)
        n = load_examples(db, team.id, user.id)
        db.commit()
        log.info("created user %r and team 'local' with %d example scenarios", ADMIN, n)
    return signin_token(engine, secret, user.id)


def signin_token(engine: Engine, secret: str, user_id: int) -> str:
    with Session(engine) as db:
        token = accounts.create_session(db, secret, user_id, SIGNIN_TTL_S, kind="signin")
        db.commit()
    return token
