"""API fixtures: the app on a migrated SQLite or PostgreSQL database (both, by parameter)."""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient

from app.main import create_app
from contract.settings import Settings
from storage.db import make_engine
from storage.migrate import upgrade


@pytest.fixture(scope="session")
def sqlite_url(tmp_path_factory):
    path = tmp_path_factory.mktemp("db") / "ascent.db"
    return f"sqlite:///{path}"


@pytest.fixture(scope="session", params=["sqlite", "postgres"])
def database_url(request):
    """A migrated database; each backend once per session."""
    url = request.getfixturevalue("sqlite_url" if request.param == "sqlite" else "postgres_url")
    upgrade(url)
    return url


@pytest.fixture
def settings(database_url, tmp_path):
    return Settings(var_dir=tmp_path / "var", database_url=database_url,
                    max_request_bytes=300_000, max_scenario_bytes=200_000, max_samples=50_000)


@pytest.fixture
def client(settings):
    with TestClient(create_app(settings)) as c:
        yield c


@pytest.fixture
def db_engine(database_url):
    eng = make_engine(database_url)
    yield eng
    eng.dispose()


@pytest.fixture
def member(db_engine):
    """Factory: ``member(role="editor", team_id=None, site_admin=False)`` -> a Member with an
    API key."""
    from support.accounts import make_member

    return lambda role="editor", team_id=None, site_admin=False: make_member(
        db_engine, role, team_id, site_admin=site_admin)
