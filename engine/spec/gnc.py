"""Guidance, navigation and control of the 6-DoF simulation: actuator, autopilot, guidance.

Angles of the autopilot are attitude errors about the body axes (rad): the small rotation
that takes the vehicle to its reference attitude. Deflections are positive when they make a
positive moment about the body axis (pitch up, yaw right, roll right).
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from .base import SpecModel, quantity, require_increasing, require_length, text
from .mission import TargetOrbit
from .sensors import Sensors


class Actuator(SpecModel):
    """Second-order TVC actuator per axis, with rate and position limits."""

    natural_frequency_rad_s: float = quantity(
        60.0, unit="rad/s", description="Natural frequency wn", gt=0)
    damping: float = quantity(0.7, unit="1", description="Damping ratio", gt=0)
    rate_limit_deg_s: float = quantity(
        40.0, unit="deg/s", description="Largest deflection rate", gt=0)


class Rcs(SpecModel):
    """Reaction control: torques on the axes the TVC cannot control (all axes in phases
    without a gimballed engine, roll when the gimbal has no roll arm)."""

    torque_max_Nm: float = quantity(
        50.0, unit="N*m", description="Largest torque per axis (0: no reaction control)", ge=0)
    full_command_rad: float = quantity(
        0.1, unit="rad", description="Autopilot command that gives the full torque "
        "(proportional below it)", gt=0)


class DiscreteFilter(SpecModel):
    """A discrete transfer function b(z)/a(z) in powers of z^-1, at the controller rate."""

    num: list[float] = quantity(unit="1", description="Numerator b0, b1, ... (z^-1 powers)",
                                min_length=1)
    den: list[float] = quantity(unit="1", description="Denominator a0, a1, ... (a0 != 0)",
                                min_length=1)

    @model_validator(mode="after")
    def _check(self) -> DiscreteFilter:
        if self.den[0] == 0:
            raise ValueError("den: a0 must not be 0")
        return self


class AxisGains(SpecModel):
    """PID gains of one axis, constant or scheduled on mission time or dynamic pressure.

    delta = kp * error + ki * integral(error) - kd * rate (rad, rad/s -> rad).
    """

    kp: list[float] = quantity(unit="1", description="Proportional gain (rad/rad)", min_length=1)
    kd: list[float] = quantity(unit="s", description="Rate gain (rad per rad/s)", min_length=1)
    ki: list[float] | None = quantity(None, unit="1/s", description="Integral gain")
    schedule: Literal["constant", "time", "dynamic_pressure"] = text(
        "constant", description="What the gains are scheduled on")
    x: list[float] | None = quantity(
        None, unit="s or Pa", description="Schedule breakpoints (time in s or q in Pa)")
    rate_filter: DiscreteFilter | None = text(None, description="Filter on the measured rate")
    bending_filter: DiscreteFilter | None = text(
        None, description="Filter on the deflection command (bending attenuation)")

    @model_validator(mode="after")
    def _check(self) -> AxisGains:
        n = len(self.kp)
        if self.schedule == "constant":
            if n != 1:
                raise ValueError("kp: constant gains have one entry")
        else:
            if self.x is None:
                raise ValueError("x: required for a scheduled gain")
            require_increasing(self.x, "x")
            require_length(self.kp, len(self.x), "kp", "x")
        require_length(self.kd, n, "kd", "kp")
        require_length(self.ki, n, "ki", "kp")
        return self


def _default_pitch() -> AxisGains:
    return AxisGains(kp=[2.0], kd=[0.6])


def _default_roll() -> AxisGains:
    return AxisGains(kp=[1.0], kd=[0.3])


class Autopilot(SpecModel):
    """PID attitude autopilot per axis at its own discrete rate."""

    rate_hz: float = quantity(100.0, unit="Hz", description="Controller rate", gt=0, le=2000)
    delay_s: float = quantity(
        0.0, unit="s", description="Measurement-to-command latency (sensor and computation): "
        "the command computed from the measurements sampled at t_k reaches the actuator at "
        "t_k + delay_s (6-DoF: in burning phases, whose commands pass through the "
        "controller's rate; a coast's reaction control is not delayed)", ge=0, le=0.2)
    pitch: AxisGains = Field(default_factory=_default_pitch, description="Pitch axis")
    yaw: AxisGains = Field(default_factory=_default_pitch, description="Yaw axis")
    roll: AxisGains = Field(default_factory=_default_roll, description="Roll axis")


class CutoffState(SpecModel):
    """The state a burn ends in (its downrange position free): what an optimal program
    reaches at its cutoff, anywhere on its orbit, not only at an apsis."""

    radius_m: float = quantity(unit="m", description="Distance from the planet's centre", gt=0)
    speed_m_s: float = quantity(unit="m/s", description="Inertial speed", gt=0)
    flight_path_angle_deg: float = quantity(
        unit="deg", description="Inertial flight-path angle above the local horizontal",
        gt=-90, lt=90)
    inclination_deg: float = quantity(unit="deg", description="Inclination of the orbit plane",
                                      ge=0, le=180)
    raan_deg: float = quantity(
        unit="deg", description="Right ascension of the ascending node, from the lift-off "
        "meridian (the plane's normal is fixed; not the plane through the position at the "
        "first update)")


class PhaseGuidance(SpecModel):
    """Guidance of one phase: its open-loop attitude law, or Powered Explicit Guidance."""

    phase: str = text(description="Phase name")
    mode: Literal["open_loop", "peg"] = text(
        "open_loop", description="open_loop: the phase's attitude law (tables scheduled by "
        "time, altitude or non-gravitational velocity); peg: closed-loop to the target orbit")
    cutoff: Literal["perigee", "current_radius", "state"] = text(
        "perigee", description="PEG: insert at the target perigee, at the radius reached, or "
        "into the cutoff state `state`")
    target: TargetOrbit | None = text(
        None, description="PEG: the orbit of this burn (default mission.target_orbit), such "
        "as a parking or transfer orbit")
    state: CutoffState | None = text(
        None, description="PEG with cutoff 'state': the state to cut off in (the optimizer "
        "writes its replay's state at the end of each guided burn)")
    phase_end: Literal["armed", "burnout"] = text(
        "armed", description="PEG: armed: the phase's end condition races the guidance "
        "cutoff (a back-up); burnout: guidance owns the cutoff and only the condition's "
        "burnouts and back-up timer stay armed, the rest being the open-loop program's cutoff "
        "(flown when guidance is off, as the optimizer's replay)")

    @model_validator(mode="after")
    def _check(self) -> PhaseGuidance:
        if (self.cutoff == "state") != (self.state is not None):
            raise ValueError("state: give it exactly when cutoff is 'state'")
        return self


class Guidance(SpecModel):
    """Guidance rate and the per-phase modes (phases not listed fly open loop)."""

    rate_hz: float = quantity(10.0, unit="Hz", description="Guidance rate", gt=0, le=100)
    phases: list[PhaseGuidance] = Field(default_factory=list, description="Per-phase guidance")
    open_loop: Literal["laws", "reference_tables"] = text(
        "laws", description="laws: fly the phases' attitude laws as written; reference_tables: "
        "fly vertical and gravity-turn phases on pitch/yaw tables exported from the 3-DoF run "
        "of the scenario (reference 000 §3.3); a kick keeps its law, a function of time")
    table_node_s: float = quantity(
        4.0, unit="s", description="reference_tables: spacing of the table nodes", gt=0)
    engagement_blend_s: float | None = quantity(
        None, unit="s", description="6-DoF: where PEG engages after an open-loop phase, the "
        "commanded axis passes from the phase's own law to the guidance direction over this "
        "time, smoothly (zero rate at both ends), instead of stepping onto it. None: a step",
        gt=0, le=60)


class Blocks(SpecModel):
    """Dynamics blocks of the 6-DoF model, each switched on or off."""

    actuator: bool = text(True, description="TVC actuator dynamics (off: deflection = command)")
    slosh: bool = text(True, description="Slosh modes of vehicle.flexibility.slosh")
    bending: bool = text(True, description="Bending modes of vehicle.flexibility.bending")
    tail_wags_dog: bool = text(True, description="Engine inertia reactions and pseudo-gravity "
                               "(reference 001 §4, reference 000 Table 1)")
    jet_damping: bool = text(True, description="Jet damping moment of the exhaust flow")
    inertia_rate: bool = text(True, description="The dI/dt term of Euler's equations")
    rate_alpha: bool = text(
        True, description="The normal force sees the air velocity at the centre of pressure: "
        "the -l_CP theta'/V term of the angle of attack (reference 000 eq. 3)")
    aero_damping: bool = text(
        True, description="The C_mq / C_lp damping moments of aerodynamics[].moments, a "
        "separate effect: with rate_alpha on, give C_mq without the normal force's own rate "
        "part (-2 C_N_alpha (l_CP / L)^2), or that part is counted twice")


class SixDof(SpecModel):
    """Settings of the 6-DoF simulation."""

    dynamics_rate_hz: float = quantity(
        100.0, unit="Hz", description="Fixed RK4 rate of the dynamics (a multiple of the "
        "controller rate)", gt=0, le=5000)
    output_step_s: float = quantity(0.1, unit="s", description="Spacing of the time series",
                                    gt=0)
    coast_rate_hz: float = quantity(
        10.0, unit="Hz", description="Dynamics and controller rate in phases where nothing "
        "burns (no TVC: the actuator and bending states are held; reaction control only)",
        gt=0, le=5000)
    blocks: Blocks = Field(default_factory=Blocks, description="Dynamics blocks")


class Gnc(SpecModel):
    """Guidance, navigation and control of the 6-DoF simulation."""

    actuator: Actuator = Field(default_factory=Actuator, description="TVC actuator")
    rcs: Rcs = Field(default_factory=Rcs, description="Reaction control system")
    autopilot: Autopilot = Field(default_factory=Autopilot, description="Autopilot")
    guidance: Guidance = Field(default_factory=Guidance, description="Guidance")
    sixdof: SixDof = Field(default_factory=SixDof, description="6-DoF simulation settings")
    sensors: Sensors = Field(default_factory=Sensors,
                             description="IMU, GNSS and navigation (ideal by default)")
