"""The worker's entry: ``celery -A worker.main worker``.

Celery finds ``app`` through the module ``__getattr__``, so no settings are read and nothing is
built at import time; the first access builds the app (``contract.celery_config``) and registers
the tasks on it (``worker.tasks``).
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

from celery import Celery

from contract.celery_config import create_celery
from contract.settings import get_settings
from worker.tasks import register


@lru_cache(maxsize=1)
def worker_app() -> Celery:
    settings = get_settings()
    app = create_celery(settings, set_as_current=True)
    register(app, settings)
    return app


def __getattr__(name: str) -> Any:
    if name in ("app", "celery"):
        return worker_app()
    raise AttributeError(name)
