"""Enqueue jobs by task name (``contract.tasks``) through Celery's ``send_task``; the API never
imports the worker's code or the engine."""

from __future__ import annotations

import logging

from celery import Celery

from contract.celery_config import create_celery
from contract.settings import Settings
from contract.tasks import RUN_JOB

log = logging.getLogger(__name__)


class Dispatcher:
    """The sending side of one process: a Celery app without tasks, whose producer pool keeps
    the broker connections (``send_task`` acquires a producer from it per message)."""

    def __init__(self, settings: Settings):
        self.settings = settings
        self.celery: Celery = create_celery(settings)

    def enqueue(self, job_id: int) -> None:
        self.enqueue_many([job_id])

    def enqueue_many(self, job_ids: list[int]) -> None:
        """One task message per job, sent through one producer of the pool; raises when the
        broker does not take them (after Celery's publish retries,
        ``task_publish_retry_policy``: about 1 s)."""
        with self.celery.producer_or_acquire() as producer:
            for job_id in job_ids:
                self.send(RUN_JOB, [job_id], producer)
        log.debug("enqueued jobs %s", job_ids)

    def send(self, name: str, args: list, producer=None) -> None:
        """Any task by name (the reaper's re-sends too)."""
        self.celery.send_task(name, args=args, queue=self.settings.queue, producer=producer)
