"""Sensors and navigation section of a scenario: IMU, GNSS receiver, navigation mode.

Defaults are "everything off": a perfect IMU at the centre of mass, and ideal navigation (the
guidance reads the true state). Vectors of three are per sensor axis (body x, y, z).
"""

from __future__ import annotations

from typing import Literal

from pydantic import model_validator

from .base import SpecModel, quantity, require_length, text

_ZERO3 = [0.0, 0.0, 0.0]


def _require_three(model: SpecModel, names: tuple[str, ...]) -> None:
    for name in names:
        require_length(getattr(model, name), 3, name, "[x, y, z]")


class Gyro(SpecModel):
    """Rate-integrating gyro triad: output is the angle increment of each IMU period."""

    bias_rad_s: list[float] = quantity(
        _ZERO3, unit="rad/s", description="Fixed bias per axis, unknown to the navigation (dispersed by Monte Carlo)"
    )
    bias_sigma_rad_s: float = quantity(
        0.0, unit="rad/s", description="1-sigma turn-on bias per axis, drawn once per run", ge=0
    )
    bias_walk_rad_s_sqrt_s: float = quantity(
        0.0, unit="rad/s/sqrt(s)", description="Bias random walk (rate-random-walk) density", ge=0
    )
    angle_random_walk_rad_sqrt_s: float = quantity(
        0.0, unit="rad/sqrt(s)", description="Angle random walk (white rate noise density)", ge=0
    )
    scale_factor_ppm: list[float] = quantity(
        _ZERO3, unit="ppm", description="Scale-factor error per axis"
    )
    misalignment_deg: list[float] = quantity(
        _ZERO3, unit="deg", description="Small rotation of the gyro triad from the body axes"
    )
    pulse_rad: float = quantity(
        0.0, unit="rad", description="Angle per output pulse count (0: no quantisation)", ge=0
    )

    @model_validator(mode="after")
    def _check(self) -> Gyro:
        _require_three(self, ("bias_rad_s", "scale_factor_ppm", "misalignment_deg"))
        return self


class Accelerometer(SpecModel):
    """Velocity-integrating accelerometer triad: output is the specific-force increment."""

    bias_m_s2: list[float] = quantity(
        _ZERO3, unit="m/s^2", description="Fixed bias per axis, unknown to the navigation (dispersed by Monte Carlo)"
    )
    bias_sigma_m_s2: float = quantity(
        0.0, unit="m/s^2", description="1-sigma turn-on bias per axis, drawn once per run", ge=0
    )
    bias_walk_m_s2_sqrt_s: float = quantity(
        0.0, unit="m/s^2/sqrt(s)", description="Bias random walk density", ge=0
    )
    velocity_random_walk_m_s_sqrt_s: float = quantity(
        0.0, unit="m/s/sqrt(s)", description="Velocity random walk (white specific-force noise)", ge=0
    )
    scale_factor_ppm: list[float] = quantity(
        _ZERO3, unit="ppm", description="Scale-factor error per axis"
    )
    misalignment_deg: list[float] = quantity(
        _ZERO3, unit="deg", description="Small rotation of the accelerometer triad from the body axes"
    )
    pulse_m_s: float = quantity(
        0.0, unit="m/s", description="Velocity per output pulse count (0: no quantisation)", ge=0
    )

    @model_validator(mode="after")
    def _check(self) -> Accelerometer:
        _require_three(self, ("bias_m_s2", "scale_factor_ppm", "misalignment_deg"))
        return self


class Imu(SpecModel):
    """Strapdown inertial measurement unit (reference 001, sec. 5: pulse-count increments)."""

    rate_hz: float = quantity(100.0, unit="Hz", description="Output rate of the increments", gt=0)
    station_m: float | None = quantity(
        None, unit="m", description="Station from the nose along the body axis (null: at the CG)", ge=0
    )
    gyro: Gyro = text(Gyro(), description="Gyro triad errors")
    accel: Accelerometer = text(Accelerometer(), description="Accelerometer triad errors")


class Gnss(SpecModel):
    """GNSS receiver: position and velocity fixes with white noise."""

    rate_hz: float = quantity(1.0, unit="Hz", description="Fix rate", gt=0)
    antenna_station_m: float | None = quantity(
        None, unit="m", description="Antenna station from the nose (null: at the IMU)", ge=0
    )
    position_sigma_m: float = quantity(3.0, unit="m", description="1-sigma position noise per axis", gt=0)
    velocity_sigma_m_s: float = quantity(
        0.1, unit="m/s", description="1-sigma velocity noise per axis", gt=0
    )
    use_velocity: bool = text(True, description="Also use the velocity fix in the filter")


class Ekf(SpecModel):
    """Tuning of the GNSS-aided error-state Kalman filter (Groves 2013, ch. 14)."""

    process_noise_scale: float = quantity(
        1.0, unit="1", description="Factor on the process noise derived from the IMU model", gt=0
    )
    measurement_noise_scale: float = quantity(
        1.0, unit="1", description="Factor on the GNSS noise variances", gt=0
    )
    covariance_periods: int = quantity(
        1, unit="1", description="IMU periods per covariance propagation (1: every period)",
        ge=1, le=100,
    )


class Navigation(SpecModel):
    """Navigation mode, initial alignment errors (1 sigma, drawn per run) and filter tuning."""

    mode: Literal["ideal", "ins", "ins_gnss"] = text(
        "ideal", description="ideal: true state; ins: free strapdown INS; ins_gnss: INS + GNSS EKF"
    )
    initial_position_sigma_m: float = quantity(
        0.0, unit="m", description="1-sigma initial position error per axis", ge=0
    )
    initial_velocity_sigma_m_s: float = quantity(
        0.0, unit="m/s", description="1-sigma initial velocity error per axis", ge=0
    )
    initial_attitude_sigma_deg: float = quantity(
        0.0, unit="deg", description="1-sigma initial attitude (alignment) error per axis", ge=0
    )
    ekf: Ekf = text(Ekf(), description="Kalman-filter tuning (mode ins_gnss)")


class Sensors(SpecModel):
    """IMU, GNSS and navigation settings."""

    imu: Imu = text(Imu(), description="Inertial measurement unit")
    gnss: Gnss = text(Gnss(), description="GNSS receiver")
    navigation: Navigation = text(Navigation(), description="Navigation mode and tuning")
