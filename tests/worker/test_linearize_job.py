"""The linearize job type: registered with its options, run in-process by the worker adapter,
its matrices, summary and trajectory stored as artifacts."""

from __future__ import annotations

import json

import numpy as np
import pytest
from sqlmodel import Session, select

from app.models import Artifact, Job, Result
from app.services.jobtypes import LinearizeOptions, job_types
from support.accounts import make_member
from support.jobs import make_job
from support.scenarios import small
from worker.execute import execute_job


def _job(engine, team_id, content, options) -> int:
    return make_job(engine, team_id, content, "linearize", options)


def test_linearize_job_type_is_registered():
    jt = job_types()["linearize"]
    assert jt.options is LinearizeOptions and LinearizeOptions().step_s == 5.0
    with pytest.raises(ValueError):
        LinearizeOptions.model_validate({"step_s": 0})
    with pytest.raises(ValueError):
        LinearizeOptions.model_validate({"dof": 3})


def test_linearize_job_writes_models_summary_and_trajectory(fs_settings, engine_of):
    engine = engine_of(fs_settings)
    m = make_member(engine)
    content = small()
    content["mission"]["max_duration_s"] = 30.0
    opts = LinearizeOptions(step_s=10.0, events=False).model_dump(mode="json")
    job_id = _job(engine, m.team_id, content, opts)
    state = execute_job(engine, fs_settings, job_id)
    with Session(engine) as db:
        assert state == "succeeded", db.get(Job, job_id).error
    out = fs_settings.artifact_root / str(m.team_id) / str(job_id)
    names = {p.name for p in out.iterdir()}
    assert names >= {"linear_models.npz", "linear_models.mat", "jacobian_models.npz",
                     "summary.json", "trajectory.parquet"}
    with Session(engine) as db:
        result = db.exec(select(Result).where(Result.job_id == job_id)).one()
        stored = {a.name for a in db.exec(select(Artifact).where(
            Artifact.result_id == result.id)).all()}
        assert db.get(Job, job_id).progress == 1.0
    assert stored >= {"linear_models.mat", "summary.json", "trajectory.parquet"}
    summary = json.loads((out / "summary.json").read_text())
    assert [p["time_s"] for p in summary["points"]] == pytest.approx([10.0, 20.0, 30.0])
    assert result.summary["points"] == 3 and result.summary["all_stable"]
    grid = np.load(out / "linear_models.npz")
    assert grid["A"].shape[0] == 3 and "theta" in list(grid["state_names"])
