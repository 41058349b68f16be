"""Jobs: submit, list, read, cancel, and follow progress as Server-Sent Events."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Query, Request
from fastapi.responses import StreamingResponse
from sqlmodel import Session, select

from app.api.deps import (
    DB,
    MAX_ID,
    CallerDep,
    EditorDep,
    Id,
    Limit,
    Offset,
    SettingsDep,
)
from app.api.openapi import problem_responses
from app.api.schemas.jobs import JobIn, JobOut, JobPage, JobTypeOut
from app.api.sse import job_events
from app.services import jobs as svc
from app.services.jobtypes import JobTypeName, type_schemas
from app.services.submissions import Submission
from contract.settings import resolve_maxima
from storage.models import Job, JobState, ScenarioVersion

router = APIRouter(prefix="/jobs", tags=["jobs"])


@router.get("/types")
def list_types(settings: SettingsDep) -> dict[str, JobTypeOut]:
    """Supported job types: what each does, and the JSON Schema of its ``options`` (titles,
    descriptions, bounds, defaults; ``scenario_default`` names the scenario field a default
    comes from), from which the UI builds its run dialog."""
    return {name: JobTypeOut(**resolve_maxima(t, settings)) for name, t in type_schemas().items()}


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


@router.post("", status_code=201, responses=problem_responses(404, 503))
async def submit(body: JobIn, request: Request, c: EditorDep) -> JobOut:
    """Validate, store and enqueue (needs the editor role); a 503 with ``Retry-After`` when
    the job queue does not take the job. Concurrent submissions are written together
    (``app.services.submissions``)."""
    sub = Submission(c.team_id, c.user.id, body.type, body.scenario_version, body.options)
    return JobOut(**await request.app.state.submissions.submit(sub))


@router.get("")
def list_jobs(db: DB, c: CallerDep,
              type: JobTypeName | None = None,
              state: JobState | None = None,
              scenario: Annotated[int | None, Query(ge=1, le=MAX_ID)] = None,
              limit: Limit = 50, offset: Offset = 0) -> JobPage:
    total, rows = svc.search(db, c.team_id, job_type=type, state=state.value if state else None,
                             scenario=scenario, limit=limit, offset=offset)
    return JobPage(total=total, limit=limit, offset=offset,
                   items=_out(db, rows))


@router.get("/{job_id:int}")
def read(job_id: Id, db: DB, c: CallerDep) -> JobOut:
    return _out(db, [svc.get(db, c.team_id, job_id)])[0]


@router.post("/{job_id:int}/cancel", status_code=202)
def cancel(job_id: Id, db: DB, c: EditorDep) -> JobOut:
    job = svc.get(db, c.team_id, job_id)
    if job.state in (JobState.queued.value, JobState.running.value):
        job = svc.request_cancel(db, job)
    return _out(db, [job])[0]


@router.get("/{job_id:int}/events", response_class=StreamingResponse,
            responses={200: {"content": {"text/event-stream": {}}}})
def events(job_id: Id, request: Request, db: DB, c: CallerDep) -> StreamingResponse:
    """``event: progress`` with the job as JSON on each change, then ``event: end``."""
    svc.get(db, c.team_id, job_id)
    return StreamingResponse(job_events(request, job_id), media_type="text/event-stream",
                             headers={"Cache-Control": "no-cache", "X-Accel-Buffering": "no"})
