"""API speed: scenario GET and job submission under 20 concurrent clients, and dispatch latency,
for this tree and (``--baseline``) another checkout, such as the previous main, in one run.

For each tree in turn, figure by figure, it runs a real ``ascent api`` (with each number of
uvicorn processes in ``--workers``) from that tree's code on 127.0.0.1 over a fresh SQLite
database of its own, then a real Celery worker from that tree on the filesystem broker and on
Redis (if it answers). The load comes from ``httpload`` (HTTP/1.1 keep-alive, one connection per
client); its own ceiling, against a server that answers fixed bytes, is printed first. Each
figure is printed per tree with its ratio to the first tree, and the server CPU per request
(which, unlike latency and rate, does not depend much on what else the machine runs). Asserts
nothing.

    git worktree add <dir> <previous main>
    .venv/bin/python benchmarks/api.py --baseline main=<dir> [--requests 4000] [--workers 1,2]
"""

from __future__ import annotations

import argparse
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path

import httpload
import httpx

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]

from app.serve import settings_env, worker_command  # noqa: E402
from contract.settings import Settings  # noqa: E402
from storage.db import make_engine  # noqa: E402
from storage.migrate import upgrade  # noqa: E402
from support.accounts import Member, make_member  # noqa: E402
from support.live import free_port, kill_worker  # noqa: E402
from support.scenarios import small  # noqa: E402

CLIENTS = 20


@dataclass
class Tree:
    """A checkout whose code serves (its own database, broker folder and queues)."""

    name: str
    root: Path
    settings: Settings
    member: Member
    scenario: int | None = None  # the benchmark's scenario, made at the first start
    version: int | None = None  # and its version

    def env(self, settings: Settings | None = None) -> dict[str, str]:
        return {**os.environ, **settings_env(settings or self.settings),
                "PYTHONPATH": str(self.root)}


@dataclass
class Figure:
    load: httpload.Load
    cpu: float | None  # server CPU seconds per request

    @property
    def p50(self) -> float:
        return pct(self.load.latencies, 50)


def pct(values: list[float], q: int) -> float:
    return statistics.quantiles(values, n=100)[q - 1] if len(values) > 1 else values[0]


def make_tree(name: str, root: Path, tmp: Path) -> Tree:
    settings = Settings(var_dir=tmp / name / "var", queue=f"bench-{name}")
    upgrade(settings.database_url)
    engine = make_engine(settings.database_url)
    member = make_member(engine)
    engine.dispose()
    return Tree(name, root, settings, member)


def start_api(tree: Tree, port: int, workers: int = 1, settings: Settings | None = None):
    proc = subprocess.Popen([sys.executable, "-m", "app.cli", "api", "--port", str(port),
                             "--workers", str(workers)], env=tree.env(settings), cwd=tree.root,
                            start_new_session=True)
    try:
        for _ in range(600):
            try:
                httpx.get(f"http://127.0.0.1:{port}/api/v1/health", timeout=1).raise_for_status()
                break
            except httpx.HTTPError:
                time.sleep(0.05)
        else:
            raise RuntimeError(f"the API of {tree.name} did not start")
        if tree.version is None:
            sc = httpx.post(f"http://127.0.0.1:{port}/api/v1/scenarios", timeout=120,
                            json={"content": small()}, headers=tree.member.headers)
            tree.version = sc.raise_for_status().json()["version"]["id"]
            tree.scenario = sc.json()["id"]
    except BaseException:
        kill_worker(proc)
        raise
    return proc


def measured(api: subprocess.Popen, port: int, raw: bytes, total: int,
             clients: int = CLIENTS) -> Figure:
    before = httpload.cpu_seconds(api.pid)
    load = httpload.run(httpload.hammer(port, raw, total, clients))
    after = httpload.cpu_seconds(api.pid)
    return Figure(load, None if before is None else (after - before) / len(load.latencies))


