"""Job submission, listing and cancellation (team-scoped)."""

from __future__ import annotations

from typing import Any

from pydantic import ValidationError
from sqlalchemy import and_, func, update
from sqlmodel import Session, select

from app.models import Job, JobState, ScenarioVersion
from app.models.base import utcnow
from app.problems import Problem, loc_path
from app.services import scenarios
from app.services.jobtypes import job_types, sample_estimate
from app.settings import Settings


def check_options(job_type: str, options: dict[str, Any]) -> dict[str, Any]:
    types = job_types()
    if job_type not in types:
        supported = ", ".join(sorted(types))
        raise Problem(422, f"unknown job type {job_type!r}; supported: {supported}",
                      title="Unknown job type",
                      errors=[{"path": "type", "message": f"must be one of: {supported}"}])
    try:
        return types[job_type].options.model_validate(options).model_dump(mode="json")
    except ValidationError as err:
        raise Problem(422, "invalid job options", errors=[
            {"path": loc_path(("options", *e["loc"])), "message": e["msg"]}
            for e in err.errors(include_url=False)]) from None


def check_samples(version: ScenarioVersion, settings: Settings) -> None:
    spec = scenarios.check_content(version.content, settings.max_scenario_bytes)
    n = sample_estimate(spec)
    if n > settings.max_samples:
        raise Problem(422, f"the scenario may produce {n} samples; the limit is "
                      f"{settings.max_samples} (raise simulation.output_step_s)",
                      errors=[{"path": "simulation.output_step_s",
                               "message": f"too small: up to {n} samples"}])


def submit(db: Session, settings: Settings, team_id: int, user_id: int, job_type: str,
           version_id: int, options: dict[str, Any]) -> Job:
    opts = check_options(job_type, options)
    version = scenarios.version_by_id(db, team_id, version_id)
    check_samples(version, settings)
    job = Job(team_id=team_id, type=job_type, scenario_version_id=version.id, options=opts,
              created_by=user_id, message="queued")
    db.add(job)
    db.commit()
    return job


def get(db: Session, team_id: int, job_id: int) -> Job:
    job = db.get(Job, job_id)
    if job is None or job.team_id != team_id:
        raise Problem(404, f"no job {job_id} in this team")
    return job


def search(db: Session, team_id: int, *, job_type: str | None, state: str | None,
           scenario: int | None, limit: int, offset: int) -> tuple[int, list[Job]]:
    stmt = select(Job).where(Job.team_id == team_id)
    if job_type:
        stmt = stmt.where(Job.type == job_type)
    if state:
        stmt = stmt.where(Job.state == state)
    if scenario:
        ids = select(ScenarioVersion.id).where(ScenarioVersion.scenario_id == scenario)
        stmt = stmt.where(Job.scenario_version_id.in_(ids))
    total = db.exec(select(func.count()).select_from(stmt.subquery())).one()
    rows = db.exec(stmt.order_by(Job.id.desc()).limit(limit).offset(offset)).all()
    return total, list(rows)


def request_cancel(db: Session, job: Job) -> Job:
    """Flag the job; a queued job is cancelled at once, a running one at its next check."""
    db.execute(update(Job).where(Job.id == job.id).values(cancel_requested=True))
    db.execute(update(Job).where(and_(Job.id == job.id, Job.state == JobState.queued.value))
               .values(state=JobState.cancelled.value, finished_at=utcnow(),
                       message="cancelled before start"))
    db.commit()
    db.refresh(job)
    return job
