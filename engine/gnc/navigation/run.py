"""Run the navigation over a whole truth record (the step-wise API in a loop)."""

from __future__ import annotations

import numpy as np

from engine.spec.environment import Planet
from engine.spec.sensors import Sensors

from .ekf import N_STATES
from .gnss import antenna_truth
from .navigator import create_navigator
from .records import NavigationResult, TruthRecord, navigation_errors
from .strapdown import NavState


def _ideal(truth: TruthRecord, seed: int | None) -> NavigationResult:
    n = len(truth.t_s)
    z = np.zeros((n, 3))
    return NavigationResult(truth.t_s.copy(), truth.r_I.copy(), truth.v_I.copy(),
                            truth.q_BI.copy(), z, z.copy(), z.copy(), np.zeros((n, N_STATES)),
                            None, "ideal", seed)


def run_navigation(truth: TruthRecord, sensors: Sensors, seed: int | None = 0,
                   planet: Planet | None = None, gravity_model: str = "j2",
                   record_every: int = 1) -> NavigationResult:
    """Navigate along ``truth`` with the sensors and mode of ``sensors``.

    Random draws come from ``np.random.default_rng(seed)``. Samples are recorded at t_s[0]
    and every ``record_every`` periods. GNSS fixes (mode ins_gnss) are taken at the ends of
    the periods where they fall due, from the true antenna state.
    """
    if record_every < 1:
        raise ValueError("record_every: must be >= 1")
    if sensors.navigation.mode == "ideal":
        return _ideal(truth, seed)
    x_cg = truth.x_cg_m
    omega = truth.omega_B
    truth_at = lambda i: NavState(truth.r_I[i], truth.v_I[i], truth.q_BI[i])  # noqa: E731
    nav = create_navigator(sensors, truth_at(0), np.random.default_rng(seed), planet,
                           gravity_model, None if omega is None else omega[0],
                           None if x_cg is None else float(x_cg[0]))
    index = np.arange(0, len(truth.t_s), record_every)
    keep = np.zeros(len(truth.t_s), bool)
    keep[index] = True
    rows, errs = [nav.state()], [nav.error_state(truth_at(0))]
    covs = [None if nav.ekf is None else nav.ekf.P.copy()]
    for k in range(len(truth.dv_B)):
        dt = truth.t_s[k + 1] - truth.t_s[k]
        x_k = None if x_cg is None else float(x_cg[k + 1])
        w_k = None if omega is None else omega[k]
        fix = None
        if nav.gnss_due(truth.t_s[k + 1]):
            lever = nav.imu_lever_B(x_k)
            ant = nav.antenna_lever_B(x_k) + (0.0 if lever is None else lever)
            fix = antenna_truth(truth.r_I[k + 1], truth.v_I[k + 1], truth.q_BI[k + 1], w_k, ant)
        state = nav.update(truth.dtheta_B[k], truth.dv_B[k], dt, fix, omega_B=w_k,
                           omegadot_B=None if truth.omegadot_B is None else truth.omegadot_B[k],
                           x_cg_m=x_k)
        if keep[k + 1]:
            rows.append(state)
            errs.append(nav.error_state(truth_at(k + 1), w_k))
            covs.append(None if nav.ekf is None else nav.ekf.P.copy())
    r = np.array([s.r_I for s in rows])
    v = np.array([s.v_I for s in rows])
    q = np.array([s.q_BI for s in rows])
    dr, dv, dpsi = navigation_errors(r, v, q, truth, index)
    cov = None if nav.ekf is None else np.array(covs)
    return NavigationResult(truth.t_s[index], r, v, q, dr, dv, dpsi, np.array(errs), cov,
                            sensors.navigation.mode, seed)
