"""Autopilot data for linear analysis at one point: PD/PID gains and discrete filters.

Control law per axis (discrete, sample time Ts), in the TVC sign of equation (2) where a
positive deflection makes a negative pitching moment, so positive gains stabilize::

    delta_cmd = z^-d * F_bend(z) * [ (kp + ki Ts z/(z - 1)) * theta_m + kd * F_rate(z) * omega_m ]

with theta_m and omega_m the attitude and rate measured at the sensor station (they include
the bending slope when the model has the sensor effect), the integrator a backward-Euler sum
and d the whole samples of the measurement-to-command latency ``delay_s`` = d Ts + eps; its
fraction eps of a sample goes into the plant's discretization (``loop.discretize``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

WHOLE_TOL = 1e-9  #: a delay within this fraction of a sample of a whole number of them is whole


def split_delay(delay_s: float, dt: float) -> tuple[int, float]:
    """(d, eps) with delay_s = d dt + eps and 0 <= eps < dt; a delay within ``WHOLE_TOL``
    samples of d whole ones is exactly d (0.03 s / 0.01 s is 2.9999999999999996 in floating
    point, not 2 samples and a fraction)."""
    r = delay_s / dt
    d = round(r)
    if abs(r - d) <= WHOLE_TOL:
        return int(d), 0.0
    d = math.floor(r)
    return int(d), max(delay_s - d * dt, 0.0)


@dataclass(frozen=True)
class DiscreteFilter:
    """H(z) = num(z) / den(z), coefficients in descending powers of z (proper)."""

    num: tuple[float, ...]
    den: tuple[float, ...]

    def validate(self, path: str) -> None:
        if not self.den or self.den[0] == 0.0:
            raise ValueError(f"{path}.den: leading coefficient must be non-zero")
        if not self.num or len(np.trim_zeros(np.asarray(self.num, float), "f")) > len(self.den):
            raise ValueError(f"{path}.num: the filter must be proper (deg num <= deg den)")
        for name in ("num", "den"):
            for i, v in enumerate(getattr(self, name)):
                if not math.isfinite(v):
                    raise ValueError(f"{path}.{name}[{i}]: must be finite")

    def dc_gain(self) -> float:
        return float(np.polyval(self.num, 1.0) / np.polyval(self.den, 1.0))


@dataclass(frozen=True)
class AxisGains:
    """PID gains of one axis."""

    kp: float  #: attitude gain (rad of deflection per rad of attitude)
    kd: float  #: rate gain (rad per rad/s, i.e. s)
    ki: float = 0.0  #: integral gain (rad per rad s, i.e. 1/s)

    def validate(self, path: str) -> None:
        for name in ("kp", "kd", "ki"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"{path}.{name}: must be finite")


@dataclass(frozen=True)
class GainSchedule:
    """Gains tabulated on ``variable`` ('time_s' or 'dynamic_pressure_pa'), linear in between
    and held constant outside the table."""

    variable: str
    breakpoints: tuple[float, ...]
    kp: tuple[float, ...]
    kd: tuple[float, ...]
    ki: tuple[float, ...] | None = None

    def validate(self, path: str) -> None:
        if self.variable not in ("time_s", "dynamic_pressure_pa"):
            raise ValueError(f"{path}.variable: must be 'time_s' or 'dynamic_pressure_pa'")
        n = len(self.breakpoints)
        if n < 1 or np.any(np.diff(self.breakpoints) <= 0):
            raise ValueError(f"{path}.breakpoints: must be non-empty and strictly increasing")
        for name in ("kp", "kd", "ki"):
            values = getattr(self, name)
            if values is not None and len(values) != n:
                raise ValueError(f"{path}.{name}: must have the length of breakpoints ({n})")

    def at(self, time_s: float, dynamic_pressure_pa: float) -> AxisGains:
        self.validate("schedule")
        x = time_s if self.variable == "time_s" else dynamic_pressure_pa

        def interp(values):
            return float(np.interp(x, self.breakpoints, values)) if values is not None else 0.0

        return AxisGains(interp(self.kp), interp(self.kd), interp(self.ki))


@dataclass(frozen=True)
class AxisAutopilot:
    """Gains and filters of one axis at the point."""

    gains: AxisGains
    rate_filter: DiscreteFilter | None = None  #: on the measured rate
    bending_filter: DiscreteFilter | None = None  #: on the deflection command

    def validate(self, path: str) -> None:
        self.gains.validate(f"{path}.gains")
        for name in ("rate_filter", "bending_filter"):
            filt = getattr(self, name)
            if filt is not None:
                filt.validate(f"{path}.{name}")


@dataclass(frozen=True)
class AutopilotPoint:
    """The autopilot at one point of interest, per axis (yaw None: pitch law in yaw too)."""

    sample_time_s: float
    pitch: AxisAutopilot
    yaw: AxisAutopilot | None = None
    delay_s: float = 0.0  #: measurement-to-command latency (s), ``gnc.autopilot.delay_s``

    @property
    def delay_split(self) -> tuple[int, float]:
        """(d, eps): the delay as d whole samples plus eps in [0, Ts) (``split_delay``)."""
        return split_delay(self.delay_s, self.sample_time_s)

    def axis(self, name: str) -> AxisAutopilot:
        return self.yaw if name == "yaw" and self.yaw is not None else self.pitch

    def validate(self, path: str = "autopilot") -> None:
        if not (math.isfinite(self.sample_time_s) and self.sample_time_s > 0):
            raise ValueError(f"{path}.sample_time_s: must be > 0")
        if not (math.isfinite(self.delay_s) and self.delay_s >= 0):
            raise ValueError(f"{path}.delay_s: must be >= 0")
        self.pitch.validate(f"{path}.pitch")
        if self.yaw is not None:
            self.yaw.validate(f"{path}.yaw")
