"""``ascent reaper --once``: the CLI runs the worker's reaper as its own process."""

from __future__ import annotations

import os
import subprocess
import sys
from datetime import timedelta

from sqlmodel import Session

from app.serve import settings_env
from storage.models import Job
from storage.models.base import utcnow
from support.accounts import make_member
from support.jobs import make_job
from support.scenarios import small


def test_reaper_once_requeues_a_job_whose_heartbeat_stopped(fs_settings, engine_of):
    engine = engine_of(fs_settings)
    m = make_member(engine)
    stale, live = (make_job(engine, m.team_id, small()) for _ in range(2))
    # A timeout far longer than the child's start-up, which a loaded machine stretches, so
    # the live job's beat cannot go stale while the reaper process imports.
    settings = fs_settings.model_copy(update={"heartbeat_timeout_s": 3600.0})
    old = utcnow() - timedelta(seconds=settings.heartbeat_timeout_s + 5)
    with Session(engine) as db:
        for job_id, beat in ((stale, old), (live, utcnow())):
            job = db.get(Job, job_id)
            job.state, job.attempts, job.heartbeat_at = "running", 1, beat
            db.add(job)
        db.commit()
    env = {**os.environ, **settings_env(settings)}
    done = subprocess.run([sys.executable, "-m", "app.cli", "reaper", "--once"], env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert f"reaped jobs: [{stale}]" in done.stderr
    with Session(engine) as db:
        assert db.get(Job, stale).state == "queued"
        assert db.get(Job, live).state == "running"
