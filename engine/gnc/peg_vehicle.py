"""Vehicle model of Powered Explicit Guidance: the remaining burns and their thrust integrals.

Each sample of a batch has the same number S of remaining burns (stages), burned back to back
with no coast between them. Stage k has a constant vacuum thrust F_k [N], exhaust velocity
ve_k [m/s] (= Isp g0), ignition mass m_k [kg] (for the burning stage, stage 0: the current
mass) and burn time b_k [s] (propellant / mass flow). Its thrust acceleration, s seconds after
its ignition, is

    a_k(s) = F_k / (m_k - F_k s / ve_k) = ve_k / (tau_k - s),    tau_k = m_k ve_k / F_k,

tau_k being the time to burn the whole ignition mass. The thrust integrals of UPFG (Brand,
Brown and Higgins, Space Shuttle GN&C Equation Document No. 24, 1973; Jaggers, AIAA 77-1051,
1977) are moments of the thrust acceleration over the time to go T, time measured from now:

    L = int_0^T a dt,  J = int_0^T a t dt,  H = int_0^T a t^2 dt,      (moments M0, M1, M2)
    S = int_0^T int_0^t a ds dt = T L - J,  Q = int_0^T int_0^t a s ds dt = T J - H.

For one stage the moments have the closed form m_j = ve tau^j F_j(b / tau) with
F_j(x) = int_0^x u^j / (1 - u) du = -ln(1 - x) - sum_{i=1..j} x^i / i, evaluated by its
power series for small x (no cancellation); a stage that ignites at T0 contributes its moments
shifted by T0 (binomial expansion of (T0 + s)^j).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

G0_M_S2 = 9.80665  # standard gravity, defines Isp [s] -> exhaust velocity [m/s]
_SERIES_X = 1e-3  # below this b/tau the moments use the power series
_SERIES_TERMS = 6  # (1e-3)^6: the series is truncated below rounding level
_LAST_STAGE_CAP = 25.0  # the extrapolated last stage burns at most 1 - exp(-25) of its mass


def _batch(value: Any, n: int | None, path: str) -> np.ndarray:
    """A float array of shape () or (n,) from a scalar or a length-n sequence, finite."""
    arr = np.asarray(value, dtype=float)
    if arr.ndim > 1 or (arr.ndim == 1 and n is not None and arr.shape[0] != n):
        raise ValueError(f"{path}: must be a scalar or have shape ({n},), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{path}: must be finite")
    return arr


@dataclass(frozen=True)
class PegStage:
    """One remaining burn. Each field is a scalar or an (N,) array over the batch.

    thrust_N: vacuum thrust; exhaust_velocity_m_s: Isp * g0; mass_kg: mass at ignition (the
    current mass for the stage now burning); burn_time_s: burn time remaining.
    """

    thrust_N: Any
    exhaust_velocity_m_s: Any
    mass_kg: Any
    burn_time_s: Any

    @classmethod
    def from_isp(
        cls,
        thrust_N: Any,
        isp_s: Any,
        mass_kg: Any,
        *,
        propellant_kg: Any = None,
        burn_time_s: Any = None,
    ) -> PegStage:
        """A stage from Isp [s] and either its propellant [kg] or its burn time [s]."""
        if (propellant_kg is None) == (burn_time_s is None):
            raise ValueError("stage: give exactly one of propellant_kg and burn_time_s")
        ve = np.asarray(isp_s, dtype=float) * G0_M_S2
        if burn_time_s is None:
            burn_time_s = np.asarray(propellant_kg, float) * ve / np.asarray(thrust_N, float)
        return cls(thrust_N, ve, mass_kg, burn_time_s)


@dataclass(frozen=True)
class PegVehicle:
    """Remaining burns of a batch, as (N, S) arrays [N, m/s, kg, s]; build with ``from_stages``."""

    thrust_N: np.ndarray
    exhaust_velocity_m_s: np.ndarray
    mass_kg: np.ndarray
    burn_time_s: np.ndarray

    @classmethod
    def from_stages(cls, stages: Any, n: int | None = None) -> PegVehicle:
        """Stack a sequence of ``PegStage`` (burn order) into (N, S) arrays and validate them.

        ``n`` is the batch size; by default it is taken from the longest array field (1 if all
        are scalars).
        """
        stages = list(stages)
        if not stages:
            raise ValueError("vehicle.stages: at least one stage is required")
        names = ("thrust_N", "exhaust_velocity_m_s", "mass_kg", "burn_time_s")
        cols: dict[str, list[np.ndarray]] = {name: [] for name in names}
        for k, stage in enumerate(stages):
            for name in names:
                cols[name].append(_batch(getattr(stage, name), n, f"vehicle.stages[{k}].{name}"))
        if n is None:
            n = max([c.shape[0] for v in cols.values() for c in v if c.ndim == 1] or [1])
        arrays = {}
        for name in names:
            try:
                arrays[name] = np.stack([np.broadcast_to(c, (n,)) for c in cols[name]], axis=1)
            except ValueError:
                raise ValueError(f"vehicle.stages.{name}: batch sizes differ") from None
        vehicle = cls(**arrays)
        vehicle.validate()
        return vehicle

    @property
    def n(self) -> int:
        return self.thrust_N.shape[0]

    @property
    def mass_flow_kg_s(self) -> np.ndarray:
        return self.thrust_N / self.exhaust_velocity_m_s

    @property
    def tau_s(self) -> np.ndarray:
        """Time to burn the whole ignition mass at the stage's mass flow, (N, S) [s]."""
        return self.mass_kg * self.exhaust_velocity_m_s / self.thrust_N

    def validate(self) -> None:
        """Raise ValueError naming the field path of the first bad entry."""
        shape = self.thrust_N.shape
        for name in ("exhaust_velocity_m_s", "mass_kg", "burn_time_s"):
            if getattr(self, name).shape != shape or len(shape) != 2:
                raise ValueError(f"vehicle.{name}: must have the shape (N, S) of thrust_N")
        for name in ("thrust_N", "exhaust_velocity_m_s", "mass_kg"):
            _check(getattr(self, name) > 0, name, "must be > 0")
        _check(self.burn_time_s >= 0, "burn_time_s", "must be >= 0")
        _check(self.burn_time_s < self.tau_s, "burn_time_s",
               "must be < mass_kg * exhaust_velocity_m_s / thrust_N (more propellant than mass)")

    def with_burning_stage(self, mass_kg: Any, burn_time_s: Any) -> PegVehicle:
        """The same vehicle with the current mass and burn time remaining of stage 0."""
        mass, burn = self.mass_kg.copy(), self.burn_time_s.copy()
        mass[:, 0] = mass_kg
        burn[:, 0] = burn_time_s
        out = PegVehicle(self.thrust_N, self.exhaust_velocity_m_s, mass, burn)
        out.validate()
        return out


