"""Server-Sent Events of a job's progress, polled from its row until a terminal state."""

from __future__ import annotations

import asyncio
import json
import time
from collections.abc import AsyncIterator

from fastapi import Request
from sqlmodel import Session, select
from starlette.concurrency import run_in_threadpool

from app.api.schemas.jobs import JobOut
from storage.models import TERMINAL_STATES, Job, ScenarioVersion

POLL_S = 0.2
KEEPALIVE_S = 15.0


def _snapshot(engine, job_id: int, place: dict | None = None) -> dict | None:
    """The job as JobOut JSON; ``place`` (its ``scenario_id`` and ``scenario_version``) is read
    once, on the first snapshot, and then passed back in."""
    with Session(engine) as db:
        job = db.get(Job, job_id)
        if job is None:
            return None
        if place is None:
            row = db.exec(select(ScenarioVersion.scenario_id, ScenarioVersion.number)
                          .where(ScenarioVersion.id == job.scenario_version_id)).first()
            place = {"scenario_id": row[0] if row else None,
                     "scenario_version": row[1] if row else None}
        return JobOut(**job.model_dump(), **place).model_dump(mode="json")


def _event(name: str, data: dict) -> str:
    return f"event: {name}\ndata: {json.dumps(data)}\n\n"


async def job_events(request: Request, job_id: int) -> AsyncIterator[str]:
    engine = request.app.state.engine
    last, quiet_since, place = None, time.monotonic(), None
    yield "retry: 1000\n\n"
    while True:
        snap = await run_in_threadpool(_snapshot, engine, job_id, place)
        if snap is None:
            yield _event("end", {"id": job_id, "state": "missing"})
            return
        place = {"scenario_id": snap["scenario_id"], "scenario_version": snap["scenario_version"]}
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
