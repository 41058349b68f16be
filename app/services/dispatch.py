"""Enqueue jobs by task name; the API never imports the worker's tasks or the engine."""

from __future__ import annotations

import logging
from functools import cached_property

from app.settings import Settings

log = logging.getLogger(__name__)


class Dispatcher:
    def __init__(self, settings: Settings):
        self.settings = settings

    @cached_property
    def celery(self):
        from worker.celery_app import create_celery

        return create_celery(self.settings)

    def enqueue(self, job_id: int) -> None:
        from worker.celery_app import RUN_JOB

        self.celery.send_task(RUN_JOB, args=[job_id], queue=self.settings.queue)
        log.debug("enqueued job %s", job_id)
