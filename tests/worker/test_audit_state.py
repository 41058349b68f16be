"""A job whose result has an error finding of the flight audit ends succeeded_with_findings:
a job that ended is not yet a physical result (issue 18, engine.audit)."""

from __future__ import annotations

from sqlmodel import Session, select

from app.models import Job, Result
from support.accounts import make_member
from support.jobs import make_job
from support.scenarios import small
from worker.execute import execute_job, final_state


def test_a_job_with_an_audit_error_ends_succeeded_with_findings(fs_settings, engine_of):
    """The small example with a 1 kPa path limit on q: its ascent (max q about 40 kPa) exceeds
    the scenario's own limit, which is an error finding, so the job is not a plain success."""
    engine = engine_of(fs_settings)
    m = make_member(engine)
    content = small()
    content["optimization"]["path"] = {"max_q_Pa": 1000.0}
    job_id = make_job(engine, m.team_id, content)
    assert execute_job(engine, fs_settings, job_id) == "succeeded_with_findings"
    with Session(engine) as db:
        job = db.get(Job, job_id)
        result = db.exec(select(Result).where(Result.job_id == job_id)).one()
    assert job.state == "succeeded_with_findings" and job.progress == 1.0
    assert "limit_exceeded" in job.message
    errors = [f for f in result.summary["audit"] if f["severity"] == "error"]
    assert [f["channel"] for f in errors if f["code"] == "limit_exceeded"] == ["q_Pa"]
    assert execute_job(engine, fs_settings, job_id) == "skipped"  # a terminal state


def test_final_state_reads_results_and_campaigns():
    """Warnings and information leave a job succeeded; an error finding, or a campaign with a
    sample that has one, does not."""
    warn = {"audit": [{"severity": "warning", "code": "target_missed"}]}
    assert final_state(warn)[0].value == "succeeded"
    assert final_state({"points": 3})[0].value == "succeeded"  # a result without an audit
    err = {"audit": [{"severity": "error", "code": "no_orbit"}]}
    assert final_state(err) == (final_state(err)[0], "done; audit errors: no_orbit")
    assert final_state(err)[0].value == "succeeded_with_findings"
    campaign = {"audit": {"samples": 50, "samples_with_errors": 3}}
    assert final_state(campaign)[0].value == "succeeded_with_findings"
    assert final_state({"audit": {"samples": 50, "samples_with_errors": 0}})[0].value == \
        "succeeded"
