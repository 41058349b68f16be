"""Optimization section of a scenario: objective, free quantities, constraints, transcription."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from .base import SpecModel, quantity, text


class PhaseFreedom(SpecModel):
    """What the optimizer may change in one phase. Unset fields take the defaults below."""

    phase: str = text(description="Name of the phase")
    control: Literal["attitude", "fixed"] | None = text(
        None, description="attitude: pitch/yaw history is free; fixed: keep the phase's law. "
        "Default: attitude for table laws, fixed otherwise")
    free_duration: bool | None = text(
        None, description="Let the optimizer choose the duration of a time-ended phase "
        "(coast length). Phases ended by other conditions always have free durations")
    duration_min_s: float | None = quantity(None, unit="s", description="Lower bound of the duration", ge=0)
    duration_max_s: float | None = quantity(None, unit="s", description="Upper bound of the duration", gt=0)
    pitch_rate_max_deg_s: float | None = quantity(
        None, unit="deg/s", description="Bound on the pitch and yaw rates of a free attitude", gt=0)
    free_kick: bool = text(True, description="Kick phases: let the optimizer choose the kick angle")
    intervals: int | None = quantity(
        None, unit="1", description="Transcription intervals in this phase", ge=1, le=200)


class PathLimits(SpecModel):
    """Path constraints applied at every node of every phase; ``max_q_no_aero_Pa`` at those of
    the phases whose configuration has no aerodynamics."""

    max_q_Pa: float | None = quantity(None, unit="Pa", description="Largest dynamic pressure", gt=0)
    max_qalpha_Pa_deg: float | None = quantity(
        None, unit="Pa*deg", description="Largest dynamic pressure times angle of attack", gt=0)
    max_axial_g: float | None = quantity(None, unit="g", description="Largest axial load factor", gt=0)
    min_altitude_m: float | None = quantity(None, unit="m", description="Lowest altitude after lift-off")
    max_q_no_aero_Pa: float = quantity(
        1.0, unit="Pa", description="Largest dynamic pressure in a phase whose configuration has "
        "no aerodynamics (upper stages, coasts above the air): the optimizer keeps those phases "
        "out of the air they do not model, since they fly drag-free. At 1 Pa the missing drag "
        "of an upper stage costs well under 1 m/s per minute; a nominal flight above 10 Pa "
        "there (or above this limit, if larger) is an error", gt=0)


class EventConstraint(SpecModel):
    """A bound on an output channel at a named event (the end of the phase carrying it)."""

    event: str = text(description="Event name, as in mission.phases[].event.name")
    channel: str = text(description="Output channel, such as q_Pa or heat_flux_W_m2")
    max: float | None = quantity(None, unit="channel", description="Upper bound, in the channel's unit")
    min: float | None = quantity(None, unit="channel", description="Lower bound, in the channel's unit")

    @model_validator(mode="after")
    def _check(self) -> EventConstraint:
        if self.max is None and self.min is None:
            raise ValueError("max: give max, min or both")
        return self


class StateTarget(SpecModel):
    """An explicit terminal target on an output channel at injection."""

    channel: str = text(description="Output channel, such as alt_m or flight_path_angle_I_deg")
    value: float = quantity(unit="channel", description="Target value, in the channel's unit")


class TranscriptionSettings(SpecModel):
    """How the problem becomes an NLP."""

    method: Literal["collocation", "multiple_shooting"] = text(
        "collocation", description="Legendre-Gauss-Radau collocation or multiple shooting")
    intervals: int = quantity(5, unit="1", description="Default intervals per phase", ge=1, le=200)
    degree: int = quantity(
        3, unit="1", description="Collocation: polynomial degree per interval", ge=1, le=9)
    steps: int = quantity(
        4, unit="1", description="Multiple shooting: RK4 steps per interval", ge=1, le=50)
    max_interval_burn_s: float = quantity(
        5.0, unit="s", description="Longest interval in a powered phase (more intervals are "
        "used when needed); the table and atmosphere kinks make accuracy first order in it",
        gt=0)
    max_interval_vacuum_s: float = quantity(
        20.0, unit="s", description="Longest interval in a powered phase flown outside the "
        "sensible atmosphere (dynamic pressure under 10 Pa along the initial guess), where the "
        "dynamics are smooth", gt=0)
    max_interval_coast_s: float = quantity(
        60.0, unit="s", description="Longest interval in a phase where nothing burns", gt=0)


class Optimization(SpecModel):
    """The ascent optimization problem."""

    objective: Literal["max_payload", "max_final_mass", "min_time", "min_propellant"] = text(
        "max_final_mass", description="What to optimize")
    payload_element: str | None = text(
        None, description="max_payload: the element whose dry mass is the payload")
    payload_min_kg: float = quantity(0.0, unit="kg", description="max_payload: lower bound", ge=0)
    payload_max_kg: float = quantity(1e6, unit="kg", description="max_payload: upper bound", gt=0)
    free_launch_azimuth: bool = text(False, description="Let the optimizer choose the azimuth")
    phases: list[PhaseFreedom] = Field(default_factory=list, description="Per-phase freedoms")
    path: PathLimits = Field(default_factory=PathLimits, description="Path constraints")
    events: list[EventConstraint] = Field(default_factory=list, description="Event constraints")
    terminal: list[StateTarget] = Field(
        default_factory=list, description="Explicit terminal targets; by default the target orbit")
    closed_loop: bool = text(
        True, description="The optimal scenario flies every burn that can be cut off (a "
        "liquid stage's last phase, not ended on its burnout alone) under PEG into the state "
        "the replay cuts it off in, guidance owning the cutoff; off: the open-loop program "
        "and the scenario's own guidance entries")
    guidance_reserve_s: float = quantity(
        3.0, unit="s", description="closed_loop: burn time of propellant each guided burn "
        "keeps at its cutoff, so that guidance, not depletion, ends it (reference 001 §14 "
        "designs for about 3 s; the flight audit's floor is 2 s)", ge=0)
    transcription: TranscriptionSettings = Field(
        default_factory=TranscriptionSettings, description="Transcription")
    ipopt: dict[str, float | int | str] = Field(
        default_factory=dict, description="IPOPT options, such as max_iter or tol")

    @model_validator(mode="after")
    def _check(self) -> Optimization:
        if self.objective == "max_payload" and self.payload_element is None:
            raise ValueError("payload_element: required for objective max_payload")
        return self
