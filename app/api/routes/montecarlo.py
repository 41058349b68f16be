"""Monte Carlo campaigns while they run: counters and partial statistics of finished chunks."""

from __future__ import annotations

import time
from typing import Any

from fastapi import APIRouter, Request
from fastapi.responses import Response

from app.api.deps import DB, CallerDep, Id, SettingsDep
from app.api.openapi import problem_responses
from app.api.routes.figures import figure_cache, figure_etag, respond, stored_entry
from app.problems import Problem
from app.services import jobs as jobs_svc
from app.services import montecarlo as svc
from app.services import results as results_svc
from app.services.figcache import Entry
from storage.models import ScenarioVersion

router = APIRouter(prefix="/jobs", tags=["jobs"])


@router.get("/{job_id:int}/montecarlo")
def campaign(job_id: Id, db: DB, c: CallerDep) -> dict[str, Any]:
    """Samples and chunks done, and the running mean and σ of each scalar output over the
    chunks finished so far (``partial``). The merged statistics are in ``/results/{id}``."""
    job = jobs_svc.get(db, c.team_id, job_id)
    if job.type != "montecarlo":
        raise Problem(404, f"job {job_id} is not a montecarlo job")
    status = svc.campaign_status(db, job_id)
    if status is None:
        status = {"samples_total": int(job.options.get("samples") or 0), "samples_done": 0,
                  "chunks_total": 0, "chunks_done": 0, "partial": {}}
    return {"job_id": job_id, "state": job.state, **status}


@router.get("/{job_id:int}/montecarlo/figures", responses=problem_responses(410))
def campaign_figures(job_id: Id, request: Request, db: DB, c: CallerDep,
                     settings: SettingsDep) -> Response:
    """``[{title, figure}]`` of a finished campaign: histograms, scatter matrix, injection
    dispersion ellipses, envelopes vs time and tornado charts (the figures of its report.html).
    The aggregation stored them (``presentation.campaign_figures``): they are answered as
    stored, gzipped when the client accepts it, with an ETag; a campaign stored without them
    has them built from its samples, envelopes and summary, once per app."""
    from presentation import campaign_figures as figs
    from presentation.dashboard import FIGURES_VERSION, encode

    started = time.perf_counter()
    job = jobs_svc.get(db, c.team_id, job_id)
    if job.type != "montecarlo":
        raise Problem(404, f"job {job_id} is not a montecarlo job")
    _, rows = results_svc.get(db, c.team_id, job_id)
    key = ("montecarlo", job_id, job.scenario_version_id, FIGURES_VERSION)
    cache = figure_cache(request)
    entry = cache.get(key)
    timings: dict[str, float] = {}
    if entry is None:
        etag = figure_etag(key)
        entry = stored_entry(settings, rows, figs.CAMPAIGN_FIGURES, etag, timings)
        if entry is None:
            files = {n: results_svc.artifact_path(settings, results_svc.artifact(
                db, c.team_id, job_id, n)) for n in figs.NEEDED}
            version = db.get(ScenarioVersion, job.scenario_version_id)
            built = figs.campaign_figures(files, figs.report_outputs(version.content
                                                                     if version else None))
            entry = Entry(body=encode(built), etag=etag)
            timings["build"] = time.perf_counter() - started
        entry = cache.put(key, entry)
    else:
        timings["cache"] = time.perf_counter() - started
    return respond(request, entry, timings)
