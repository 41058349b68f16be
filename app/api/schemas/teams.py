from __future__ import annotations

from datetime import datetime

from pydantic import BaseModel, ConfigDict, Field

from storage.models.auth import Role


class TeamCreate(BaseModel):
    model_config = ConfigDict(extra="forbid")
    name: str = Field(min_length=1, max_length=100)


class TeamOut(BaseModel):
    id: int
    name: str
    role: str


class MemberAdd(BaseModel):
    model_config = ConfigDict(extra="forbid")
    username: str = Field(min_length=1, max_length=100)
    role: Role = Role.viewer
    password: str | None = Field(default=None, min_length=8, max_length=1000,
                                 description="creates the user when they do not exist yet")


class MemberUpdate(BaseModel):
    model_config = ConfigDict(extra="forbid")
    role: Role


class MemberOut(BaseModel):
    user_id: int
    username: str
    role: str
    since: datetime | None = Field(default=None, description="when they joined the team")
