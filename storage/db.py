"""Database engines and sessions: SQLite (WAL mode) or PostgreSQL, from one URL."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from sqlalchemy import event
from sqlalchemy.engine import Engine
from sqlmodel import Session, create_engine


def _sqlite_wal(dbapi_conn, _record) -> None:
    """WAL mode is a property of the file: set once, by the engine's first connection (setting
    it takes a lock; per-connection pragmas below do not)."""
    cur = dbapi_conn.cursor()
    cur.execute("PRAGMA journal_mode=WAL")
    cur.close()


def _sqlite_pragmas(dbapi_conn, _record) -> None:
    cur = dbapi_conn.cursor()
    cur.execute("PRAGMA synchronous=NORMAL")
    cur.execute("PRAGMA busy_timeout=10000")
    cur.execute("PRAGMA foreign_keys=ON")
    cur.close()


def make_engine(url: str) -> Engine:
    """An engine for ``url``; SQLite files get their folder created and WAL mode."""
    if url.startswith("sqlite"):
        path = url.split("///", 1)[-1]
        if path and path != ":memory:":
            Path(path).parent.mkdir(parents=True, exist_ok=True)
        # A local file has no connection limit: keep enough open for a few dozen concurrent
        # requests (an overflow connection is reopened per use) and never make a caller wait
        # for one (a checkout blocked on the event loop would stall every request).
        eng = create_engine(url, connect_args={"check_same_thread": False, "timeout": 10},
                            pool_size=32, max_overflow=-1)
        event.listen(eng, "first_connect", _sqlite_wal)
        event.listen(eng, "connect", _sqlite_pragmas)
        return eng
    if url.startswith("postgresql://"):
        url = "postgresql+psycopg://" + url[len("postgresql://"):]
    return create_engine(url, pool_pre_ping=True, pool_size=10, max_overflow=20)


def reads_inline(engine: Engine) -> bool:
    """Whether short reads may run on the event loop: on SQLite they are local calls (WAL
    readers never wait for writers), cheaper than a threadpool hop; a server is a socket away."""
    return engine.dialect.name == "sqlite"


@contextmanager
def session_scope(engine: Engine) -> Iterator[Session]:
    """A session that commits on success and rolls back on error."""
    with Session(engine, expire_on_commit=False) as session:
        try:
            yield session
            session.commit()
        except BaseException:
            session.rollback()
            raise
