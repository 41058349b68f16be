"""Registry of job types: each names its options model. New analyses register here."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict


class SimulateOptions(BaseModel):
    model_config = ConfigDict(extra="forbid")
    dof: Literal[3] = 3


@dataclass(frozen=True)
class JobType:
    name: str
    options: type[BaseModel]
    description: str


_TYPES: tuple[JobType, ...] = (
    JobType("simulate", SimulateOptions, "3-DoF simulation of a scenario version"),
)


def job_types() -> dict[str, JobType]:
    """Supported job types by name (optimize, linearize, montecarlo and loads plug in here)."""
    return {t.name: t for t in _TYPES}


def sample_estimate(scenario: Any) -> int:
    """Upper bound on the output samples a scenario can produce."""
    return int(scenario.mission.max_duration_s / scenario.simulation.output_step_s) + 1
