"""The Celery configuration, built from the settings, for the app that sends and the worker
that runs. Nothing is read or built at import time."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from celery import Celery

if TYPE_CHECKING:
    from contract.settings import Settings

FS_TRANSPORT = "contract.fs_transport:Transport"


def broker_options(settings: Settings) -> dict[str, Any]:
    """Transport options. The filesystem broker keeps every file under ``broker_dir``: queued
    messages, the exchange tables (``control_folder``, which kombu otherwise creates as
    ``./control`` in the working directory) and, if kept, processed messages."""
    if not settings.broker_url.startswith("filesystem"):
        return {"visibility_timeout": visibility_timeout_s(settings),
                # a producer that cannot connect gives up after about 1 s, as its publish
                # does (``task_publish_retry_policy``): a submission answers 503 then, not
                # after kombu's default 7 s of retries (a worker's consumer keeps its own)
                "max_retries": 3, "interval_start": 0, "interval_step": 0.2,
                "interval_max": 0.5}
    folder = settings.broker_dir
    for sub in ("queue", "processed", "control"):
        (folder / sub).mkdir(parents=True, exist_ok=True)
    return {"data_folder_in": str(folder / "queue"), "data_folder_out": str(folder / "queue"),
            "processed_folder": str(folder / "processed"), "store_processed": False,
            "control_folder": str(folder / "control"), "polling_interval": 0.05}


def hard_time_limit_s(settings: Settings) -> float:
    """Celery's ``task_time_limit``: the job time limit, then the soft limit's 30 s to stop."""
    return settings.job_time_limit_s + 60


def visibility_timeout_s(settings: Settings) -> float:
    """How long Redis keeps a taken, unacknowledged message before it hands it out again.
    Longer than a message can rightly stay taken: reserved behind one running task, then run
    itself, each up to the hard time limit. Shorter, Redis would hand a running task to a
    second worker. Recovery after a worker dies does not wait for it: the reaper re-sends lost
    work within a heartbeat timeout (``worker.reaper``), and the copy Redis restores later is
    skipped by the claim."""
    return 2 * hard_time_limit_s(settings)


def celery_config(settings: Settings) -> dict[str, Any]:
    limit = settings.job_time_limit_s
    filesystem = settings.broker_url.startswith("filesystem")
    return {
        "broker_url": settings.broker_url,
        **({"broker_transport": FS_TRANSPORT} if filesystem else {}),
        "broker_transport_options": broker_options(settings),
        "broker_connection_retry_on_startup": True,
        "task_default_queue": settings.queue,
        "task_ignore_result": True,
        "task_acks_late": True,
        "task_reject_on_worker_lost": True,
        "worker_prefetch_multiplier": 1,
        "task_time_limit": hard_time_limit_s(settings),
        "task_soft_time_limit": limit + 30,
        "task_serializer": "json",
        "accept_content": ["json"],
        "worker_hijack_root_logger": False,
        "worker_send_task_events": False,
    }


def create_celery(settings: Settings, *, set_as_current: bool = False) -> Celery:
    """A Celery app configured from ``settings``, without tasks: the app sends by name
    (``contract.tasks``); the worker registers its tasks on it (``worker.main``)."""
    app = Celery("ascent", set_as_current=set_as_current)
    app.conf.update(celery_config(settings))
    return app
