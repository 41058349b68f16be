"""Powered Explicit Guidance (UPFG-style iterative linear-tangent steering), batched.

Written from the equations of Brand, Brown and Higgins, "Space Shuttle GN&C Equation Document
No. 24: Unified Powered Flight Guidance" (NASA JSC, 1973) and Jaggers, "An explicit solution
to the exoatmospheric powered flight guidance and trajectory optimization problem for rocket
propelled vehicles" (AIAA 77-1051, 1977). Each guidance update runs passes of:

1. time to go T from |v_go| by the rocket equation over the remaining stages;
2. thrust integrals L, J, H, S, Q over [0, T] (``peg_vehicle``);
3. lambda = unit(v_go); r_go = r_d - (r + v T + r_grav) + r_bias, with its free components
   (downrange; also radial in current_radius mode) set so that lambda . r_go = S; then
   lambda_dot = (r_go - S lambda) / (Q - S J / L), the linear-tangent turning rate;
4. thrust integrals of the normalised steering (exact quadrature, ``peg_predict``; UPFG
   expands them to second order), r_bias = r_go - r_thrust;
5. gravity integrals along the predicted powered path (``peg_predict``), the predicted cutoff
   state r_p = r + v T + r_grav + r_thrust, v_p = v + v_grav + v_thrust;
6. the desired cutoff state (``peg_target.desired_state``), v_miss = v_d - v_p and
   v_go <- v_go + v_miss.

A sample has converged when |v_miss| <= tolerance; each sample stops iterating on its own, so
a batched update gives each sample what a one-sample update would. Between updates v_go loses
the thrust velocity gained, (v - v_prev) minus the trapezoidal gravity impulse. Steering is
frozen when T drops below ``freeze_time_s``, where the turning rate loses its meaning.

Arrays: r_I, v_I (N, 3) [m, m/s] inertial (Earth-centred, axes fixed at lift-off), t_s (N,)
mission time [s]. The steering command between updates is unit(lambda + lambda_dot (t - t_ref)).
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from engine.gnc.peg_pass import Memory, iterate, norm3
from engine.gnc.peg_predict import gravity_point_j2
from engine.gnc.peg_target import PegTarget, desired_state, target_from_orbit
from engine.gnc.peg_vehicle import (
    GuidanceMargin,
    PegStage,
    PegVehicle,
    guidance_margin,
    stage_burn_times,
)
from engine.spec.environment import WGS84_J2, WGS84_MU, WGS84_RE

__all__ = ["GuidanceMargin", "PegConfig", "PegSolution", "PegStage", "PegTarget", "PegVehicle",
           "guidance_margin", "peg_update", "steering_direction", "target_from_orbit"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class PegConfig:
    """Planet and numerical settings of the guidance.

    gravity: optional callable (M, 3) -> (M, 3) [m/s^2] replacing the central + J2 predictor
    (e.g. uniform gravity for flat-Earth studies). nodes, segments: the predictor's composite
    Gauss quadrature, ``segments`` pieces of ``nodes`` nodes per stage (6 x 2 is accurate to
    about 0.1 km and 1 m/s at ignition of a strongly turning 370 s burn, better when the
    turning is moderate; 6 x 1 is the fast choice). tolerance_m_s, tolerance_rel: converged when
    |v_miss| <= tolerance_m_s + tolerance_rel |v_go|. freeze_time_s: steering held below
    this time to go. cutoff_v_go_m_s: cutoff also flagged when |v_go| falls below it.
    anderson_depth (0 to disable), anderson_start_m_s: acceleration of the passes once the
    velocity miss is below that (``peg_anderson``).
    """

    mu_m3_s2: float = WGS84_MU
    equatorial_radius_m: float = WGS84_RE
    j2: float = WGS84_J2
    gravity: Callable[[np.ndarray], np.ndarray] | None = None
    nodes: int = 6
    segments: int = 2
    max_iterations: int = 5
    cold_start_iterations: int = 60
    tolerance_m_s: float = 0.02
    tolerance_rel: float = 1e-4
    freeze_time_s: float = 4.0
    cutoff_v_go_m_s: float = 0.0
    anderson_depth: int = 2
    anderson_start_m_s: float = 50.0

    def __post_init__(self) -> None:
        for name in ("mu_m3_s2", "equatorial_radius_m", "tolerance_m_s"):
            if not (getattr(self, name) > 0):
                raise ValueError(f"config.{name}: must be > 0")
        if not (3 <= self.nodes <= 16):
            raise ValueError("config.nodes: must be in [3, 16]")
        if not (1 <= self.segments <= 16):
            raise ValueError("config.segments: must be in [1, 16]")
        for name in ("max_iterations", "cold_start_iterations"):
            if not (getattr(self, name) >= 1):
                raise ValueError(f"config.{name}: must be >= 1")
        if not (self.tolerance_rel >= 0):
            raise ValueError("config.tolerance_rel: must be >= 0")
        if not (0 <= self.anderson_depth <= 5):
            raise ValueError("config.anderson_depth: must be in [0, 5]")
        for name in ("freeze_time_s", "cutoff_v_go_m_s", "anderson_start_m_s"):
            if not (getattr(self, name) >= 0):
                raise ValueError(f"config.{name}: must be >= 0")

    def accel(self, r: np.ndarray) -> np.ndarray:
        """Predictor gravity [m/s^2] at r (3, ...) [m], components first."""
        if self.gravity is not None:
            flat = np.asarray(self.gravity(r.reshape(3, -1).T), float)
            return flat.T.reshape(r.shape)
        return gravity_point_j2(r, self.mu_m3_s2, self.equatorial_radius_m, self.j2)

    def accel_rows(self, r: np.ndarray) -> np.ndarray:
        """Predictor gravity (N, 3) at r (N, 3)."""
        return self.accel(r.T).T


@dataclass(frozen=True)
class PegSolution:
    """Output of one guidance update, arrays over the batch N (frame I, SI units).

    thrust_dir_I: commanded direction now; lambda_I, lambda_dot_I [1/s], t_ref_s: the steering
    law unit(lambda + lambda_dot (t - t_ref)); t_go_s: time to go; v_go_I: velocity to be
    gained; converged, iterations: per sample; cutoff: cut thrust at t_cutoff_s (within the
    next guidance step); r_cutoff_I, v_cutoff_I: predicted cutoff state.
    """

    t_s: np.ndarray
    thrust_dir_I: np.ndarray
    lambda_I: np.ndarray
    lambda_dot_I: np.ndarray
    t_ref_s: np.ndarray
    t_go_s: np.ndarray
    v_go_I: np.ndarray
    converged: np.ndarray
    iterations: np.ndarray
    cutoff: np.ndarray
    t_cutoff_s: np.ndarray
    r_cutoff_I: np.ndarray
    v_cutoff_I: np.ndarray
    r_I: np.ndarray = field(repr=False)
    v_I: np.ndarray = field(repr=False)
    memory: Memory = field(repr=False)

    def direction(self, t_s: Any) -> np.ndarray:
        """Steering command (N, 3) at time t_s (scalar or (N,)): unit(lambda + lambda_dot dt)."""
        return steering_direction(self.lambda_I, self.lambda_dot_I, self.t_ref_s, t_s)

    def direction_rate(self, t_s: Any) -> np.ndarray:
        """Time derivative of ``direction`` (N, 3) [1/s]: (I - u u^T) lambda_dot / |w|,
        w = lambda + lambda_dot (t - t_ref), u = w / |w| (feed-forward for attitude control)."""
        dt = np.asarray(t_s, float) - self.t_ref_s
        w = self.lambda_I + self.lambda_dot_I * dt[:, None]
        size = norm3(w)
        u = w / size[:, None]
        along = np.einsum("ij,ij->i", u, self.lambda_dot_I)
        return (self.lambda_dot_I - along[:, None] * u) / size[:, None]

    def margin(self, vehicle: PegVehicle) -> GuidanceMargin:
        """Guidance margin at the predicted cutoff for the vehicle of this update."""
        return guidance_margin(vehicle, self.t_go_s)

    def to_pandas(self):
        """One row per sample, with units in ``df.attrs['units']``."""
        import pandas as pd

        cols = {"t_s": self.t_s, "t_go_s": self.t_go_s, "t_cutoff_s": self.t_cutoff_s,
                "v_go_m_s": np.linalg.norm(self.v_go_I, axis=1), "converged": self.converged,
                "iterations": self.iterations, "cutoff": self.cutoff}
        for j, c in enumerate("xyz"):
            cols[f"thrust_dir_{c}"] = self.thrust_dir_I[:, j]
        df = pd.DataFrame(cols)
        df.attrs["units"] = {"t_s": "s", "t_go_s": "s", "t_cutoff_s": "s", "v_go_m_s": "m/s"}
        return df


def steering_direction(lam: np.ndarray, lam_dot: np.ndarray, t_ref: np.ndarray,
                       t_s: Any) -> np.ndarray:
    """unit(lam + lam_dot (t - t_ref)) for (N, 3) lam, lam_dot and (N,) t_ref [s]."""
    dt = np.asarray(t_s, float) - t_ref
    u = lam + lam_dot * dt[:, None]
    return u / norm3(u)[:, None]


def _check_state(r_I: Any, v_I: Any, t_s: Any, vehicle: PegVehicle, target: PegTarget,
                 cfg: PegConfig) -> tuple[np.ndarray, np.ndarray, np.ndarray, dict]:
    r = np.asarray(r_I, float)
    v = np.asarray(v_I, float)
    if r.ndim != 2 or r.shape[1] != 3:
        raise ValueError(f"r_I: must have shape (N, 3), got {r.shape}")
    n = r.shape[0]
    if v.shape != r.shape:
        raise ValueError(f"v_I: must have shape {r.shape} like r_I, got {v.shape}")
    for name, arr in (("r_I", r), ("v_I", v)):
        if not np.isfinite(arr).all():
            raise ValueError(f"{name}: must be finite")
    t = np.broadcast_to(np.asarray(t_s, float), (n,))
    if not np.isfinite(t).all():
        raise ValueError("t_s: must be finite")
    if vehicle.n != n:
        raise ValueError(f"vehicle: batch size {vehicle.n} differs from r_I ({n})")
    if (norm3(r) <= cfg.equatorial_radius_m).any():
        raise ValueError("r_I: must be above the planet (|r| > equatorial radius)")
    tgt = target.arrays(n)
    if target.cutoff == "fixed" and np.any(tgt["radius_m"] <= cfg.equatorial_radius_m):
        raise ValueError(f"target.radius_m: must be > planet radius ({cfg.equatorial_radius_m} m)")
    if target.cutoff == "current_radius" and np.any(
            tgt["sma_m"] * (1 - tgt["eccentricity"]) <= cfg.equatorial_radius_m):
        raise ValueError("target.sma_m: perigee must be above the planet radius")
    return r, v, t, tgt


def _coast(r: np.ndarray, v: np.ndarray, t: np.ndarray, cfg: PegConfig,
           steps: int = 16) -> tuple[np.ndarray, np.ndarray]:
    """The state (N, 3) after coasting t (N,) [s] from r, v under the predictor's gravity
    (classical RK4, ``steps`` steps)."""
    h = (t / steps)[:, None]
    for _ in range(steps):
        k1r, k1v = v, cfg.accel_rows(r)
        k2r, k2v = v + 0.5 * h * k1v, cfg.accel_rows(r + 0.5 * h * k1r)
        k3r, k3v = v + 0.5 * h * k2v, cfg.accel_rows(r + 0.5 * h * k2r)
        k4r, k4v = v + h * k3v, cfg.accel_rows(r + h * k3r)
        r = r + h / 6 * (k1r + 2 * k2r + 2 * k3r + k4r)
        v = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
    return r, v


def _cold_start(r, v, vehicle, tgt, cfg) -> Memory:
    """First guess: the velocity to gain over the state the vehicle would coast to by cutoff,
    the cutoff placed (projected into the target plane) where that coast ends. A first guess
    with the cutoff above the current position and gravity frozen at its current value
    (v_go = v_d - v - g t_go) diverged on a low-thrust burn in orbit: a 70 m/s, 120 s
    circularization has g t_go = 1000 m/s, which the orbit's own turning cancels, so t_go
    grew without bound. The coast holds the turning; in the ascent case it reduces to the
    frozen-gravity guess (v_coast ~ v + g t_go)."""
    g0 = cfg.accel_rows(r)
    r_d, v_d, _, i_z = desired_state(tgt, r, v, cfg.mu_m3_s2)
    v_go = v_d - v
    for _ in range(4):
        t_go = stage_burn_times(vehicle, np.linalg.norm(v_go, axis=1)).sum(axis=1)
        r_c, v_c = _coast(r, v, t_go, cfg)
        r_d, v_d, _, i_z = desired_state(tgt, r_c, v_c, cfg.mu_m3_s2)
        v_go = v_d - v_c
    shape = (3, cfg.nodes, vehicle.thrust_N.shape[1] * cfg.segments, r.shape[0])
    g_nodes = np.broadcast_to(g0.T[:, None, None, :], shape).copy()
    return Memory(v_go, np.zeros_like(r), g_nodes, r_d, i_z)


def _carry(prev: PegSolution, r, v, t, vehicle, cfg) -> Memory:
    """Warm start: remove the thrust velocity gained since the previous update from v_go.

    The node gravities restart from the current gravity if the number of stages changed.
    """
    g_now = cfg.accel_rows(r)
    dt = (t - prev.t_s)[:, None]
    dv_thrust = (v - prev.v_I) - 0.5 * (g_now + cfg.accel_rows(prev.r_I)) * dt
    m = prev.memory
    mem = Memory(m.v_go - dv_thrust, m.r_bias, m.g_nodes, m.r_d, m.i_z)
    shape = (3, cfg.nodes, vehicle.thrust_N.shape[1] * cfg.segments, r.shape[0])
    if mem.g_nodes.shape != shape:
        mem = replace(mem, g_nodes=np.broadcast_to(g_now.T[:, None, None, :], shape).copy())
    return mem


def peg_update(r_I: Any, v_I: Any, t_s: Any, vehicle: PegVehicle, target: PegTarget,
               config: PegConfig | None = None, dt_s: float = 1.0,
               previous: PegSolution | None = None) -> PegSolution:
    """One guidance update for a batch: steering law, time to go, cutoff.

    r_I, v_I (N, 3) [m, m/s] in I, t_s mission time (scalar or (N,)) [s]; vehicle: remaining
    burns now; target; dt_s: time to the next update (cutoff is flagged when the time to go is
    shorter); previous: the last solution (None for a cold start, which iterates up to
    ``cold_start_iterations`` passes).
    """
    cfg = config or PegConfig()
    if not (dt_s > 0):
        raise ValueError("dt_s: must be > 0")
    r, v, t, tgt = _check_state(r_I, v_I, t_s, vehicle, target, cfg)
    radius_free = target.cutoff == "current_radius"
    if previous is None:
        mem, max_iter = _cold_start(r, v, vehicle, tgt, cfg), cfg.cold_start_iterations
    else:
        if previous.t_s.shape[0] != r.shape[0]:
            raise ValueError("previous: batch size differs from r_I")
        mem, max_iter = _carry(previous, r, v, t, vehicle, cfg), cfg.max_iterations
    mem, out, converged, iterations = iterate(mem, r, v, t, vehicle, tgt, cfg, radius_free,
                                               previous, max_iter)
    lam, lam_dot, t_ref = out["lam"], out["lam_dot"], out["t_ref"]
    if previous is not None and out["frozen"].any():
        hold = out["frozen"]
        lam = np.where(hold[:, None], previous.lambda_I, lam)
        lam_dot = np.where(hold[:, None], previous.lambda_dot_I, lam_dot)
        t_ref = np.where(hold, previous.t_ref_s, t_ref)
    if not converged.all():
        log.debug("PEG: %d of %d samples not converged", int((~converged).sum()), len(t))
    t_go = out["t_go"]
    v_go_norm = norm3(mem.v_go)
    cutoff = (t_go <= dt_s) | (v_go_norm <= cfg.cutoff_v_go_m_s)
    return PegSolution(
        t_s=t.copy(), thrust_dir_I=steering_direction(lam, lam_dot, t_ref, t), lambda_I=lam,
        lambda_dot_I=lam_dot, t_ref_s=t_ref, t_go_s=t_go, v_go_I=mem.v_go, converged=converged,
        iterations=iterations, cutoff=cutoff, t_cutoff_s=t + t_go, r_cutoff_I=out["r_p"],
        v_cutoff_I=out["v_p"], r_I=r, v_I=v, memory=mem)
