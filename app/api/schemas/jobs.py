from __future__ import annotations

from datetime import datetime
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field, WithJsonSchema

from app.api.schemas.scenarios import Page
from app.services.jobtypes import JOB_TYPE_NAMES
from contract.jobtypes import JOB_TYPES


def _options_by_type(schema: dict[str, Any]) -> None:
    """The JSON Schema of a submission states the ``options`` of each job type: one branch per
    type, its ``type`` constant and its options model's schema. The route checks the options
    with that model (``services.jobs.check_options``, which names the field of an error)."""
    branches = []
    for name, job_type in JOB_TYPES.items():
        options = job_type.options.model_json_schema()
        if "$defs" in options:  # an inline branch cannot hold definitions of its own
            raise ValueError(f"the options of job type {name!r} must be flat")
        branches.append({"properties": {"type": {"const": name}, "options": options}})
    schema["oneOf"] = branches


class JobIn(BaseModel):
    model_config = ConfigDict(extra="forbid", json_schema_extra=_options_by_type)
    # one of the registry's names; another is refused by ``check_options`` (a 422 that lists them)
    type: Annotated[str, WithJsonSchema({"type": "string", "enum": list(JOB_TYPE_NAMES)})] = \
        Field(examples=["simulate"])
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


class JobMenuEntryOut(BaseModel):
    """An entry of the editor's Run menu: it opens the type's run dialog with ``preset``."""

    key: str = Field(description="unique among the menu's entries")
    title: str
    description: str
    preset: dict[str, Any] = Field(description="options the dialog starts from")


class JobTypeOut(BaseModel):
    """A job type of the job-type table (``contract.jobtypes``): what it does, the JSON Schema
    of its ``options``, whether it fans out into tasks of its own, the dashboard figure
    builders of its result, the files it writes and its Run menu entries."""

    description: str
    options: dict[str, Any] = Field(description="JSON Schema of the job's options")
    fan_out: bool = Field(description="the job splits into tasks of its own (Monte Carlo)")
    figures: list[str] = Field(description="the dashboard's figure builders of its result")
    artifacts: list[str] = Field(description="the files a successful run always writes")
    menu: list[JobMenuEntryOut] = Field(description="the Run menu's entries of this type")
