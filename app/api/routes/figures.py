"""Dashboard figures of a result, built server-side from the downsampled series."""

from __future__ import annotations

import gzip
import hashlib
import logging
import time
import zlib
from typing import Annotated, Any

from fastapi import APIRouter, Depends, Request
from fastapi.responses import Response
from pydantic import BaseModel
from sqlmodel import Session

from app.api.deps import DB, CallerDep, Id, SettingsDep, TimeQuery, samples_query
from app.api.openapi import problem_responses
from app.problems import Problem
from app.services import jobs as jobs_svc
from app.services import results as svc
from app.services.figcache import GZIP_MIN_BYTES, BytesCache, Entry, accepts_gzip
from contract.settings import Settings
from presentation import dashboard
from storage.artifacts import ArtifactStore
from storage.models import Artifact, ScenarioVersion

router = APIRouter(prefix="/results", tags=["results"])
log = logging.getLogger(__name__)


def figure_cache(request: Request) -> BytesCache:
    """The app's cache of built figures by (job, type, scenario version, series sha256, t0, t1,
    n, figures version): a result and a scenario version never change, so an entry stays right
    until evicted. One per app (ids are per database)."""
    state = request.app.state
    if getattr(state, "figures", None) is None:
        state.figures = BytesCache()
    return state.figures


class FigureOut(BaseModel):
    title: str
    figure: dict[str, Any]


def _limits(db: Session, team_id: int, job_id: int) -> dict[str, float]:
    """Path limits of the scenario's optimization problem, drawn on the q and Qα plot."""
    job = jobs_svc.get(db, team_id, job_id)
    version = db.get(ScenarioVersion, job.scenario_version_id)
    return dashboard.path_limits(version.content if version else {})


def _build(db: Session, settings: Settings, team_id: int, job_id: int, result, job,
           rows: list[Artifact], t0: float | None, t1: float | None, n: int,
           timings: dict[str, float]) -> bytes:
    """The figures as JSON bytes; ``timings`` gets read, downsample, build and json (s)."""
    needed = dashboard.needed_files(job.type)
    files = {a.name: svc.artifact_path(settings, a) for a in rows if a.name in needed}
    for name in needed:
        if name not in files:
            raise Problem(404, f"job {job_id} has no artifact {name!r}")
    built = dashboard.result_figures(job.type, files, result.summary or {},
                                     _limits(db, team_id, job_id), t0, t1, n, timings)
    encoded = time.perf_counter()
    body = dashboard.encode(built)
    timings["json"] = time.perf_counter() - encoded
    return body


def stored_entry(settings: Settings, rows: list[Artifact], name: str, etag: str,
                 timings: dict[str, float]) -> Entry | None:
    """The gzipped figures the job stored as artifact ``name`` when it finished
    (``dashboard.write_figures``, the campaign's ``write_campaign_figures``), if any;
    ``timings`` gets ``stored`` (s)."""
    started = time.perf_counter()
    art = next((a for a in rows if a.name == name), None)
    if art is None:
        return None
    path = ArtifactStore(settings.artifact_root).resolve(art.path)
    try:
        gzipped = path.read_bytes()
        body = gzip.decompress(gzipped)
    except (OSError, EOFError, zlib.error):
        log.warning("stored figures %s unreadable; building them", path, exc_info=True)
        return None
    timings["stored"] = time.perf_counter() - started
    return Entry(body=body, etag=etag, _gzipped=gzipped)


def figure_etag(key: tuple) -> str:
    return f'"fig-{hashlib.sha256(repr(key).encode()).hexdigest()[:24]}"'


def respond(request: Request, entry: Entry, timings: dict[str, float]) -> Response:
    """``entry``'s JSON, gzipped when the client accepts it, with its ETag (a revalidation
    answers 304) and the ``Server-Timing`` of ``timings``."""
    headers = {"ETag": entry.etag, "Cache-Control": "private, no-cache",
               "Vary": "Accept-Encoding", "Server-Timing": _server_timing(timings)}
    if request.headers.get("if-none-match") == entry.etag:
        return Response(status_code=304, headers=headers)
    if len(entry.body) >= GZIP_MIN_BYTES and accepts_gzip(request.headers.get("accept-encoding")):
        gz_started = time.perf_counter()
        body = entry.gzipped()
        timings["gzip"] = time.perf_counter() - gz_started
        headers["Server-Timing"] = _server_timing(timings)
        return Response(body, media_type="application/json",
                        headers={**headers, "Content-Encoding": "gzip"})
    return Response(entry.body, media_type="application/json", headers=headers)


def _server_timing(timings: dict[str, float]) -> str:
    return ", ".join(f"{k};dur={v * 1000:.1f}" for k, v in timings.items())


@router.get("/{job_id:int}/figures", response_model=list[FigureOut],
            responses=problem_responses(410))
def figures(job_id: Id, request: Request, db: DB, c: CallerDep, settings: SettingsDep,
            t0: TimeQuery = None, t1: TimeQuery = None,
            n: Annotated[int, Depends(samples_query(2000))] = 2000) -> Response:
    """``[{title, figure}]``: Plotly figures of the series between ``t0`` and ``t1`` (s),
    downsampled to about ``n`` points; time traces carry ``meta.channel`` and ``meta.scale``.

    A result never changes: its figures are built once per window and kept in memory, sent
    gzipped when the client accepts it, with an ETag (a revalidation answers 304). The figures
    of the whole run that the job stored when it finished (``dashboard.write_figures``) are
    read, not built. The ``Server-Timing`` header splits the time: read, downsample, build and
    json on a miss, ``stored`` for stored figures, ``cache`` on a hit."""
    started = time.perf_counter()
    result, rows = svc.get(db, c.team_id, job_id)  # 404 outside the caller's team
    job = jobs_svc.get(db, c.team_id, job_id)
    series_sha = next((a.sha256 for a in rows if a.name == svc.SERIES_FILE), None)
    key = (job_id, job.type, job.scenario_version_id, series_sha, t0, t1, n,
           dashboard.FIGURES_VERSION)
    cache = figure_cache(request)
    entry = cache.get(key)
    timings: dict[str, float] = {}
    if entry is None:
        etag = figure_etag(key)
        whole = t0 is None and t1 is None
        entry = stored_entry(settings, rows, dashboard.artifact_name(n), etag, timings) \
            if whole else None
        if entry is None:
            entry = Entry(body=_build(db, settings, c.team_id, job_id, result, job, rows, t0,
                                      t1, n, timings), etag=etag)
        entry = cache.put(key, entry)
    else:
        timings["cache"] = time.perf_counter() - started
    return respond(request, entry, timings)