def load_api(tree: Tree, workers: int, requests: int) -> dict[str, Figure]:
    """GET and submission figures of ``tree`` with ``workers`` API processes."""
    port = free_port()
    api = start_api(tree, port, workers)
    headers = tree.member.headers
    try:
        get = httpload.request_bytes("GET", f"/api/v1/scenarios/{tree.scenario}", headers)
        httpload.run(httpload.hammer(port, get, 400, CLIENTS))  # warm-up
        out = {"get": measured(api, port, get, requests)}
        body = {"type": "simulate", "scenario_version": tree.version}
        post = httpload.request_bytes("POST", "/api/v1/jobs", headers, body)
        out["submit"] = measured(api, port, post, requests // 4)
        out["submit, 1 client"] = measured(api, port, post, 200, 1)
    finally:
        kill_worker(api)
    return out


def report(name: str, figures: dict[str, Figure], clients: int = CLIENTS) -> None:
    """One line per tree, then this tree's ratio to the baseline (the first tree)."""
    for tree, f in figures.items():
        lat = f.load.latencies
        cost = "" if f.cpu is None else f"   server CPU {f.cpu * 1e3:5.2f} ms/req"
        print(f"{name:34s} {tree:8s} p50 {f.p50 * 1e3:7.2f} ms   p95 {pct(lat, 95) * 1e3:7.2f}"
              f" ms   {f.load.rate:6.0f} req/s  ({len(lat)} requests, {clients} clients){cost}",
              flush=True)
    (name_a, a), *others = figures.items()
    for name_b, b in others:
        cpu = "" if a.cpu is None else f", server CPU/req x{b.cpu / a.cpu:.2f}"
        print(f"{'':34s} {name_b} / {name_a}: rate x{b.load.rate / a.load.rate:.2f}, "
              f"p50 x{b.p50 / a.p50:.2f}{cpu}", flush=True)


def dispatch_latency(tree: Tree, settings: Settings, log: Path, runs: int = 10) -> list[float]:
    """Submit -> running: the job's ``started_at - created_at`` (both stamped by the server,
    at the submission's check and at the worker's claim), one worker waiting on the queue."""
    port = free_port()
    api = start_api(tree, port, settings=settings)
    with log.open("ab") as out:
        worker = subprocess.Popen(worker_command(settings, 1), env=tree.env(settings),
                                  cwd=tree.root, stdout=out, stderr=subprocess.STDOUT,
                                  start_new_session=True)
    lat = []
    try:
        with httpx.Client(base_url=f"http://127.0.0.1:{port}", timeout=60,
                          headers=tree.member.headers) as http:
            time.sleep(5)  # worker start-up
            for _ in range(runs):
                job = http.post("/api/v1/jobs", json={"type": "simulate",
                                                      "scenario_version": tree.version}).json()
                while (j := http.get(f"/api/v1/jobs/{job['id']}").json())["state"] == "queued":
                    time.sleep(0.01)
                lat.append(_seconds(j["started_at"]) - _seconds(j["created_at"]))
                http.post(f"/api/v1/jobs/{job['id']}/cancel")  # the next one needs the worker
                while http.get(f"/api/v1/jobs/{job['id']}").json()["state"] == "running":
                    time.sleep(0.05)
    finally:
        kill_worker(worker)
        kill_worker(api)
    return lat


def _seconds(stamp: str) -> float:
    return datetime.fromisoformat(stamp).timestamp()


def dispatch(trees: list[Tree], tmp: Path) -> None:
    """Dispatch latency per broker, on databases of their own: the load's queued jobs would
    keep the worker busy (its outbox publishes them again)."""
    trees = [make_tree(t.name, t.root, tmp / "dispatch") for t in trees]
    brokers = {"filesystem": {}}
    redis_url = os.environ.get("BENCH_REDIS", "redis://127.0.0.1:6379/0")
    try:
        import redis

        redis.Redis.from_url(redis_url, socket_connect_timeout=1).ping()
        brokers["redis"] = {"broker_url": redis_url}
    except Exception as err:
        print(f"redis: skipped ({err})")
    for broker, update in brokers.items():
        medians = []
        for t in trees:
            s = t.settings.model_copy(update={**update, "queue": f"{t.settings.queue}-{broker}"})
            d = dispatch_latency(t, s, tmp / f"worker-{t.name}-{broker}.log")
            medians.append(statistics.median(d))
            print(f"dispatch submit->running ({broker:10s}) {t.name:8s} median "
                  f"{medians[-1] * 1e3:7.1f} ms   max {max(d) * 1e3:7.1f} ms   ({len(d)} jobs)",
                  flush=True)
        for t, m in zip(trees[1:], medians[1:], strict=True):
            print(f"{'':34s} {t.name} / {trees[0].name}: median x{m / medians[0]:.2f}")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--baseline", action="append", default=[], metavar="NAME=DIR",
                    help="a checkout to compare with, e.g. main=<a git worktree of the previous "
                    "main> (repeatable; the ratios are to the first)")
    ap.add_argument("--requests", type=int, default=4000)
    ap.add_argument("--workers", default="1,2",
                    help="the numbers of API processes to measure, comma-separated")
    ap.add_argument("--no-dispatch", action="store_true", help="skip the worker figures")
    ap.add_argument("--no-load", action="store_true", help="only the worker figures")
    args = ap.parse_args()
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(1))  # stop the servers on the way out
    tmp = Path(tempfile.mkdtemp(prefix="ascent-bench-"))
    roots = [(name, Path(d).resolve()) for name, _, d in
             (b.partition("=") for b in args.baseline)] + [("this", ROOT)]
    trees = [make_tree(name, root, tmp) for name, root in roots]
    if not args.no_load:
        report("client ceiling (fixed-answer server)",
               {"-": Figure(httpload.ceiling(args.requests * 10, CLIENTS), None)})
    for workers in [] if args.no_load else [int(w) for w in args.workers.split(",")]:
        tag = f"{workers} API process{'es' if workers > 1 else ''}"
        runs = {t.name: load_api(t, workers, args.requests) for t in trees}
        report(f"scenario GET ({tag})", {n: r["get"] for n, r in runs.items()})
        report(f"job submission ({tag})", {n: r["submit"] for n, r in runs.items()})
        report(f"job submission ({tag})", {n: r["submit, 1 client"] for n, r in runs.items()}, 1)
    if not args.no_dispatch:
        dispatch(trees, tmp)


if __name__ == "__main__":
    main()
