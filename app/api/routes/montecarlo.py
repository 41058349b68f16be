"""Monte Carlo campaigns while they run: counters and partial statistics of finished chunks."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter
from fastapi.responses import JSONResponse

from app.api.deps import DB, CallerDep, Id, SettingsDep
from app.api.openapi import problem_responses
from app.problems import Problem
from app.services import jobs as jobs_svc
from app.services import montecarlo as svc
from app.services import results as results_svc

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
def campaign_figures(job_id: Id, db: DB, c: CallerDep, settings: SettingsDep) -> JSONResponse:
    """``[{title, figure}]`` of a finished campaign: requirement probabilities, histograms,
    scatter matrix, injection dispersion ellipses, envelopes vs time and tornado charts (the
    figures of its report.html), built from its samples, envelopes and summary files."""
    import json

    import pyarrow.parquet as pq

    from app.figures.montecarlo import montecarlo_figures

    job = jobs_svc.get(db, c.team_id, job_id)
    if job.type != "montecarlo":
        raise Problem(404, f"job {job_id} is not a montecarlo job")

    def path(name: str):
        return results_svc.artifact_path(settings, results_svc.artifact(db, c.team_id, job_id,
                                                                        name))

    samples, envelopes = pq.read_table(path("samples.parquet")), pq.read_table(
        path("envelopes.parquet"))
    units = {f.name: (f.metadata or {}).get(b"unit", b"").decode() for f in samples.schema}
    for f in envelopes.schema:
        units[f.name.rsplit(".p", 1)[0]] = (f.metadata or {}).get(b"unit", b"").decode()
    summary = json.loads(path("summary.json").read_text())
    figures = montecarlo_figures(samples.to_pydict(), units, summary, envelopes.to_pydict())
    return JSONResponse([{"title": t, "figure": f} for t, f in figures])
