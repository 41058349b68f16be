"""Migrations build exactly the tables of the models, and go down and up again."""

from __future__ import annotations

from alembic.autogenerate import compare_metadata
from alembic.migration import MigrationContext
from sqlmodel import SQLModel

import app.models  # noqa: F401
from app.db import make_engine
from app.migrate import downgrade, upgrade


def test_migrations_match_models(database_url):
    engine = make_engine(database_url)
    with engine.connect() as conn:
        diff = compare_metadata(MigrationContext.configure(conn), SQLModel.metadata)
    engine.dispose()
    assert diff == []


def test_down_and_up(tmp_path):
    url = f"sqlite:///{tmp_path / 'm.db'}"
    upgrade(url)
    downgrade(url)
    upgrade(url)


def test_embedded_admin_becomes_site_admin(tmp_path):
    """Migration 0005 (site admins): the embedded mode's first user 'admin' keeps adding
    accounts (a site admin); any other user is none."""
    from sqlalchemy import text

    url = f"sqlite:///{tmp_path / 's.db'}"
    upgrade(url, "0003")
    engine = make_engine(url)
    with engine.begin() as conn:
        for name in ("admin", "other"):
            conn.execute(text("INSERT INTO users (username, password_hash, created_at) "
                              "VALUES (:n, '', '2026-01-01')"), {"n": name})
    upgrade(url)
    with engine.connect() as conn:
        rows = dict(conn.execute(text("SELECT username, site_admin FROM users")).all())
    engine.dispose()
    assert rows == {"admin": 1, "other": 0}
