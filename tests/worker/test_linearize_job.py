"""The linearize job type: registered with its options, run in-process by the worker adapter,
its matrices, summary and trajectory stored as artifacts."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from sqlmodel import Session, select

from contract.jobtypes import JOB_TYPES
from contract.options import LinearizeOptions
from storage.models import Artifact, Job, Result
from support.accounts import make_member
from support.jobs import make_job
from support.scenarios import small
from worker.execute import execute_job

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _job(engine, team_id, content, options) -> int:
    return make_job(engine, team_id, content, "linearize", options)


def test_linearize_job_type_is_registered():
    jt = JOB_TYPES["linearize"]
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
    assert stored >= set(JOB_TYPES["linearize"].artifacts)  # the files the table says it writes
    summary = json.loads((out / "summary.json").read_text())
    assert [p["time_s"] for p in summary["points"]] == pytest.approx([10.0, 20.0, 30.0])
    assert result.summary["points"] == 3 and result.summary["all_stable"]
    grid = np.load(out / "linear_models.npz")
    assert grid["A"].shape[0] == 3 and "theta" in list(grid["state_names"])


def test_linearize_job_on_the_whole_flight_saves_every_stage(fs_settings, engine_of):
    """The service job on the example as shipped, default options but no verification (the
    CLI tests verify): points every 5 s and at the events from lift-off to the end of the
    last gimballed burn, stage 1 points with two slosh tanks and stage 2 points with one,
    each saved with its own names."""
    engine = engine_of(fs_settings)
    m = make_member(engine)
    content = json.loads((EXAMPLES / "small_launcher_2stage.json").read_text())
    job_id = _job(engine, m.team_id, content,
                  LinearizeOptions(verify=False).model_dump(mode="json"))
    state = execute_job(engine, fs_settings, job_id)
    with Session(engine) as db:
        assert state == "succeeded", db.get(Job, job_id).error
        result = db.exec(select(Result).where(Result.job_id == job_id)).one()
    out = fs_settings.artifact_root / str(m.team_id) / str(job_id)
    pts = json.loads((out / "summary.json").read_text())["points"]
    t = np.array([p["time_s"] for p in pts])
    assert result.summary["points"] == len(pts) >= 80 and np.diff(t).max() <= 5.0 + 1e-9
    assert result.summary["t_first_s"] == 5.0 and result.summary["t_last_s"] > 400.0
    tanks = {p["phase"]: sum(s.startswith("slosh") and not s.endswith(("_dot", "_yaw"))
                             for s in p["states"]) for p in pts}
    assert tanks["gravity turn"] == 2 and tanks["stage 2"] == 1
    grid = np.load(out / "linear_models.npz")
    assert int(grid["n_points"]) == len(pts) and "A" not in grid  # stages differ: per point
    k = len(pts) - 1
    assert grid[f"A_{k:03d}"].shape[0] == len(grid[f"state_names_{k:03d}"])
