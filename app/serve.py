"""Processes behind ``ascent serve``, ``ascent api`` and ``ascent worker``."""

from __future__ import annotations

import contextlib
import logging
import os
import signal
import subprocess
import sys

from contract.settings import Settings

log = logging.getLogger(__name__)


def prepare(settings: Settings) -> None:
    """Create the var folders and migrate the database."""
    from storage.migrate import upgrade

    settings.artifact_root.mkdir(parents=True, exist_ok=True)
    upgrade(settings.database_url)


def worker_command(settings: Settings, concurrency: int | None = None,
                   pool: str = "prefork") -> list[str]:
    return [sys.executable, "-m", "celery", "-A", "worker.main", "worker",
            "-P", pool, "-c", str(concurrency or settings.cores), "-Q", settings.queue,
            "--without-gossip", "--without-mingle", "--without-heartbeat", "-l", "INFO"]


def run_api(settings: Settings, host: str, port: int, workers: int = 1) -> None:
    """uvicorn without access log (uvloop and httptools when installed). With ``workers > 1``,
    uvicorn's own worker processes, which build the app from the environment (set from
    ``settings``) and are restarted by uvicorn when one dies."""
    import uvicorn

    from app.main import create_app

    opts = {"host": host, "port": port, "log_level": "warning", "access_log": False}
    if workers <= 1:
        uvicorn.run(create_app(settings), **opts)
        return
    os.environ.update(settings_env(settings))
    uvicorn.run("app.main:create_app", factory=True, workers=workers, **opts)


def start_worker(settings: Settings, concurrency: int | None = None) -> subprocess.Popen:
    """One Celery worker subprocess, in its own process group (stopped by ``stop_worker``)."""
    env = {**os.environ, **settings_env(settings)}
    return subprocess.Popen(worker_command(settings, concurrency), env=env,
                            start_new_session=True)


def stop_worker(proc: subprocess.Popen, grace_s: float = 20.0) -> None:
    """Warm shutdown (SIGTERM: the worker finishes or re-queues its tasks and stops its pool),
    then SIGKILL to the whole process group after ``grace_s`` or at a second Ctrl-C. The group
    is killed in any case, so no pool child outlives its worker."""
    try:
        if proc.poll() is None:
            proc.terminate()
            proc.wait(grace_s)
    except (subprocess.TimeoutExpired, KeyboardInterrupt):
        log.warning("worker %s did not stop within %.0f s; killing it", proc.pid, grace_s)
    finally:
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()


def settings_env(settings: Settings) -> dict[str, str]:
    """The environment that gives a child process the same settings."""
    values = settings.model_dump(mode="json")
    return {k.upper(): str(v) for k, v in values.items() if v is not None}
