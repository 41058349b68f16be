"""Server-Sent Events of a job's progress, polled from its row until a terminal state."""

from __future__ import annotations

import asyncio
import json
import time
from collections.abc import AsyncIterator

from fastapi import Request
from sqlmodel import Session
from starlette.concurrency import run_in_threadpool

from app.api.schemas.jobs import JobOut
from app.models import TERMINAL_STATES, Job

POLL_S = 0.2
KEEPALIVE_S = 15.0


def _snapshot(engine, job_id: int) -> dict | None:
    with Session(engine) as db:
        job = db.get(Job, job_id)
        return None if job is None else JobOut(**job.model_dump()).model_dump(mode="json")


def _event(name: str, data: dict) -> str:
    return f"event: {name}\ndata: {json.dumps(data)}\n\n"


async def job_events(request: Request, job_id: int) -> AsyncIterator[str]:
    engine = request.app.state.engine
    last, quiet_since = None, time.monotonic()
    yield "retry: 1000\n\n"
    while True:
        snap = await run_in_threadpool(_snapshot, engine, job_id)
        if snap is None:
            yield _event("end", {"id": job_id, "state": "missing"})
            return
        key = (snap["state"], snap["progress"], snap["message"], snap["attempts"])
        if key != last:
            last, quiet_since = key, time.monotonic()
            yield _event("progress", snap)
        if snap["state"] in TERMINAL_STATES:
            yield _event("end", snap)
            return
        if time.monotonic() - quiet_since > KEEPALIVE_S:
            quiet_since = time.monotonic()
            yield ": keep-alive\n\n"
        if await request.is_disconnected():
            return
        await asyncio.sleep(POLL_S)
