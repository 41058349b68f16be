"""1,000-sample closed-loop 6-DoF campaign end to end through the service.

Targets (issue 8): <= 90 s on this 2-core machine with 2 worker processes, and going from 1 to 2
worker processes >= 1.7x faster. The campaign of examples/small_launcher_montecarlo.json is
submitted over HTTP (``POST /api/v1/jobs``, type montecarlo, dof 6) to a real API and a real
Celery worker (``ascent worker``, prefork, 1 then 2 processes) on a fresh SQLite database and
the filesystem broker (``--broker redis`` for Redis); the wall clock runs from the submission
to the job's ``succeeded`` (fan-out, chunks, aggregation and the stored result included). A
short campaign first loads (or compiles, once per machine) the generated code in each
worker. Prints figures and the ratio; asserts nothing.

    .venv/bin/python benchmarks/montecarlo_service.py [--samples 1000] [--broker filesystem]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import httpx

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]

from contract.settings import Settings  # noqa: E402
from storage.db import make_engine  # noqa: E402
from storage.migrate import upgrade  # noqa: E402
from support.accounts import make_member  # noqa: E402
from support.live import kill_worker, live_api, start_worker  # noqa: E402

REDIS_URL = "redis://127.0.0.1:6379/0"


def _settings(var: Path, broker: str, processes: int) -> Settings:
    url = REDIS_URL if broker == "redis" else "filesystem://"
    return Settings(var_dir=var, database_url=f"sqlite:///{var / 'ascent.db'}", broker_url=url,
                    queue=f"ascent-bench-{processes}-{int(time.time())}", job_time_limit_s=3600)


def _campaign(http: httpx.Client, headers: dict, version: int, options: dict) -> dict:
    """Submit a 6-DoF campaign and wait for its end; returns the job with its wall time."""
    t0 = time.perf_counter()
    r = http.post("/api/v1/jobs", json={"type": "montecarlo", "scenario_version": version,
                                        "options": {**options, "dof": 6}}, headers=headers)
    r.raise_for_status()
    job_id = r.json()["id"]
    while True:
        job = http.get(f"/api/v1/jobs/{job_id}", headers=headers).json()
        if job["state"] in ("succeeded", "failed", "cancelled"):
            return job | {"wall_s": time.perf_counter() - t0}
        time.sleep(0.2)


def run(processes: int, samples: int, broker: str) -> float:
    with tempfile.TemporaryDirectory() as tmp:
        s = _settings(Path(tmp), broker, processes)
        upgrade(s.database_url)
        member = make_member(make_engine(s.database_url))
        content = json.loads((ROOT / "examples" / "small_launcher_montecarlo.json").read_text())
        worker = start_worker(s, Path(tmp) / "worker.log", processes=processes)
        try:
            with live_api(s) as url, httpx.Client(base_url=url, timeout=30) as http:
                sc = http.post("/api/v1/scenarios", json={"content": content},
                               headers=member.headers).json()
                version = sc["version"]["id"]
                warm = _campaign(http, member.headers, version,
                                 {"samples": 8 * processes, "seed": 1, "chunk_size": 8})
                job = _campaign(http, member.headers, version, {"samples": samples, "seed": 2})
        finally:
            kill_worker(worker)
    print(f"{processes} worker process(es): {job['state']} in {job['wall_s']:6.1f} s for "
          f"{samples} samples ({1e3 * job['wall_s'] / samples:5.1f} ms per sample; warm-up "
          f"{warm['wall_s']:.1f} s)", flush=True)
    return job["wall_s"]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=1000)
    ap.add_argument("--broker", choices=("filesystem", "redis"), default="filesystem")
    args = ap.parse_args()
    one = run(1, args.samples, args.broker)
    two = run(2, args.samples, args.broker)
    print(f"target <= 90 s with 2 worker processes: {two:.1f} s "
          f"({'met' if two <= 90 else 'NOT met'})")
    print(f"ratio 1 / 2 worker processes: {one / two:.2f}x (target >= 1.7x: "
          f"{'met' if one / two >= 1.7 else 'NOT met'})")


if __name__ == "__main__":
    main()
