"""Jobs: submit, list, read, cancel, and follow progress as Server-Sent Events."""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Query, Request
from fastapi.responses import StreamingResponse
from sqlmodel import Session, select
from starlette.concurrency import run_in_threadpool

from app.api.deps import DB, MAX_ID, Caller, CallerDep, EditorDep, Id, Limit, Offset
from app.api.schemas.jobs import JobIn, JobOut, JobPage
from app.api.sse import job_events
from app.models import Job, JobState, ScenarioVersion
from app.services import jobs as svc
from app.services.jobtypes import job_types

router = APIRouter(prefix="/jobs", tags=["jobs"])


@router.get("/types")
def list_types() -> dict[str, str]:
    """Supported job types and what they do."""
    return {name: t.description for name, t in job_types().items()}


def _submit(state, c: Caller, body: JobIn) -> dict[str, Any]:
    with state.write_gate, Session(state.engine, expire_on_commit=False) as db:
        job = svc.submit(db, state.settings, c.team_id, c.user.id, body.type,
                         body.scenario_version, body.options, state.validated)
    state.dispatcher.enqueue(job["id"])
    return job


def _out(db: Session, rows: list[Job]) -> list[JobOut]:
    """The jobs with the scenario id and version number of the versions they ran."""
    ids = {r.scenario_version_id for r in rows}
    refs = {vid: (sid, number) for vid, sid, number in db.exec(
        select(ScenarioVersion.id, ScenarioVersion.scenario_id, ScenarioVersion.number)
        .where(ScenarioVersion.id.in_(ids)))} if ids else {}
    out = []
    for r in rows:
        scenario_id, number = refs.get(r.scenario_version_id, (None, None))
        out.append(JobOut(**r.model_dump(), scenario_id=scenario_id, scenario_version=number))
    return out


@router.post("", status_code=201)
async def submit(body: JobIn, request: Request, c: EditorDep) -> JobOut:
    """Validate and enqueue. A hot route: one threadpool hop for the SQL and the broker (a
    plain ``def`` route takes two, FastAPI validates its response in the threadpool too)."""
    return JobOut(**await run_in_threadpool(_submit, request.app.state, c, body))


@router.get("")
def list_jobs(db: DB, c: CallerDep,
              type: Annotated[str | None, Query(max_length=40)] = None,
              state: JobState | None = None,
              scenario: Annotated[int | None, Query(ge=1, le=MAX_ID)] = None,
              limit: Limit = 50, offset: Offset = 0) -> JobPage:
    total, rows = svc.search(db, c.team_id, job_type=type, state=state.value if state else None,
                             scenario=scenario, limit=limit, offset=offset)
    return JobPage(total=total, limit=limit, offset=offset,
                   items=_out(db, rows))


@router.get("/{job_id}")
def read(job_id: Id, db: DB, c: CallerDep) -> JobOut:
    return _out(db, [svc.get(db, c.team_id, job_id)])[0]


@router.post("/{job_id}/cancel", status_code=202)
def cancel(job_id: Id, db: DB, c: EditorDep) -> JobOut:
    job = svc.get(db, c.team_id, job_id)
    if job.state in (JobState.queued.value, JobState.running.value):
        job = svc.request_cancel(db, job)
    return _out(db, [job])[0]


@router.get("/{job_id}/events", response_class=StreamingResponse,
            responses={200: {"content": {"text/event-stream": {}}}})
def events(job_id: Id, request: Request, db: DB, c: CallerDep) -> StreamingResponse:
    """``event: progress`` with the job as JSON on each change, then ``event: end``."""
    svc.get(db, c.team_id, job_id)
    return StreamingResponse(job_events(request, job_id), media_type="text/event-stream",
                             headers={"Cache-Control": "no-cache", "X-Accel-Buffering": "no"})
