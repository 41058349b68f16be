"""Monte Carlo campaigns while they run: counters and partial statistics of finished chunks."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter

from app.api.deps import DB, CallerDep, Id
from app.problems import Problem
from app.services import jobs as jobs_svc
from app.services import montecarlo as svc

router = APIRouter(prefix="/jobs", tags=["jobs"])


@router.get("/{job_id}/montecarlo")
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
