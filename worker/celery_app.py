"""The Celery application, configured lazily from the shared settings.

``celery -A worker.celery_app worker`` finds ``app`` through the module ``__getattr__``, so no
settings are read and nothing is built at import time. The API uses ``create_celery`` only to
send tasks by name; it never imports ``worker.tasks`` (which imports the engine).
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

from celery import Celery

from app.settings import Settings, get_settings

RUN_JOB = "ascent.run_job"
MC_CHUNK = "ascent.montecarlo_chunk"
MC_AGGREGATE = "ascent.montecarlo_aggregate"


def broker_options(settings: Settings) -> dict[str, Any]:
    """Transport options. The filesystem broker keeps every file under ``broker_dir``: queued
    messages, the exchange tables (``control_folder``, which kombu otherwise creates as
    ``./control`` in the working directory) and, if kept, processed messages."""
    if not settings.broker_url.startswith("filesystem"):
        return {"visibility_timeout": max(settings.job_time_limit_s * 2, 3600)}
    folder = settings.broker_dir
    for sub in ("queue", "processed", "control"):
        (folder / sub).mkdir(parents=True, exist_ok=True)
    return {"data_folder_in": str(folder / "queue"), "data_folder_out": str(folder / "queue"),
            "processed_folder": str(folder / "processed"), "store_processed": False,
            "control_folder": str(folder / "control"), "polling_interval": 0.05}


def celery_config(settings: Settings) -> dict[str, Any]:
    limit = settings.job_time_limit_s
    filesystem = settings.broker_url.startswith("filesystem")
    return {
        "broker_url": settings.broker_url,
        **({"broker_transport": "worker.fs_transport:Transport"} if filesystem else {}),
        "broker_transport_options": broker_options(settings),
        "broker_connection_retry_on_startup": True,
        "task_default_queue": settings.queue,
        "task_ignore_result": True,
        "task_acks_late": True,
        "task_reject_on_worker_lost": True,
        "worker_prefetch_multiplier": 1,
        "task_time_limit": limit + 60,
        "task_soft_time_limit": limit + 30,
        "task_serializer": "json",
        "accept_content": ["json"],
        "worker_hijack_root_logger": False,
        "worker_send_task_events": False,
    }


def create_celery(settings: Settings | None = None, *, with_tasks: bool = False) -> Celery:
    """A Celery app on ``settings``; ``with_tasks`` registers the worker's tasks."""
    settings = settings or get_settings()
    app = Celery("ascent", set_as_current=with_tasks)
    app.conf.update(celery_config(settings))
    if with_tasks:
        from worker.tasks import register

        register(app, settings)
    return app


@lru_cache(maxsize=1)
def worker_app() -> Celery:
    return create_celery(get_settings(), with_tasks=True)


def __getattr__(name: str) -> Any:
    if name in ("app", "celery"):
        return worker_app()
    raise AttributeError(name)
