"""One configuration for app, worker and CLI, read from the environment (never at import time)."""

from __future__ import annotations

import os
from functools import lru_cache
from pathlib import Path
from typing import Any

from pydantic import model_validator
from pydantic_settings import BaseSettings, SettingsConfigDict


class Settings(BaseSettings):
    """Service settings. Each field is read from the environment variable of its upper-case name
    (``DATABASE_URL``, ``BROKER_URL``, ...). Empty URLs and roots default to files under
    ``VAR_DIR`` (``./var``): SQLite in WAL mode, the filesystem broker and the artifact store."""

    model_config = SettingsConfigDict(extra="ignore")

    var_dir: Path = Path("var")
    database_url: str = ""
    broker_url: str = ""
    artifact_root: Path | None = None
    queue: str = "ascent"

    max_request_bytes: int = 2_000_000
    max_scenario_bytes: int = 1_000_000
    max_samples: int = 200_000
    job_time_limit_s: float = 3600.0

    heartbeat_interval_s: float = 0.5
    heartbeat_timeout_s: float = 30.0
    reaper_interval_s: float = 5.0
    max_attempts: int = 3
    # ascent serve: the worker's warm shutdown, then a kill (within docker stop's 10 s)
    shutdown_grace_s: float = 8.0

    secret: str = "change-me"
    session_max_age_s: int = 14 * 24 * 3600
    # the session cookie's Secure flag: unset, on when the request came over https (its scheme
    # or X-Forwarded-Proto); true or false to force it
    session_cookie_secure: bool | None = None
    # origins (scheme://host[:port], comma-separated) besides the server's own from which a
    # browser may send state-changing requests with the session cookie (app/api/csrf.py)
    trusted_origins: str = ""
    # who may create teams (POST /teams) and accounts (POST /teams/{id}/members with a
    # password): site admins only, unless opened to every user (teams) or team admin (accounts)
    open_team_creation: bool = False
    open_account_creation: bool = False

    @model_validator(mode="after")
    def _defaults(self) -> Settings:
        var = self.var_dir.resolve()
        if not self.database_url:
            self.database_url = f"sqlite:///{var / 'ascent.db'}"
        if not self.broker_url:
            self.broker_url = "filesystem://"
        if self.artifact_root is None:
            self.artifact_root = var / "artifacts"
        return self

    @property
    def broker_dir(self) -> Path:
        """Folder of the filesystem broker (used when BROKER_URL is ``filesystem://``)."""
        return self.var_dir.resolve() / "broker"

    @property
    def trusted_origin_set(self) -> frozenset[str]:
        return frozenset(o.strip().rstrip("/").lower() for o in self.trusted_origins.split(",")
                         if o.strip())

    @property
    def cores(self) -> int:
        return os.cpu_count() or 1


# JSON Schema key of a number whose largest value is a setting (``setting_maximum``)
SETTING_MAXIMUM = "x-maximum-setting"


def setting_maximum(name: str) -> dict[str, str]:
    """``json_schema_extra`` of a number bounded by setting ``name``: the served schemas state
    the app's value as the ``maximum`` (``resolve_maxima``); the route or service checks it."""
    return {SETTING_MAXIMUM: name}


def resolve_maxima(node: Any, settings: Settings) -> Any:
    """``node`` (a JSON Schema, changed in place) with each ``SETTING_MAXIMUM`` marker replaced
    by ``maximum``: that setting's value."""
    if isinstance(node, dict):
        name = node.pop(SETTING_MAXIMUM, None)
        if name is not None:
            node["maximum"] = getattr(settings, name)
        for value in node.values():
            resolve_maxima(value, settings)
    elif isinstance(node, list):
        for value in node:
            resolve_maxima(value, settings)
    return node


@lru_cache(maxsize=1)
def get_settings() -> Settings:
    """The process-wide settings, read once from the environment on first use."""
    return Settings()
