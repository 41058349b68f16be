"""Jobs: the SQL row is the truth about a job's state, progress and heartbeat."""

from __future__ import annotations

from datetime import datetime
from enum import StrEnum
from typing import Any

from sqlalchemy import JSON, Column, Text
from sqlmodel import Field, SQLModel

from storage.models.base import utcnow


class JobState(StrEnum):
    queued = "queued"
    running = "running"
    succeeded = "succeeded"
    # ended and stored its result, but the flight audit found an error in it (engine.audit):
    # a finished job is not yet a physical result
    succeeded_with_findings = "succeeded_with_findings"
    failed = "failed"
    cancelled = "cancelled"


TERMINAL_STATES = frozenset({JobState.succeeded, JobState.succeeded_with_findings,
                             JobState.failed, JobState.cancelled})
# the states of a job whose result is stored
RESULT_STATES = frozenset({JobState.succeeded, JobState.succeeded_with_findings})


class Job(SQLModel, table=True):
    __tablename__ = "jobs"
    id: int | None = Field(default=None, primary_key=True)
    team_id: int = Field(foreign_key="teams.id", index=True)
    type: str = Field(max_length=40, index=True)
    state: str = Field(default=JobState.queued.value, max_length=32, index=True)
    progress: float = 0.0
    message: str = Field(default="", max_length=500)
    heartbeat_at: datetime | None = None
    attempts: int = 0
    cancel_requested: bool = False
    error: str | None = Field(default=None, sa_column=Column(Text))
    options: dict[str, Any] = Field(default_factory=dict, sa_column=Column(JSON, nullable=False))
    scenario_version_id: int = Field(foreign_key="scenario_versions.id", index=True)
    created_by: int | None = Field(default=None, foreign_key="users.id")
    created_at: datetime = Field(default_factory=utcnow)
    started_at: datetime | None = None
    finished_at: datetime | None = None
    # when the job's task message was last handed to the broker (None: not yet); the reaper
    # publishes a queued job again when its message may not exist (``worker.outbox``)
    published_at: datetime | None = None
