"""Shared fixtures: real PostgreSQL and Redis on 127.0.0.1, or skip (fail when CI=true)."""

from __future__ import annotations

import os
import secrets

import pytest

PG_ADMIN_URL = os.environ.get("ASCENT_TEST_PG", "postgresql+psycopg://postgres@127.0.0.1:5432/test")
REDIS_URL = os.environ.get("ASCENT_TEST_REDIS", "redis://127.0.0.1:6379/0")


def service_unavailable(reason: str) -> None:
    """Skip with ``reason`` on a laptop; fail under CI=true, where nothing skips silently."""
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(f"required service unavailable (CI=true): {reason}")
    pytest.skip(reason)


@pytest.fixture(scope="session")
def postgres_url():
    """A fresh PostgreSQL database for this test session, dropped at the end."""
    from sqlalchemy import create_engine, text

    admin = create_engine(PG_ADMIN_URL, isolation_level="AUTOCOMMIT")
    try:
        with admin.connect() as conn:
            conn.execute(text("SELECT 1"))
    except Exception as err:
        admin.dispose()
        service_unavailable(f"PostgreSQL not reachable at {PG_ADMIN_URL}: {err}")
    name = f"ascent_test_{secrets.token_hex(4)}"
    with admin.connect() as conn:
        conn.execute(text(f'CREATE DATABASE "{name}"'))
    yield PG_ADMIN_URL.rsplit("/", 1)[0] + f"/{name}"
    with admin.connect() as conn:
        conn.execute(text(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)'))
    admin.dispose()


@pytest.fixture(scope="session")
def redis_url():
    import redis

    client = redis.Redis.from_url(REDIS_URL, socket_connect_timeout=2)
    try:
        client.ping()
    except Exception as err:
        service_unavailable(f"Redis not reachable at {REDIS_URL}: {err}")
    finally:
        client.close()
    return REDIS_URL
