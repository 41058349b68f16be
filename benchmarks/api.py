"""API speed: scenario GET and job submission under 20 concurrent clients, and dispatch latency.

Runs a real uvicorn (``ascent api``) on 127.0.0.1 over a fresh SQLite database, then a real
Celery worker on the filesystem broker and on Redis (if it answers). Prints figures; asserts
nothing.

    .venv/bin/python benchmarks/api.py [--requests 2000]
"""

from __future__ import annotations

import argparse
import asyncio
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import httpx

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]

from app.db import make_engine  # noqa: E402
from app.migrate import upgrade  # noqa: E402
from app.serve import settings_env  # noqa: E402
from app.settings import Settings  # noqa: E402
from support.accounts import make_member  # noqa: E402
from support.live import free_port, kill_worker, start_worker  # noqa: E402
from support.scenarios import small  # noqa: E402

CLIENTS = 20


def pct(values: list[float], q: float) -> float:
    return statistics.quantiles(values, n=100)[q - 1] if len(values) > 1 else values[0]


async def hammer(base: str, headers: dict, method: str, path: str, total: int, body=None):
    lat: list[float] = []
    limits = httpx.Limits(max_connections=CLIENTS, max_keepalive_connections=CLIENTS)
    async with httpx.AsyncClient(base_url=base, headers=headers, limits=limits) as http:
        async def one_client(n: int) -> None:
            for _ in range(n):
                t = time.perf_counter()
                r = await http.request(method, path, json=body)
                lat.append(time.perf_counter() - t)
                r.raise_for_status()

        t0 = time.perf_counter()
        await asyncio.gather(*(one_client(total // CLIENTS) for _ in range(CLIENTS)))
        wall = time.perf_counter() - t0
    return lat, len(lat) / wall


def report(name: str, lat: list[float], rate: float) -> None:
    print(f"{name:28s} p50 {pct(lat, 50) * 1e3:7.2f} ms   p95 {pct(lat, 95) * 1e3:7.2f} ms   "
          f"{rate:8.0f} req/s  ({len(lat)} requests, {CLIENTS} clients)")


def start_api(settings: Settings, port: int) -> subprocess.Popen:
    env = {**os.environ, **settings_env(settings)}
    proc = subprocess.Popen([sys.executable, "-m", "app.cli", "api", "--port", str(port)],
                            env=env, cwd=ROOT, start_new_session=True)
    for _ in range(200):
        try:
            httpx.get(f"http://127.0.0.1:{port}/api/v1/health", timeout=1).raise_for_status()
            return proc
        except httpx.HTTPError:
            time.sleep(0.05)
    raise RuntimeError("the API did not start")


def dispatch_latency(settings: Settings, tmp: Path, member, version_id: int, runs: int = 10):
    """Submit -> running (started_at - created_at), with one worker waiting on the queue."""
    port = free_port()
    api = start_api(settings, port)
    worker = start_worker(settings, tmp / f"worker-{settings.queue}.log")
    out = []
    try:
        with httpx.Client(base_url=f"http://127.0.0.1:{port}", headers=member.headers) as http:
            time.sleep(4)  # worker start-up
            for _ in range(runs):
                job = http.post("/api/v1/jobs", json={"type": "simulate",
                                                      "scenario_version": version_id}).json()
                t_submit = time.perf_counter()
                while http.get(f"/api/v1/jobs/{job['id']}").json()["state"] == "queued":
                    time.sleep(0.002)
                out.append(time.perf_counter() - t_submit)
                while http.get(f"/api/v1/jobs/{job['id']}").json()["state"] == "running":
                    time.sleep(0.05)
    finally:
        kill_worker(worker)
        kill_worker(api)
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--requests", type=int, default=2000)
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="ascent-bench-"))
    settings = Settings(var_dir=tmp / "var", queue="bench-load")
    upgrade(settings.database_url)
    engine = make_engine(settings.database_url)
    member = make_member(engine)
    engine.dispose()
    port = free_port()
    api = start_api(settings, port)
    base = f"http://127.0.0.1:{port}"
    try:
        sc = httpx.post(f"{base}/api/v1/scenarios", json={"content": small()},
                        headers=member.headers).json()
        lat, rate = asyncio.run(hammer(base, member.headers, "GET",
                                       f"/api/v1/scenarios/{sc['id']}", args.requests))
        report("scenario GET", lat, rate)
        body = {"type": "simulate", "scenario_version": sc["version"]["id"]}
        lat, rate = asyncio.run(hammer(base, member.headers, "POST", "/api/v1/jobs",
                                       args.requests // 4, body))
        report("job submission (filesystem)", lat, rate)
    finally:
        kill_worker(api)
    brokers = [("filesystem", settings.model_copy(update={"queue": "bench-fs"}))]
    redis_url = os.environ.get("BENCH_REDIS", "redis://127.0.0.1:6379/0")
    try:
        import redis

        redis.Redis.from_url(redis_url, socket_connect_timeout=1).ping()
        brokers.append(("redis", settings.model_copy(update={"queue": "bench-redis",
                                                             "broker_url": redis_url})))
    except Exception as err:
        print(f"redis: skipped ({err})")
    for name, s in brokers:
        d = dispatch_latency(s, tmp, member, sc["version"]["id"])
        print(f"dispatch submit->running ({name:10s}) median {statistics.median(d) * 1e3:7.1f} ms"
              f"   max {max(d) * 1e3:7.1f} ms   ({len(d)} jobs)")


if __name__ == "__main__":
    main()
