"""A simulate job end to end over HTTP with a real Celery worker subprocess, on both brokers."""

from __future__ import annotations

import hashlib
import json
import time

import httpx
from sqlmodel import Session, select

from storage.models import Artifact, Result
from support.accounts import make_member
from support.jobs import DONE
from support.live import kill_worker, live_api, start_worker
from support.scenarios import long_running, small


def _submit(http, m, content):
    s = http.post("/api/v1/scenarios", json={"content": content}, headers=m.headers)
    assert s.status_code == 201, s.text
    r = http.post("/api/v1/jobs", json={"type": "simulate",
                                        "scenario_version": s.json()["version"]["id"],
                                        "options": {"dof": 3}}, headers=m.headers)
    assert r.status_code == 201, r.text
    return r.json()


def _sse(http, m, job_id, timeout=120):
    events = []
    with http.stream("GET", f"/api/v1/jobs/{job_id}/events", headers=m.headers,
                     timeout=timeout) as r:
        assert r.headers["content-type"].startswith("text/event-stream")
        name = None
        for line in r.iter_lines():
            if line.startswith("event: "):
                name = line[7:]
            elif line.startswith("data: "):
                events.append((name, json.loads(line[6:])))
                if name == "end":
                    break
    return events


def wait_state(http, m, job_id, states, timeout=60.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        job = http.get(f"/api/v1/jobs/{job_id}", headers=m.headers).json()
        if job["state"] in states:
            return job
        time.sleep(0.1)
    raise AssertionError(f"job {job_id} still {job['state']} after {timeout} s")


def test_simulate_end_to_end(broker_settings, engine_of, tmp_path):
    s = broker_settings
    m = make_member(engine_of(s))
    worker = start_worker(s, tmp_path / "worker.log")
    try:
        with live_api(s) as base, httpx.Client(base_url=base, timeout=30) as http:
            job = _submit(http, m, small())
            events = _sse(http, m, job["id"])
            states = [e[1]["state"] for e in events]
            assert states[-1] in DONE, (tmp_path / "worker.log").read_text()[-3000:]
            assert "running" in states or len(events) >= 2
            progress = [e[1]["progress"] for e in events]
            assert progress == sorted(progress) and progress[-1] == 1.0
            res = http.get(f"/api/v1/results/{job['id']}", headers=m.headers).json()
            assert res["summary"]["injection"]["perigee_alt_m"] > 100e3
            ser = http.get(f"/api/v1/results/{job['id']}/series",
                           params={"channels": "alt_m,q_Pa", "n": 200, "method": "lttb"},
                           headers=m.headers).json()
            assert set(ser["series"]) == {"time_s", "alt_m", "q_Pa"}
            assert 50 < ser["n"] <= 200 and ser["units"]["alt_m"] == "m"
            names = {a["name"]: a for a in res["artifacts"]}
            assert {"trajectory.parquet", "trajectory.csv", "trajectory.mat"} <= set(names)
            for a in names.values():
                body = http.get(a["url"], headers=m.headers).content
                assert hashlib.sha256(body).hexdigest() == a["sha256"] and len(body) == a["size"]
    finally:
        kill_worker(worker)


def test_cancel_running_job(broker_settings, engine_of, tmp_path):
    s = broker_settings
    m = make_member(engine_of(s))
    worker = start_worker(s, tmp_path / "worker.log", pool="solo")
    try:
        with live_api(s) as base, httpx.Client(base_url=base, timeout=30) as http:
            job = _submit(http, m, long_running())
            wait_state(http, m, job["id"], {"running"})
            r = http.post(f"/api/v1/jobs/{job['id']}/cancel", headers=m.headers)
            assert r.status_code == 202 and r.json()["cancel_requested"] is True
            done = wait_state(http, m, job["id"], {"cancelled", *DONE, "failed"}, 30)
            assert done["state"] == "cancelled"
            assert http.get(f"/api/v1/results/{job['id']}", headers=m.headers).status_code == 404
    finally:
        kill_worker(worker)


def test_worker_loss_requeues_and_stores_once(broker_settings, engine_of, tmp_path):
    """kill -9 mid-job. The filesystem broker has no visibility timeout: the message died with
    the worker, and only the job row's stale heartbeat and the reaper bring the job back."""
    s = broker_settings
    engine = engine_of(s)
    m = make_member(engine)
    first = start_worker(s, tmp_path / "first.log")
    second = None
    try:
        with live_api(s) as base, httpx.Client(base_url=base, timeout=30) as http:
            job = _submit(http, m, long_running(2500))
            wait_state(http, m, job["id"], {"running"})
            time.sleep(1.0)
            kill_worker(first)  # kill -9 the whole worker, mid-job
            second = start_worker(s, tmp_path / "second.log")
            done = wait_state(http, m, job["id"], {*DONE, "failed", "cancelled"}, 90)
            log = (tmp_path / "second.log").read_text()[-3000:]
            assert done["state"] in DONE, (done, log)
            assert done["attempts"] == 2
            if s.broker_url.startswith("filesystem"):  # nothing but the reaper can recover it
                assert "heartbeat stopped, re-queued" in (tmp_path / "second.log").read_text()
        with Session(engine) as db:
            results = db.exec(select(Result).where(Result.job_id == job["id"])).all()
            assert len(results) == 1
            arts = db.exec(select(Artifact).where(Artifact.result_id == results[0].id)).all()
            # parquet, csv, mat, summary and the dashboard's stored figures
            assert len(arts) == len({a.name for a in arts}) == 5
    finally:
        kill_worker(first)
        if second is not None:
            kill_worker(second)
