"""Jobs run once: a whole-mission 6-DoF simulation and a linearization, at the same time on a
real worker with a 5 s heartbeat timeout, each run by its first attempt.

The engine calls back (progress, cancel) only while it steps a flight; it builds, generates
and compiles its functions and writes its files without a call for 20 s and more
(``benchmarks/heartbeat_gaps.py``). A heartbeat written only from those callbacks let the
reaper re-queue both jobs while they ran (``attempts == 2``); the heartbeat process beats
through all of it."""

from __future__ import annotations

import json

from sqlmodel import Session

from app.models import Job
from app.services.dispatch import Dispatcher
from support.accounts import make_member
from support.jobs import DONE, make_job
from support.live import kill_worker, start_worker, wait_for
from support.scenarios import EXAMPLES

TERMINAL = (*DONE, "failed", "cancelled")


def test_6dof_and_linearize_at_once_each_run_once(fs_settings, engine_of, tmp_path):
    s = fs_settings
    assert s.heartbeat_timeout_s == 5.0
    engine = engine_of(s)
    m = make_member(engine)
    content = json.loads((EXAMPLES / "small_launcher_2stage.json").read_text())
    ids = [make_job(engine, m.team_id, content, "simulate", {"dof": 6}, name="6dof"),
           make_job(engine, m.team_id, content, "linearize", {}, name="lin")]
    worker = start_worker(s, tmp_path / "worker.log", processes=2)
    try:
        Dispatcher(s).enqueue_many(ids)

        def ended():
            with Session(engine) as db:
                jobs = [db.get(Job, i) for i in ids]
            return all(j.state in TERMINAL for j in jobs) and jobs

        jobs = wait_for(ended, 600, "both jobs to end")
    finally:
        kill_worker(worker)
    log = (tmp_path / "worker.log").read_text()
    events = [line for line in log.splitlines()
              if any(w in line for w in ("heartbeat", "lost ownership", "re-queued"))]
    for job in jobs:
        assert job.state in DONE, (job.type, job.state, job.error, log[-3000:])
        assert job.attempts == 1, (job.type, job.attempts, events)
    assert events == []
