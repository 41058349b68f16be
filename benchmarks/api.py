"""API speed: scenario GET and job submission under 20 concurrent clients, and dispatch latency.

Runs a real uvicorn (``ascent api``, in its own process) on 127.0.0.1 over a fresh SQLite
database, with 1 and then ``--workers`` API processes, then a real Celery worker on the
filesystem broker and on Redis (if it answers). The load comes from ``httpload`` (HTTP/1.1
keep-alive, one connection per client); its own ceiling, against a server that answers fixed
bytes, is printed first. Prints figures and ratios; asserts nothing.

    .venv/bin/python benchmarks/api.py [--requests 4000] [--workers 2]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import httpload
import httpx

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]

from app.serve import settings_env  # noqa: E402
from contract.settings import Settings  # noqa: E402
from storage.db import make_engine  # noqa: E402
from storage.migrate import upgrade  # noqa: E402
from support.accounts import make_member  # noqa: E402
from support.live import free_port, kill_worker, start_worker  # noqa: E402
from support.scenarios import small  # noqa: E402

CLIENTS = 20


def pct(values: list[float], q: int) -> float:
    return statistics.quantiles(values, n=100)[q - 1] if len(values) > 1 else values[0]


def report(name: str, load: httpload.Load, clients: int = CLIENTS, cpu: float | None = None):
    lat = load.latencies
    cost = "" if cpu is None else f"   server CPU {cpu / len(lat) * 1e3:5.2f} ms/req"
    print(f"{name:40s} p50 {pct(lat, 50) * 1e3:7.2f} ms   p95 {pct(lat, 95) * 1e3:7.2f} ms   "
          f"{load.rate:7.0f} req/s  ({len(lat)} requests, {clients} clients){cost}", flush=True)


def measured(api: subprocess.Popen, port: int, raw: bytes, total: int, clients: int = CLIENTS):
    """The load and the CPU seconds the API processes spent serving it."""
    before = httpload.cpu_seconds(api.pid)
    load = httpload.run(httpload.hammer(port, raw, total, clients))
    after = httpload.cpu_seconds(api.pid)
    return load, None if before is None else after - before


def start_api(settings: Settings, port: int, workers: int = 1) -> subprocess.Popen:
    env = {**os.environ, **settings_env(settings)}
    proc = subprocess.Popen([sys.executable, "-m", "app.cli", "api", "--port", str(port),
                             "--workers", str(workers)], env=env, cwd=ROOT,
                            start_new_session=True)
    for _ in range(400):
        try:
            httpx.get(f"http://127.0.0.1:{port}/api/v1/health", timeout=1).raise_for_status()
            return proc
        except httpx.HTTPError:
            time.sleep(0.05)
    raise RuntimeError("the API did not start")


def load_api(settings: Settings, member, workers: int, requests: int) -> dict[str, float]:
    """GET and submission figures with ``workers`` API processes; returns the rates."""
    port = free_port()
    api = start_api(settings, port, workers)
    tag = f"{workers} API worker{'s' if workers > 1 else ''}"
    try:
        sc = httpx.post(f"http://127.0.0.1:{port}/api/v1/scenarios", json={"content": small()},
                        headers=member.headers).json()
        get = httpload.request_bytes("GET", f"/api/v1/scenarios/{sc['id']}", member.headers)
        httpload.run(httpload.hammer(port, get, 200, CLIENTS))  # warm-up
        g, cpu = measured(api, port, get, requests)
        report(f"scenario GET ({tag})", g, cpu=cpu)
        body = {"type": "simulate", "scenario_version": sc["version"]["id"]}
        post = httpload.request_bytes("POST", "/api/v1/jobs", member.headers, body)
        s, cpu = measured(api, port, post, requests // 4)
        report(f"job submission, filesystem ({tag})", s, cpu=cpu)
        # baseline: the same request through the FastAPI route, which the fast path
        # (app.api.fast_submit) hands every content type but exactly application/json
        routed = httpload.request_bytes("POST", "/api/v1/jobs", member.headers, body,
                                        "application/json; charset=utf-8")
        r, cpu = measured(api, port, routed, requests // 4)
        report("  baseline: through the FastAPI route", r, cpu=cpu)
        print(f"  fast path vs route: p50 x{pct(r.latencies, 50) / pct(s.latencies, 50):.2f}, "
              f"rate x{s.rate / r.rate:.2f}")
        one, cpu = measured(api, port, post, 200, 1)
        report(f"job submission, filesystem ({tag})", one, 1, cpu)
    finally:
        kill_worker(api)
    return {"get": g.rate, "submit": s.rate, "version": sc["version"]["id"]}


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


def dispatch(settings: Settings, tmp: Path, member, version_id: int) -> None:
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
        d = dispatch_latency(s, tmp, member, version_id)
        print(f"dispatch submit->running ({name:10s}) median {statistics.median(d) * 1e3:7.1f} ms"
              f"   max {max(d) * 1e3:7.1f} ms   ({len(d)} jobs)")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--requests", type=int, default=4000)
    ap.add_argument("--workers", type=int, default=2, help="API processes (compared with 1)")
    ap.add_argument("--no-dispatch", action="store_true", help="skip the worker figures")
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="ascent-bench-"))
    settings = Settings(var_dir=tmp / "var", queue="bench-load")
    upgrade(settings.database_url)
    engine = make_engine(settings.database_url)
    member = make_member(engine)
    engine.dispose()
    ceiling = httpload.ceiling(args.requests * 10, CLIENTS)
    report("client ceiling (fixed-answer server)", ceiling)
    one = load_api(settings, member, 1, args.requests)
    if args.workers > 1:
        many = load_api(settings, member, args.workers, args.requests)
        print(f"{args.workers} vs 1 API workers: scenario GET x{many['get'] / one['get']:.2f}, "
              f"job submission x{many['submit'] / one['submit']:.2f}")
    if not args.no_dispatch:
        dispatch(settings, tmp, member, one["version"])


if __name__ == "__main__":
    main()
