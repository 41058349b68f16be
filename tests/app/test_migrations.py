"""Migrations build exactly the tables of the models, and go down and up again."""

from __future__ import annotations

from alembic.autogenerate import compare_metadata
from alembic.migration import MigrationContext
from sqlmodel import SQLModel

import storage.models  # noqa: F401
from storage.db import make_engine
from storage.migrate import downgrade, upgrade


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


def test_duplicate_names_renamed_then_unique(tmp_path):
    """Migration 0006 (unique scenario names): a team's duplicate live names become
    "name (2)", "name (3)" (skipping a name taken), the oldest keeps its name, deleted
    scenarios and other teams are untouched; then the index refuses a new duplicate."""
    import pytest
    from sqlalchemy import text
    from sqlalchemy.exc import IntegrityError

    url = f"sqlite:///{tmp_path / 'u.db'}"
    upgrade(url, "0005")
    engine = make_engine(url)
    rows = [(1, "a", None), (1, "a", None), (1, "a (2)", None), (1, "a", None),
            (1, "a", "2026-01-02"), (2, "a", None)]
    with engine.begin() as conn:
        conn.execute(text("INSERT INTO teams (id, name, created_at) VALUES (1, 't1', '2026-01-01'), "
                          "(2, 't2', '2026-01-01')"))
        for team, name, deleted in rows:
            conn.execute(text("INSERT INTO scenarios (team_id, name, latest_version, created_at, "
                              "updated_at, deleted_at) VALUES (:t, :n, 0, '2026-01-01', "
                              "'2026-01-01', :d)"), {"t": team, "n": name, "d": deleted})
    upgrade(url)
    with engine.connect() as conn:
        names = [r[0] for r in conn.execute(text("SELECT name FROM scenarios ORDER BY id"))]
    assert names == ["a", "a (3)", "a (2)", "a (4)", "a", "a"]
    with pytest.raises(IntegrityError), engine.begin() as conn:
        conn.execute(text("INSERT INTO scenarios (team_id, name, latest_version, created_at, "
                          "updated_at) VALUES (1, 'a', 0, '2026-01-01', '2026-01-01')"))
    engine.dispose()
