"""Registry of job types: each names its options model. New analyses register here."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator


class SimulateOptions(BaseModel):
    """``sample``, ``seed`` and ``samples`` together re-run sample k of a Monte Carlo campaign
    of the scenario (its scalars equal the campaign's row k)."""

    model_config = ConfigDict(extra="forbid")
    dof: Literal[3, 6] = 3
    sample: int | None = Field(default=None, ge=0)
    seed: int | None = Field(default=None, ge=0, le=2**63 - 1)
    samples: int | None = Field(default=None, ge=1)

    @model_validator(mode="after")
    def _campaign(self) -> SimulateOptions:
        given = [v is not None for v in (self.sample, self.seed, self.samples)]
        if any(given) and not all(given):
            raise ValueError("sample, seed and samples: give all three to re-run a sample")
        if self.sample is not None and self.sample >= self.samples:
            raise ValueError("sample: must be < samples")
        return self


class OptimizeOptions(BaseModel):
    model_config = ConfigDict(extra="forbid")
    method: Literal["collocation", "multiple_shooting"] | None = None


class MonteCarloOptions(BaseModel):
    """``samples`` and ``seed`` default to the scenario's ``dispersions`` (pinned at submit)."""

    model_config = ConfigDict(extra="forbid")
    samples: int | None = Field(default=None, ge=1)
    seed: int | None = Field(default=None, ge=0, le=2**63 - 1)
    chunk_size: int = Field(default=50, ge=1, le=100_000)
    dof: Literal[3, 6] = 3


class LoadsOptions(BaseModel):
    """Loads on the 3-DoF trajectory of the scenario (its ``loads`` section is required)."""

    model_config = ConfigDict(extra="forbid")
    dof: Literal[3] = 3


class LinearizeOptions(BaseModel):
    """Linearization along the 6-DoF closed-loop trajectory (points every ``step_s`` from
    lift-off to the end of the last gimballed burn, or at ``times_s``, and at the events),
    with margins and the frozen-point and LTV verification."""

    model_config = ConfigDict(extra="forbid")
    step_s: float = Field(default=5.0, gt=0, le=1000)
    times_s: list[float] | None = Field(default=None, max_length=1000)
    events: bool = True
    verify: bool = True
    dof: Literal[6] = 6


@dataclass(frozen=True)
class JobType:
    name: str
    options: type[BaseModel]
    description: str


_TYPES: tuple[JobType, ...] = (
    JobType("simulate", SimulateOptions,
            "3-DoF or 6-DoF (closed-loop: autopilot, TVC, slosh, bending) simulation"),
    JobType("optimize", OptimizeOptions,
            "ascent optimization (IPOPT), then the optimal program re-simulated"),
    JobType("montecarlo", MonteCarloOptions,
            "Monte Carlo campaign (3-DoF, or 6-DoF batched), fanned out in chunks over the workers"),
    JobType("linearize", LinearizeOptions,
            "linear models (analytic and Jacobian) along the 6-DoF trajectory, stability "
            "margins with the autopilot, frozen-point and LTV verification"),
    JobType("loads", LoadsOptions,
            "ascent structural loads (station N, V, M, gusts, combination, load indicators) "
            "on the 3-DoF trajectory"),
)


def job_types() -> dict[str, JobType]:
    """Supported job types by name (optimize, linearize, montecarlo and loads plug in here)."""
    return {t.name: t for t in _TYPES}


def sample_estimate(scenario: Any) -> int:
    """Upper bound on the output samples a scenario can produce."""
    return int(scenario.mission.max_duration_s / scenario.simulation.output_step_s) + 1