def _check(ok: np.ndarray, name: str, problem: str) -> None:
    if not np.all(ok):
        sample, stage = np.argwhere(~ok)[0]
        raise ValueError(f"vehicle.stages[{stage}].{name}: {problem} (sample {sample})")


def _log_moments(x: np.ndarray) -> tuple[np.ndarray, ...]:
    """F_0, F_1, F_2 of the module docstring, F_j(x) = int_0^x u^j/(1-u) du, for 0 <= x < 1.

    The closed form loses about 3 eps / x^2 of F_2 to cancellation; below x = 1e-3 the power
    series sum_{i > j} x^i / i (six terms, truncated at 1e-18) is used instead.
    """
    f0 = -np.log1p(-x)
    f1 = f0 - x
    f2 = f1 - 0.5 * x * x
    small = x < _SERIES_X
    if np.any(small):
        xs = np.where(small, x, 0.0)
        tail = sum(xs**i / i for i in range(3 + _SERIES_TERMS, 2, -1))
        f2 = np.where(small, tail, f2)
        f1 = np.where(small, tail + 0.5 * xs * xs, f1)
    return f0, f1, f2


def stage_burn_times(vehicle: PegVehicle, dv_m_s: np.ndarray) -> np.ndarray:
    """Burn time of each stage (N, S) [s] to gain the ideal velocity dv_m_s (N,) [m/s].

    Stages burn in order, each to depletion, until the rocket-equation velocity reaches dv; the
    last stage is not capped at its propellant (so a shortfall shows as a negative margin), only
    short of burning its whole mass.
    """
    ve, tau, b = vehicle.exhaust_velocity_m_s, vehicle.tau_s, vehicle.burn_time_s
    full = -ve * np.log1p(-b / tau)
    before = np.cumsum(full, axis=1) - full
    need = np.maximum(np.asarray(dv_m_s, float)[:, None] - before, 0.0)
    capped = np.minimum(need, full)
    capped[:, -1] = np.minimum(need[:, -1], _LAST_STAGE_CAP * ve[:, -1])
    t = -tau * np.expm1(-capped / ve)
    exhausted = need >= full
    exhausted[:, -1] = False
    return np.where(exhausted, b, t)


