from __future__ import annotations

from datetime import datetime
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, model_validator

# Top-level keys by which a body is a scenario document itself rather than {name?, content}.
_SCENARIO_KEYS = frozenset({"schema_version", "environment", "vehicle", "mission"})


class ScenarioIn(BaseModel):
    """``{name?, content}``, or a scenario file posted as it is (then named by its own name)."""

    model_config = ConfigDict(extra="forbid")
    name: str | None = Field(default=None, min_length=1, max_length=200,
                             description="defaults to the scenario's own name")
    content: dict[str, Any] = Field(description="the scenario JSON (see GET /schema)")

    @model_validator(mode="before")
    @classmethod
    def _bare_document(cls, data: Any) -> Any:
        """A scenario file as it is (``ascent validate``'s input) is its own content."""
        if isinstance(data, dict) and "content" not in data and _SCENARIO_KEYS & data.keys():
            return {"content": data}
        return data


class VersionOut(BaseModel):
    id: int
    number: int
    content_hash: str
    created_at: datetime
    created_by: int | None = None


class ScenarioHead(BaseModel):
    """A scenario and one version of it, without the content."""

    id: int
    name: str
    team_id: int
    created_at: datetime
    updated_at: datetime
    version: VersionOut


class ScenarioOut(ScenarioHead):
    content: dict[str, Any]


class ScenarioItem(BaseModel):
    id: int
    name: str
    latest_version: int
    updated_at: datetime
    created_by: int | None = None


class Page(BaseModel):
    total: int
    limit: int
    offset: int


class ScenarioPage(Page):
    items: list[ScenarioItem]


class Validation(BaseModel):
    valid: bool
    content_hash: str | None = None
    errors: list[dict[str, str]] = []


class Change(BaseModel):
    path: str
    op: str
    a: Any = None
    b: Any = None


class DiffOut(BaseModel):
    a: int
    b: int
    changes: list[Change]
