"""The worker's Celery application: the contract's configuration (``contract.celery_config``)
with the worker's tasks registered, built lazily from the shared settings.

``celery -A worker.celery_app worker`` finds ``app`` through the module ``__getattr__``, so no
settings are read and nothing is built at import time.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

from celery import Celery

from app.settings import get_settings
from contract.celery_config import create_celery
from worker.tasks import register


@lru_cache(maxsize=1)
def worker_app() -> Celery:
    """The Celery app on the environment's settings, with the worker's tasks."""
    settings = get_settings()
    app = create_celery(settings, set_as_current=True)
    register(app, settings)
    return app


def __getattr__(name: str) -> Any:
    if name in ("app", "celery"):
        return worker_app()
    raise AttributeError(name)
