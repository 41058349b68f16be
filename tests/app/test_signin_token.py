"""A one-time sign-in link signs in once, however many redeem it at the same moment."""

from __future__ import annotations

import threading
from concurrent.futures import ThreadPoolExecutor

import httpx
from sqlmodel import Session

from app.services import accounts
from app.services.bootstrap import signin_token
from support.live import live_api

N = 20


def test_concurrent_redemptions_give_one_session(settings, db_engine):
    """Twenty clients redeem one token at once (a barrier releases them together): exactly one
    is signed in (303 and a working session cookie), the other nineteen get 401. Measured
    before the redemption became one ``DELETE ... RETURNING``: 1 to 18 sessions on PostgreSQL."""
    with Session(db_engine) as db:
        user = accounts.create_user(db, f"once-{settings.var_dir.parent.name}"[:100])
        db.commit()
        user_id = user.id
    token = signin_token(db_engine, settings.secret, user_id)
    barrier = threading.Barrier(N)
    with live_api(settings) as base:
        def redeem(_k: int) -> tuple[int, str | None]:
            with httpx.Client(base_url=base) as c:
                barrier.wait(10)
                r = c.get(f"/api/v1/auth/token-login?token={token}", follow_redirects=False)
                return r.status_code, r.cookies.get("ascent_session")

        with ThreadPoolExecutor(N) as pool:
            answers = list(pool.map(redeem, range(N)))
        statuses = sorted(s for s, _ in answers)
        assert statuses == [303] + [401] * (N - 1), statuses
        cookie = next(c for s, c in answers if s == 303)
        with httpx.Client(base_url=base, cookies={"ascent_session": cookie}) as c:
            assert c.get("/api/v1/auth/me").json()["id"] == user_id
