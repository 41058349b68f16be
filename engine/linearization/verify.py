"""Verification of the linear models against the nonlinear 6-DoF (reference 000 §4.2).

**Frozen point.** From the trajectory state x_RT(t_i), a perturbation xi0 (lifted into the
6-DoF state by the coordinate map L of ``jacobian``) and an input history du(t) over
[t_i, t_i + dt_max]: the 6-DoF rhs is integrated with the simulator's RK4 step (open loop,
the reference command held plus du), once perturbed and once not; their difference, mapped
to the analytic coordinates (the D frame frozen at t_i; the attitude rows from the exact
relative attitude of the two runs), is the nonlinear response. The linear response is the
exact discretization of (A, B) at the same step. ``error(dt)`` = max over the rigid states
of max_{t <= dt} |xi_lin - xi_nl| / max_{t <= dt} |xi_nl|, over the axes that xi0 or du
excite; it grows with dt as the frozen model drifts from the time-varying, nonlinear one.

**LTV.** A grid of models over a window is interpolated linearly in time and flown in closed
loop with the discrete autopilot (``loop.controller``, held between samples); the 6-DoF
flies the same window in closed loop with its own autopilot (``Simulator6``'s controller
and step functions) from the perturbed and the unperturbed recorded state. The window must
lie in a phase whose attitude law depends on time only (vertical, kick, hold, or a table
scheduled on time): with a gravity turn the 6-DoF reference attitude follows the perturbed
velocity, which the analytic loop (attitude feedback on a fixed reference) does not model.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from engine.gnc.navigation.rotations import quat_to_dcm
from engine.simulation.fastcall import FastCall

from .jacobian import CoordinateMap
from .linear_model import LinearModel
from .trajectory import Trajectory6, reference_command

RIGID = {"pitch": ("z", "z_dot", "theta", "theta_dot"), "yaw": ("y", "y_dot", "psi", "psi_dot")}


def deviation(model: LinearModel, cmap: CoordinateMap, qslice: slice, x_p: np.ndarray,
              x_r: np.ndarray) -> np.ndarray:
    """Analytic coordinates of the perturbed state x_p relative to x_r (module docstring)."""
    xi = cmap.T @ (x_p - x_r)
    qp, qr = x_p[qslice], x_r[qslice]
    m = quat_to_dcm(qp / np.linalg.norm(qp)) @ quat_to_dcm(qr / np.linalg.norm(qr)).T
    phi = -0.5 * np.array([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]])
    for name, axis in (("theta", 1), ("psi", 2)):
        if name in model.state_names:
            xi[model.index("state", name)] = phi[axis]
    return xi


@dataclass(frozen=True, eq=False)
class FrozenPointResult:
    """One frozen-point check: errors vs dt and the two responses."""

    time_s: float
    dt_s: np.ndarray  #: the horizons (s)
    error: np.ndarray  #: relative error at each horizon (max over the rigid states)
    state_error: dict[str, np.ndarray]  #: per rigid state, relative error at each horizon
    t_s: np.ndarray  #: sample times from t_i (s)
    linear: np.ndarray  #: (n_t, n_states) linear response
    nonlinear: np.ndarray  #: (n_t, n_states) nonlinear response
    label: str = ""  #: which linear model (e.g. 'analytic', 'jacobian')
    note: str = ""  #: why the horizons stop early (phase end, actuator saturated), if they do

    def table(self) -> list[dict]:
        return [{"dt_s": float(d), "error": float(e),
                 **{k: float(v[j]) for k, v in self.state_error.items()}}
                for j, (d, e) in enumerate(zip(self.dt_s, self.error, strict=True))]


def _step_fn(traj: Trajectory6, i: int):
    prep = traj.simulator.prepare()
    return prep.phases[i].step, prep.phases[i].ctrl, prep.sizes.lay


def frozen_point(traj: Trajectory6, k: int, model: LinearModel, cmap: CoordinateMap,
                 xi0: np.ndarray, du: Callable[[float], np.ndarray] | None = None,
                 dts: Sequence[float] = (0.1, 0.25, 0.5, 1.0, 2.0),
                 t_limit: float | None = None) -> FrozenPointResult:
    """The frozen-point check at sample k (``du(t)``: analytic inputs at time t from t_i)."""
    return frozen_points(traj, k, [model], cmap, xi0, du, dts, t_limit)[0]


def frozen_points(traj: Trajectory6, k: int, models: Sequence[LinearModel],
                  cmap: CoordinateMap, xi0: np.ndarray,
                  du: Callable[[float], np.ndarray] | None = None,
                  dts: Sequence[float] = (0.1, 0.25, 0.5, 1.0, 2.0),
                  t_limit: float | None = None) -> list[FrozenPointResult]:
    """The frozen-point check of several models with the same signals at sample k; the two
    nonlinear runs are flown once. ``t_limit`` (the end of the point's phase): the runs stop
    there, and horizons past it get no error (nan): beyond the phase's end the frozen model
    of this phase does not describe the vehicle (a burnout, a separation)."""
    m0 = models[0]
    i = int(traj.phase[k])
    step, _, lay = _step_fn(traj, i)
    h = 1.0 / traj.scenario.gnc.sixdof.dynamics_rate_hz
    t0, p = float(traj.time_s[k]), traj.p_at(k)
    span = max(dts) if t_limit is None else min(max(dts), t_limit - t0)
    n = max(int(np.floor(span / h + 1e-9)), 0)
    u_ref = reference_command(traj, k)
    limit, rate = tvc_limits(traj, i)
    note = "" if span >= max(dts) - 1e-9 else f"phase ends {span:.2f} s after the point"
    du = du if du is not None else (lambda t: np.zeros(len(m0.inputs)))
    us = [np.asarray(du(j * h), float) for j in range(n)]
    fast = FastCall(step)
    fast.args[3][:], fast.args[4][0] = p, h
    xr, xp = [traj.x[k].copy()], [traj.x[k] + cmap.L @ xi0]
    for j in range(n):
        fast.args[0][0] = t0 + j * h
        for run, u in ((xr, u_ref), (xp, u_ref + cmap.S_u @ us[j])):
            fast.args[1][:], fast.args[2][:] = run[-1], u
            fast()
            run.append(fast.res[0].copy())
    xr_a = np.array(xr)
    sat = saturated_at(xr_a, u_ref, lay, limit, rate)
    if sat is not None:
        n = sat
        xr_a, xp = xr_a[:n + 1], xp[:n + 1]
        note = (f"TVC at its stop or rate limit on the reference {n * h:.2f} s after the "
                "point (the linear model assumes an unsaturated actuator)")
    non_a = deviations(m0, cmap, lay.q, np.array(xp), xr_a)
    ts = h * np.arange(n + 1)
    excited = {s.axis for s, v in zip(m0.states, xi0, strict=True) if v != 0.0}
    excited |= {s.axis for s, v in zip(m0.inputs, du(0.0), strict=True) if v != 0.0}
    names = [s for a in RIGID if a in excited for s in RIGID[a] if s in m0.state_names]
    out = []
    for model in models:
        ad, bd = _discretize(model.A, model.B, h)
        xi_l = np.asarray(xi0, float).copy()
        lin = [xi_l.copy()]
        for j in range(n):
            xi_l = ad @ xi_l + bd @ us[j]
            lin.append(xi_l.copy())
        lin_a = np.array(lin)
        per = {s: np.array([_rel(lin_a, non_a, ts, d, model.index("state", s))
                            if d <= ts[-1] + 1e-9 else np.nan for d in dts]) for s in names}
        err = np.max(np.array(list(per.values())), axis=0)
        out.append(FrozenPointResult(t0, np.asarray(dts, float), err, per, ts, lin_a, non_a,
                                     note=note))
    return out


SATURATION_TOL_RAD = 2e-3  #: twice the 1 mrad command step of the check


def tvc_limits(traj: Trajectory6, i: int) -> tuple[float, float]:
    """(deflection stop, rate limit) in rad, rad/s of phase i's gimbal (inf: none)."""
    from engine.dynamics.tvc import phase_tvc
    from engine.vehicle.model import VehicleModel

    model = VehicleModel(traj.scenario)
    tvc = phase_tvc(model, model.phase(i))
    if tvc is None:  # the actuator is held: no TVC limit applies
        return np.inf, np.inf
    return tvc.max_deflection_rad, float(np.radians(traj.scenario.gnc.actuator.rate_limit_deg_s))


def saturated_at(xr: np.ndarray, u_ref: np.ndarray, lay, limit: float, rate: float) -> int | None:
    """The first sample of the reference run where the pitch or yaw actuator is at (within
    ``SATURATION_TOL_RAD`` of) its stop, at its rate limit, or commanded beyond its stop."""
    if np.any(np.abs(u_ref[:2]) >= limit - SATURATION_TOL_RAD):
        return 0
    d = np.abs(xr[:, lay.delta][:, :2])
    r = np.abs(xr[:, lay.delta_dot][:, :2])
    hit = np.nonzero(np.any((d >= limit - SATURATION_TOL_RAD) | (r >= 0.99 * rate), axis=1))[0]
    return int(hit[0]) if hit.size else None


def deviations(model: LinearModel, cmap: CoordinateMap, qslice: slice, x_p: np.ndarray,
               x_r: np.ndarray) -> np.ndarray:
    """``deviation`` at many samples at once: rows of x_p, x_r."""
    xi = (x_p - x_r) @ cmap.T.T
    qp, qr = x_p[:, qslice], x_r[:, qslice]
    cp = quat_to_dcm(qp / np.linalg.norm(qp, axis=1, keepdims=True))
    cr = quat_to_dcm(qr / np.linalg.norm(qr, axis=1, keepdims=True))
    m = cp @ np.swapaxes(cr, 1, 2)
    phi = -0.5 * np.stack([m[:, 2, 1] - m[:, 1, 2], m[:, 0, 2] - m[:, 2, 0],
                           m[:, 1, 0] - m[:, 0, 1]], axis=1)
    for name, axis in (("theta", 1), ("psi", 2)):
        if name in model.state_names:
            xi[:, model.index("state", name)] = phi[:, axis]
    return xi


def _rel(lin, non, ts, horizon, col) -> float:
    sel = ts <= horizon + 1e-12
    scale = np.max(np.abs(non[sel, col]))
    return float(np.max(np.abs(lin[sel, col] - non[sel, col])) / max(scale, 1e-300))


def _discretize(A: np.ndarray, B: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    n, m = B.shape
    big = np.zeros((n + m, n + m))
    big[:n, :n], big[:n, n:] = A * h, B * h
    e = expm(big)
    return e[:n, :n], e[:n, n:]


@dataclass(frozen=True, eq=False)
class LtvResult:
    """LTV closed loop against the 6-DoF closed loop over one window."""

    t_s: np.ndarray  #: mission times (s)
    states: tuple[str, ...]  #: the compared states
    linear: np.ndarray  #: (n_t, n_compared)
    nonlinear: np.ndarray  #: (n_t, n_compared)
    metrics: dict[str, dict[str, float]]  #: state -> max_abs, rms, relative (max err / peak)


def _law_is_timed(scn, i: int) -> bool:
    law = scn.mission.phases[i].attitude
    return law.law in ("vertical", "kick", "hold") or (
        law.law == "table" and getattr(law, "schedule", "") == "time")


def ltv_window(traj: Trajectory6, duration_s: float = 5.0, after_start_s: float = 0.5):
    """(phase, t_start, t_end) of the longest powered phase with a time-only attitude law
    (window ``duration_s`` from ``after_start_s`` into it); None if there is none."""
    from .from_trajectory import gimballed_at

    best = None
    for i in sorted(set(int(v) for v in traj.phase)):
        if not _law_is_timed(traj.scenario, i):
            continue
        t_a, t_b = traj.phase_span(i)
        if not gimballed_at(traj, traj.index_at(t_b)) or t_b - t_a <= after_start_s + 0.5:
            continue
        if best is None or t_b - t_a > best[2] - best[1]:
            best = (i, t_a, t_b)
    if best is None:
        return None
    i, t_a, t_b = best
    start = max(t_a + after_start_s, 1.0)
    return i, start, min(start + duration_s, t_b - 1e-6)


def ltv_closed_loop(traj: Trajectory6, k0: int, t_end: float, models: Sequence[LinearModel],
                    cmaps: Sequence[CoordinateMap], autopilot, xi0: np.ndarray) -> LtvResult:
    """Fly the LTV grid ``models`` (times inside [t_k0, t_end]) and the 6-DoF in closed loop
    from the perturbation xi0 at sample k0; compare the rigid states."""
    from engine.simulation.sixdof.functions import phase_fraction, substeps

    from .loop import controller, measured_plant

    i = int(traj.phase[k0])
    step, ctrl, lay = _step_fn(traj, i)
    scn = traj.scenario
    dt = 1.0 / scn.gnc.autopilot.rate_hz
    n_sub = max(1, round(scn.gnc.sixdof.dynamics_rate_hz / scn.gnc.autopilot.rate_hz))
    times = np.array([m.time_s for m in models])
    m0 = models[0]
    axes = tuple(a for a in ("pitch", "yaw") if any(s.axis == a and s.group == "control"
                                                   for s in m0.inputs))
    # the latency: whole periods in the controller, the fraction eps a switch of the held
    # command inside the period, as the 6-DoF flies it (``functions.substeps``)
    ks = [controller(autopilot.axis(a), dt, autopilot.delay_split[0]) for a in axes]
    zk = [np.zeros(c[0].shape[0]) for c in ks]
    t, p, g = float(traj.time_s[k0]), traj.p_at(k0), traj.g[k0]
    x_r, z_r = traj.x[k0].copy(), traj.z[k0].copy()
    x_p, z_p = x_r + cmaps[0].L @ xi0, z_r.copy()
    xi = np.asarray(xi0, float).copy()
    cmp_names = [s for a in axes for s in RIGID[a] if s in m0.state_names]
    cols = [m0.index("state", s) for s in cmp_names]
    rec_t, rec_l, xs_p, xs_r = [t], [xi[cols]], [x_p], [x_r]
    u_idx = measured_plant(m0, axes)[1]
    mats = [(m.A, m.B) for m in models]
    cys = [measured_plant(m, axes)[0][2] for m in models]
    fctrl, fstep = FastCall(ctrl), FastCall(step)
    eps, early = phase_fraction(scn, i), traj.simulator.prepare().sizes.ctl.early
    u_lin_prev = np.zeros(len(m0.inputs))  # the linear command acting before eps
    while t < t_end - 1e-9:
        meas = _interp(cys, times, t) @ xi
        u_lin = np.zeros(len(m0.inputs))
        for a, (ka, kb, kc, kd) in enumerate(ks):
            y = meas[2 * a:2 * a + 2]
            u_lin[u_idx[a]] = (kc @ zk[a] + kd @ y).item()
            zk[a] = ka @ zk[a] + kb @ y
        zr_next, ur = _fast(fctrl, t, x_r, z_r, g, p)[:2]
        zp_next, up = _fast(fctrl, t, x_p, z_p, g, p)[:2]
        cmds = ((z_r[early], z_p[early], u_lin_prev) if eps else (ur, up, u_lin),
                (ur, up, u_lin))
        for start, hs, _, before in substeps(dt, n_sub, eps):
            ts = t + start
            cr, cp, cl = cmds[0] if before else cmds[1]
            x_r = _fast(fstep, ts, x_r, cr, p, hs)[0]
            x_p = _fast(fstep, ts, x_p, cp, p, hs)[0]
            xi = _rk4_ltv(mats, times, ts, xi, cl, hs)
        z_r, z_p, t, u_lin_prev = zr_next, zp_next, t + dt, u_lin
        rec_t.append(t)
        rec_l.append(xi[cols])
        xs_p.append(x_p)
        xs_r.append(x_r)
    rec_n = deviations(m0, cmaps[0], lay.q, np.array(xs_p), np.array(xs_r))[:, cols]
    lin, non = np.array(rec_l), np.array(rec_n)
    metrics = {}
    for j, name in enumerate(cmp_names):
        e = lin[:, j] - non[:, j]
        peak = float(np.max(np.abs(non[:, j])))
        metrics[name] = {"max_abs": float(np.max(np.abs(e))),
                         "rms": float(np.sqrt(np.mean(e**2))),
                         "relative": float(np.max(np.abs(e)) / peak) if peak > 1e-12
                         else float("nan")}
    return LtvResult(np.array(rec_t), tuple(cmp_names), lin, non, metrics)


def _fast(fc: FastCall, *args) -> list[np.ndarray]:
    """Evaluate a FastCall on the given inputs; copies of its outputs."""
    for buf, v in zip(fc.args, args, strict=True):
        buf[:] = v
    fc()
    return [r.copy() for r in fc.res]


def _interp(values, times, t):
    """Linear interpolation in time of a list of arrays (or (A, B) tuples), held outside."""
    if len(times) == 1:
        return values[0]
    j = int(np.clip(np.searchsorted(times, t) - 1, 0, len(times) - 2))
    w = float(np.clip((t - times[j]) / (times[j + 1] - times[j]), 0.0, 1.0))
    a, b = values[j], values[j + 1]
    if isinstance(a, tuple):
        return tuple((1 - w) * x + w * y for x, y in zip(a, b, strict=True))
    return (1 - w) * a + w * b


def _rk4_ltv(mats, times, t, xi, u, h):
    def f(tt, x):
        a, b = _interp(mats, times, tt)
        return a @ x + b @ u

    k1 = f(t, xi)
    k2 = f(t + h / 2, xi + h / 2 * k1)
    k3 = f(t + h / 2, xi + h / 2 * k2)
    k4 = f(t + h, xi + h * k3)
    return xi + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
