"""Direct multiple shooting (Bock & Plitt, IFAC 1984): piecewise-constant controls, each
interval integrated by fixed-step RK4, continuity imposed at the shooting nodes."""

from __future__ import annotations

import casadi as ca
import numpy as np

from ..ocp import OCP, Endpoint, Phase
from .base import NLP, PhaseSolution, Transcription, path_constraints, rate_constraints


def rk4_interval(f: ca.Function, steps: int) -> ca.Function:
    """Phi(t0, x0, u, h, p): x after ``steps`` RK4 steps of length h/steps, u held."""
    t0, h = ca.MX.sym("t0"), ca.MX.sym("h")
    x0 = ca.MX.sym("x0", f.size1_in(1))
    u = ca.MX.sym("u", f.size1_in(2))
    p = ca.MX.sym("p", f.size1_in(3))
    dt = h / steps
    x, t = x0, t0
    for _ in range(steps):
        k1 = f(t, x, u, p)
        k2 = f(t + dt / 2, x + dt / 2 * k1, u, p)
        k3 = f(t + dt / 2, x + dt / 2 * k2, u, p)
        k4 = f(t + dt, x + dt * k3, u, p)
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        t = t + dt
    return ca.Function("rk4_interval", [t0, x0, u, h, p], [x])


class MultipleShooting(Transcription):
    """Multiple shooting with ``steps`` RK4 steps per interval."""

    name = "multiple_shooting"
    # The simulated guess meets the continuity constraints but for RK4's error, and a small
    # monotone barrier starts close to it: fewer iterations than with the adaptive strategy
    # collocation solves best with (benchmarks/optimize.py)
    ipopt_defaults = {"mu_strategy": "monotone", "mu_init": 1e-4}

    def __init__(self, steps: int = 4):
        self.steps = steps

    def phase(self, nlp: NLP, ocp: OCP, ph: Phase, t0, T, p, pv) -> tuple[Endpoint, callable]:
        N = ph.n_intervals
        frac = ph.boundaries
        t_guess = ph.guess.t[0] + frac * (ph.guess.t[-1] - ph.guess.t[0])
        xg, ug = ph.guess.at(t_guess)
        X, xs = nlp.var(f"{ph.name}.x", ph.nx * (N + 1), np.tile(ph.x_lb, N + 1),
                        np.tile(ph.x_ub, N + 1), xg.ravel(), np.tile(ocp.x_scale, N + 1))
        X = ca.reshape(X, ph.nx, N + 1)
        U, us = nlp.var(f"{ph.name}.u", ph.nu * N, np.tile(ph.u_lb, N), np.tile(ph.u_ub, N),
                        ug[:-1].ravel(), np.tile(ph.u_scale, N))
        U = ca.reshape(U, ph.nu, N)
        t = t0 + T * ca.DM(frac).T
        h = T * ca.DM(np.diff(frac)).T
        phi = rk4_interval(ph.dynamics, self.steps).map(N)
        X_next = phi(t[:-1], X[:, :-1], U, h, ca.repmat(pv, 1, N))
        nlp.con(f"{ph.name}.continuity", X[:, 1:] - X_next, 0, 0, np.tile(ocp.x_scale, N))
        U_nodes = ca.horzcat(U, U[:, -1])
        path_constraints(nlp, ph, t, X, U_nodes, ca.repmat(pv, 1, N + 1))
        rate_constraints(nlp, ph, t[:-1], U)
        end = Endpoint(t0=t0, tf=t0 + T, x0=X[:, 0], xf=X[:, -1], uf=U[:, -1], p=p)

        def read(wopt: np.ndarray, t_num: tuple[float, float]) -> PhaseSolution:
            xv = (wopt[xs] * np.tile(ocp.x_scale, N + 1)).reshape(N + 1, ph.nx)
            uv = (wopt[us] * np.tile(ph.u_scale, N)).reshape(N, ph.nu)
            tv = t_num[0] + frac * (t_num[1] - t_num[0])
            return PhaseSolution(ph.name, tv, xv, tv[:-1], uv)

        return end, read
