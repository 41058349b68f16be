"""Results: summary and verdicts, downsampled series, artifact downloads."""

from __future__ import annotations

from typing import Annotated, Literal

from fastapi import APIRouter, Query
from fastapi import Path as PathParam
from fastapi.responses import FileResponse

from app.api.deps import DB, CallerDep, Id, SettingsDep
from app.api.schemas.results import ArtifactOut, ResultOut, SeriesOut
from app.problems import Problem
from app.services import results as svc

router = APIRouter(prefix="/results", tags=["results"])


@router.get("/{job_id}")
def read(job_id: Id, db: DB, c: CallerDep) -> ResultOut:
    result, artifacts = svc.get(db, c.team_id, job_id)
    return ResultOut(job_id=job_id, summary=result.summary, verdicts=result.verdicts,
                     artifacts=[svc.artifact_out(job_id, a) for a in artifacts])


@router.get("/{job_id}/series")
def series(job_id: Id, db: DB, c: CallerDep, settings: SettingsDep,
           channels: Annotated[str | None, Query(max_length=4000,
                                                 description="comma-separated; default all")] = None,
           t0: Annotated[float | None, Query(allow_inf_nan=False)] = None,
           t1: Annotated[float | None, Query(allow_inf_nan=False)] = None,
           n: Annotated[int, Query(ge=3)] = 1000,
           method: Literal["minmax", "lttb"] = "minmax") -> SeriesOut:
    """Channels between ``t0`` and ``t1`` (s), downsampled to about ``n`` points."""
    if n > settings.max_samples:
        raise Problem(422, f"n = {n} exceeds the limit of {settings.max_samples} samples",
                      errors=[{"path": "n", "message": f"must be <= {settings.max_samples}"}])
    names = [s.strip() for s in channels.split(",") if s.strip()] if channels else None
    data, units, descriptions = svc.series(db, settings, c.team_id, job_id, names, t0, t1, n,
                                           method)
    return SeriesOut(job_id=job_id, method=method, n=len(data["time_s"]), units=units,
                     descriptions=descriptions, series=data)


@router.get("/{job_id}/artifacts")
def artifacts(job_id: Id, db: DB, c: CallerDep) -> list[ArtifactOut]:
    _, rows = svc.get(db, c.team_id, job_id)
    return [svc.artifact_out(job_id, a) for a in rows]


@router.get("/{job_id}/artifacts/{name}", response_class=FileResponse,
            responses={200: {"content": {"application/octet-stream": {}, "text/html": {}}}})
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
