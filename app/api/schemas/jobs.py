from __future__ import annotations

from datetime import datetime
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from app.api.schemas.scenarios import Page


class JobIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
    type: str = Field(min_length=1, max_length=40, examples=["simulate"])
    scenario_version: int = Field(ge=1, le=2**31 - 1, description="id of a scenario version")
    options: dict[str, Any] = Field(default_factory=dict)


class JobOut(BaseModel):
    id: int
    type: str
    state: str
    progress: float
    message: str
    attempts: int
    cancel_requested: bool
    error: str | None
    options: dict[str, Any]
    scenario_version_id: int
    scenario_id: int | None = Field(
        default=None, description="the scenario of the version the job ran")
    scenario_version: int | None = Field(
        default=None, description="that version's number: the UI links to "
        "#/scenarios/{scenario_id}?v={scenario_version}")
    team_id: int
    created_by: int | None
    created_at: datetime
    started_at: datetime | None
    finished_at: datetime | None
    heartbeat_at: datetime | None


class JobPage(Page):
    items: list[JobOut]


class JobTypeOut(BaseModel):
    """A job type: what it does and the JSON Schema of its ``options``."""

    description: str
    options: dict[str, Any] = Field(description="JSON Schema of the job's options")
