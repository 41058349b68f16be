from __future__ import annotations

from typing import Any

from pydantic import BaseModel


class ArtifactOut(BaseModel):
    name: str
    kind: str
    sha256: str
    size: int
    url: str


class ResultOut(BaseModel):
    job_id: int
    summary: dict[str, Any]
    verdicts: list[Any]
    artifacts: list[ArtifactOut]


class SeriesOut(BaseModel):
    job_id: int
    method: str
    n: int
    units: dict[str, str]
    descriptions: dict[str, str] = {}
    series: dict[str, list[float | None]]