def thrust_moments(vehicle: PegVehicle, burn_s: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, ...]:
    """Moments M0, M1, M2 (L, J, H) of the thrust acceleration over [0, s] (module docstring).

    burn_s (N, S): the burn time of each stage in this plan (``stage_burn_times``); s (N, M):
    horizons [s]. Returns three (N, M) arrays [m/s, m, m s].
    """
    start = np.cumsum(burn_s, axis=1) - burn_s  # (N, S) ignition times
    ve, tau = vehicle.exhaust_velocity_m_s[:, None, :], vehicle.tau_s[:, None, :]
    t0 = start[:, None, :]
    b = np.clip(s[:, :, None] - t0, 0.0, burn_s[:, None, :])  # (N, M, S)
    f0, f1, f2 = _log_moments(b / tau)
    m0 = ve * f0
    m1 = ve * tau * f1
    m2 = ve * tau * tau * f2
    moments = (m0, m1 + t0 * m0, m2 + 2.0 * t0 * m1 + t0 * t0 * m0)
    return tuple(m.sum(axis=2) for m in moments)


@dataclass(frozen=True)
class GuidanceMargin:
    """Propulsion reserve at cutoff (reference 001, sec. 14), arrays over the batch.

    stage_index: the stage burning at cutoff; burn_time_s and propellant_kg: what remains in it
    then (negative: the propellant would run out that much before the cutoff).
    """

    stage_index: np.ndarray
    burn_time_s: np.ndarray
    propellant_kg: np.ndarray

    @property
    def depleted(self) -> np.ndarray:
        return self.burn_time_s < 0.0

    def to_pandas(self):
        """One row per sample, with units in ``df.attrs['units']``."""
        import pandas as pd

        df = pd.DataFrame({"stage_index": self.stage_index, "burn_time_s": self.burn_time_s,
                           "propellant_kg": self.propellant_kg})
        df.attrs["units"] = {"stage_index": "1", "burn_time_s": "s", "propellant_kg": "kg"}
        return df


def guidance_margin(vehicle: PegVehicle, t_go_s: Any) -> GuidanceMargin:
    """Burn time and propellant left in the burning stage after burning for t_go_s (N,) [s].

    The stages burn back to back for their full burn times; the stage burning at t_go is the
    first whose burn ends after it (the last one if t_go exceeds the whole burn).
    """
    t_go = np.broadcast_to(np.asarray(t_go_s, float), (vehicle.n,))
    if not np.all(np.isfinite(t_go)) or np.any(t_go < 0):
        raise ValueError("t_go_s: must be finite and >= 0")
    end = np.cumsum(vehicle.burn_time_s, axis=1)
    n_stages = end.shape[1]
    k = np.minimum(np.sum(end <= t_go[:, None], axis=1), n_stages - 1)
    rows = np.arange(vehicle.n)
    remaining = end[rows, k] - t_go
    return GuidanceMargin(k, remaining, remaining * vehicle.mass_flow_kg_s[rows, k])
