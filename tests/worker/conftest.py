"""Worker fixtures: settings per broker (filesystem + SQLite, Redis + PostgreSQL)."""

from __future__ import annotations

import secrets

import pytest
from sqlalchemy import update
from sqlmodel import Session

from contract.settings import Settings
from storage.db import make_engine
from storage.migrate import upgrade
from storage.models import Job


def _settings(tmp_path, database_url: str, broker_url: str) -> Settings:
    return Settings(var_dir=tmp_path / "var", database_url=database_url, broker_url=broker_url,
                    queue=f"ascent-test-{secrets.token_hex(4)}", heartbeat_interval_s=0.3,
                    heartbeat_timeout_s=5.0, reaper_interval_s=1.0, max_attempts=3,
                    job_time_limit_s=300)


@pytest.fixture
def fs_settings(tmp_path):
    s = _settings(tmp_path, f"sqlite:///{tmp_path / 'ascent.db'}", "filesystem://")
    upgrade(s.database_url)
    return s


@pytest.fixture
def redis_settings(tmp_path, redis_url, postgres_url):
    """Redis and the session's PostgreSQL database, which the tests share: the live jobs an
    earlier test left are ended first, or this test's worker would run them (its reaper
    publishes queued jobs again, ``worker.outbox``)."""
    upgrade(postgres_url)
    engine = make_engine(postgres_url)
    with Session(engine) as db:
        db.execute(update(Job).where(Job.state.in_(("queued", "running"))).values(
            state="cancelled", message="left by an earlier test"))
        db.commit()
    engine.dispose()
    return _settings(tmp_path, postgres_url, redis_url)


@pytest.fixture(params=["filesystem", "redis"])
def broker_settings(request):
    return request.getfixturevalue("fs_settings" if request.param == "filesystem"
                                   else "redis_settings")


@pytest.fixture
def engine_of():
    engines = []

    def make(settings):
        engines.append(make_engine(settings.database_url))
        return engines[-1]

    yield make
    for e in engines:
        e.dispose()
