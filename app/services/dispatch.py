"""Enqueue jobs by task name; the API never imports the worker's tasks or the engine."""

from __future__ import annotations

import logging
from functools import cached_property
from uuid import uuid4

from contract.settings import Settings

log = logging.getLogger(__name__)


class Dispatcher:
    def __init__(self, settings: Settings):
        self.settings = settings

    @cached_property
    def celery(self):
        from worker.celery_app import create_celery

        return create_celery(self.settings)

    def enqueue(self, job_id: int) -> None:
        self.enqueue_many([job_id])

    def enqueue_many(self, job_ids: list[int]) -> None:
        """One task message per job, built by Celery (``as_task_v2``, protocol 2) and published
        through one producer to the queue by name (the default exchange, as ``send_task`` does
        for a direct queue), without ``send_task``'s per-call routing and signal machinery."""
        from worker.celery_app import RUN_JOB

        celery, queue = self.celery, self.settings.queue
        policy = celery.conf.task_publish_retry_policy  # as send_task retries: about 1 s
        with celery.producer_or_acquire() as producer:
            producer.maybe_declare(celery.amqp.queues[queue], retry=True,
                                   **policy)  # as send_task does, once
            for job_id in job_ids:
                msg = celery.amqp.as_task_v2(str(uuid4()), RUN_JOB, args=[job_id], kwargs={},
                                             ignore_result=True)
                producer.publish(msg.body, exchange="", routing_key=queue, serializer="json",
                                 delivery_mode=2, headers=msg.headers, retry=True,
                                 retry_policy=policy, **msg.properties)
        log.debug("enqueued jobs %s", job_ids)

    def send(self, name: str, args: list) -> None:
        """Any task by name (the reaper's re-sends), through Celery's ``send_task``."""
        self.celery.send_task(name, args=args, queue=self.settings.queue)
