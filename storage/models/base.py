"""Column helpers shared by the tables."""

from __future__ import annotations

from datetime import UTC, datetime


def utcnow() -> datetime:
    """Aware UTC now (SQLModel stores datetimes in UTC on SQLite and PostgreSQL)."""
    return datetime.now(UTC)
