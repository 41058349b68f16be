"""A montecarlo job over HTTP with real Celery worker subprocesses (both brokers for the run;
the filesystem broker for cancel and bounds)."""

from __future__ import annotations

import hashlib
import json
import time

import httpx
import pyarrow as pa
import pyarrow.csv as pcsv
from sqlmodel import Session, select

from storage.models import Result
from support.accounts import make_member
from support.live import kill_worker, live_api, start_worker, wait_for
from support.montecarlo import assert_same_table
from support.scenarios import montecarlo_small


def _version(http, m, content) -> int:
    s = http.post("/api/v1/scenarios", json={"content": content}, headers=m.headers)
    assert s.status_code == 201, s.text
    return s.json()["version"]["id"]


def _submit(http, m, version, options):
    return http.post("/api/v1/jobs", json={"type": "montecarlo", "scenario_version": version,
                                           "options": options}, headers=m.headers)


def _events(http, m, job_id, timeout=120):
    events = []
    with http.stream("GET", f"/api/v1/jobs/{job_id}/events", headers=m.headers,
                     timeout=timeout) as r:
        name = None
        for line in r.iter_lines():
            if line.startswith("event: "):
                name = line[7:]
            elif line.startswith("data: "):
                events.append((name, json.loads(line[6:])))
                if name == "end":
                    break
    return events


def test_montecarlo_end_to_end(broker_settings, engine_of, tmp_path):
    s = broker_settings
    engine = engine_of(s)
    m = make_member(engine)
    workers = [start_worker(s, tmp_path / f"worker{i}.log") for i in range(2)]
    options = {"samples": 12, "seed": 7, "chunk_size": 4}
    content = montecarlo_small()
    try:
        with live_api(s) as base, httpx.Client(base_url=base, timeout=30) as http:
            r = _submit(http, m, _version(http, m, content), options)
            assert r.status_code == 201, r.text
            job = r.json()
            assert job["options"] == {**options, "dof": 3}
            events = _events(http, m, job["id"])
            end = events[-1][1]
            logs = "".join((tmp_path / f"worker{i}.log").read_text()[-2000:] for i in range(2))
            assert end["state"] == "succeeded", (end, logs)
            progress = [e[1]["progress"] for e in events]
            assert progress == sorted(progress) and progress[-1] == 1.0
            assert any(" of 12 samples; " in e[1]["message"] for e in events)
            camp = http.get(f"/api/v1/jobs/{job['id']}/montecarlo", headers=m.headers).json()
            assert (camp["samples_done"], camp["chunks_done"], camp["chunks_total"]) == (12, 3, 3)
            assert camp["partial"]["injection.perigee_alt_m"]["n"] == 12
            res = http.get(f"/api/v1/results/{job['id']}", headers=m.headers).json()
            assert res["summary"]["samples"] == 12
            arts = {a["name"]: a for a in res["artifacts"]}
            assert {"samples.parquet", "samples.csv", "summary.json"} <= set(arts)
            bodies = {}
            for name in ("samples.parquet", "samples.csv", "summary.json"):
                bodies[name] = http.get(arts[name]["url"], headers=m.headers).content
                assert hashlib.sha256(bodies[name]).hexdigest() == arts[name]["sha256"]
        assert pcsv.read_csv(pa.BufferReader(bodies["samples.csv"])).num_rows == 12
        path = tmp_path / "samples.parquet"
        path.write_bytes(bodies["samples.parquet"])
        assert_same_table(path, content, options)
        with Session(engine) as db:
            assert len(db.exec(select(Result).where(Result.job_id == job["id"])).all()) == 1
    finally:
        for w in workers:
            kill_worker(w)


def test_montecarlo_cancel_stops_remaining_chunks(fs_settings, engine_of, tmp_path):
    s = fs_settings
    m = make_member(engine_of(s))
    worker = start_worker(s, tmp_path / "worker.log")
    try:
        with live_api(s) as base, httpx.Client(base_url=base, timeout=30) as http:
            r = _submit(http, m, _version(http, m, montecarlo_small()),
                        {"samples": 400, "seed": 3, "chunk_size": 4})
            assert r.status_code == 201, r.text
            job_id = r.json()["id"]

            def campaign():
                return http.get(f"/api/v1/jobs/{job_id}/montecarlo", headers=m.headers).json()

            wait_for(lambda: campaign()["chunks_done"] >= 1, 60, "a first chunk")
            r = http.post(f"/api/v1/jobs/{job_id}/cancel", headers=m.headers)
            assert r.status_code == 202 and r.json()["cancel_requested"] is True
            done = wait_for(lambda: (j := http.get(f"/api/v1/jobs/{job_id}", headers=m.headers)
                                  .json())["state"] in ("cancelled", "succeeded", "failed") and j,
                         30, "the parent to end")
            assert done["state"] == "cancelled"
            counted = campaign()["chunks_done"]
            time.sleep(1.5)  # the worker drains the remaining chunk messages without running them
            after = campaign()
            assert after["chunks_done"] == counted < after["chunks_total"] == 100
            assert http.get(f"/api/v1/results/{job_id}", headers=m.headers).status_code == 404
    finally:
        kill_worker(worker)


def test_montecarlo_options_are_bounded(fs_settings, engine_of):
    s = fs_settings
    m = make_member(engine_of(s))
    with live_api(s) as base, httpx.Client(base_url=base, timeout=30) as http:
        version = _version(http, m, montecarlo_small())
        for options, path in (({"samples": s.max_samples + 1}, "options.samples"),
                              ({"samples": 0}, "options.samples"),
                              ({"chunk_size": 0}, "options.chunk_size"),
                              ({"dof": 4}, "options.dof"), ({"bogus": 1}, "options.bogus")):
            r = _submit(http, m, version, options)
            assert r.status_code == 422, (options, r.text)
            assert r.headers["content-type"].startswith("application/problem+json")
            assert path in [e["path"] for e in r.json()["errors"]], r.json()
        r = _submit(http, m, version, {})  # samples and seed pinned from the scenario
        assert r.status_code == 201, r.text
        assert r.json()["options"] == {"samples": 1000, "seed": 20260101, "chunk_size": 50,
                                       "dof": 3}
