"""Results: summary and verdicts, downsampled series, artifact downloads."""

from __future__ import annotations

from typing import Annotated, Literal

from fastapi import APIRouter, Depends, Query
from fastapi import Path as PathParam
from fastapi.responses import FileResponse

from app.api.deps import DB, CallerDep, Id, SettingsDep, TimeQuery, samples_query
from app.api.openapi import problem_responses
from app.api.schemas.results import ArtifactOut, ResultOut, SeriesOut
from app.services import results as svc

router = APIRouter(prefix="/results", tags=["results"])


@router.get("/{job_id:int}")
def read(job_id: Id, db: DB, c: CallerDep) -> ResultOut:
    result, artifacts = svc.get(db, c.team_id, job_id)
    return ResultOut(job_id=job_id, summary=result.summary, verdicts=result.verdicts,
                     artifacts=[svc.artifact_out(job_id, a) for a in artifacts])


@router.get("/{job_id:int}/series", responses=problem_responses(410))
def series(job_id: Id, db: DB, c: CallerDep, settings: SettingsDep,
           channels: Annotated[str | None, Query(max_length=4000,
                                                 description="comma-separated; default all")] = None,
           t0: TimeQuery = None, t1: TimeQuery = None,
           n: Annotated[int, Depends(samples_query(1000))] = 1000,
           method: Literal["minmax", "lttb"] = "minmax") -> SeriesOut:
    """Channels between ``t0`` and ``t1`` (s), downsampled to about ``n`` points."""
    names = [s.strip() for s in channels.split(",") if s.strip()] if channels else None
    data, units, descriptions = svc.series(db, settings, c.team_id, job_id, names, t0, t1, n,
                                           method)
    return SeriesOut(job_id=job_id, method=method, n=len(data["time_s"]), units=units,
                     descriptions=descriptions, series=data)


@router.get("/{job_id:int}/artifacts")
def artifacts(job_id: Id, db: DB, c: CallerDep) -> list[ArtifactOut]:
    _, rows = svc.get(db, c.team_id, job_id)
    return [svc.artifact_out(job_id, a) for a in rows]


@router.get("/{job_id:int}/artifacts/{name}", response_class=FileResponse,
            responses={200: {"content": {"application/octet-stream": {}, "text/html": {}}},
                       **problem_responses(410)})
def download(job_id: Id, name: Annotated[str, PathParam(max_length=100)], db: DB,
             c: CallerDep, settings: SettingsDep) -> FileResponse:
    art = svc.artifact(db, c.team_id, job_id, name)
    path = svc.artifact_path(settings, art)
    if svc.is_report(art.name):  # opens in the browser, sandboxed: it reaches nothing
        return FileResponse(path, filename=art.name, media_type="text/html",
                            content_disposition_type="inline",
                            headers={"X-Content-SHA256": art.sha256,
                                     "Content-Security-Policy": svc.REPORT_CSP,
                                     "X-Content-Type-Options": "nosniff"})
    return FileResponse(path, filename=art.name, media_type=svc.media_type(art.name),
                        headers={"X-Content-SHA256": art.sha256})
