"""The loads job type: registered with its options, run in-process by the worker adapter, its
files stored as artifacts and its load-indicator verdicts in its summary, the
scenario's requirements checked on its trajectory as the result's verdicts."""

from __future__ import annotations

import json

import pytest
from sqlmodel import Session, select

from contract.jobtypes import JOB_TYPES
from contract.options import LoadsOptions
from storage.models import Artifact, Job, Result
from support.accounts import make_member
from support.jobs import DONE, make_job
from support.scenarios import small
from worker.execute import execute_job


def _job(engine, team_id, content, job_type="loads") -> int:
    return make_job(engine, team_id, content, job_type)


def test_loads_job_type_is_registered():
    jt = JOB_TYPES["loads"]
    assert jt.options is LoadsOptions and LoadsOptions().dof == 3
    with pytest.raises(ValueError):
        LoadsOptions.model_validate({"dof": 6})


def test_loads_job_writes_files_and_verdicts(fs_settings, engine_of):
    engine = engine_of(fs_settings)
    m = make_member(engine)
    job_id = _job(engine, m.team_id, small())
    assert execute_job(engine, fs_settings, job_id) in DONE
    out = fs_settings.artifact_root / str(m.team_id) / str(job_id)
    names = {p.name for p in out.iterdir()}
    assert names >= {"loads.parquet", "envelopes.parquet", "stations.csv", "summary.json",
                     "trajectory.parquet", "trajectory.mat"}
    with Session(engine) as db:
        result = db.exec(select(Result).where(Result.job_id == job_id)).one()
        stored = {a.name for a in db.exec(select(Artifact).where(
            Artifact.result_id == result.id)).all()}
        assert db.get(Job, job_id).progress == 1.0
    assert stored >= set(JOB_TYPES["loads"].artifacts)  # the files the table says it writes
    summary = json.loads((out / "summary.json").read_text())
    assert 0 < summary["max_indicator"] < 1
    assert result.summary["max_indicator"] == pytest.approx(summary["max_indicator"])
    assert result.summary["events"][0]["name"] == "lift-off"
    assert [v["name"] for v in summary["verdicts"]][0] == "load indicator"
    assert all(v["passed"] for v in summary["verdicts"])
    # the result's verdicts: the scenario's requirements, checked on the trajectory
    assert [v["name"] for v in result.verdicts] == [r["name"] for r in small()["requirements"]]
    assert summary == result.summary  # summary.json holds what the row holds
    assert summary["trajectory"]["injection"]["perigee_alt_m"] > 100e3


def test_loads_job_without_a_loads_section_fails(fs_settings, engine_of):
    engine = engine_of(fs_settings)
    m = make_member(engine)
    content = small()
    content.pop("loads")
    job_id = _job(engine, m.team_id, content)
    assert execute_job(engine, fs_settings, job_id) == "failed"
    with Session(engine) as db:
        assert "no loads section" in db.get(Job, job_id).error
