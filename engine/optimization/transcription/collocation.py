"""Legendre-Gauss-Radau collocation (Garg et al., Automatica 46, 2010; Biegler, Nonlinear
Programming, SIAM 2010, ch. 10): per interval, a degree-d polynomial through the interval start
and d Radau points, the last of which is the next interval's start."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from ..ocp import OCP, Endpoint, Phase
from .base import NLP, PhaseSolution, Transcription, rate_constraints
from .lifting import interval_copies, spread


def radau_matrices(d: int) -> tuple[np.ndarray, np.ndarray]:
    """Points tau (0 and d Radau points on (0, 1]) and C[r, j] = dL_r/dtau at tau_j."""
    tau = np.append(0.0, ca.collocation_points(d, "radau"))
    C = np.zeros((d + 1, d + 1))
    for r in range(d + 1):
        coeff = np.poly1d([1.0])
        for s in range(d + 1):
            if s != r:
                coeff *= np.poly1d([1.0, -tau[s]]) / (tau[r] - tau[s])
        der = np.polyder(coeff)
        for j in range(d + 1):
            C[r, j] = der(tau[j])
    return tau, C


class RadauCollocation(Transcription):
    """Radau collocation with ``degree`` points per interval; controls at the Radau points."""

    name = "collocation"

    def __init__(self, degree: int = 3):
        self.degree = degree
        self.tau, self.C = radau_matrices(degree)

    def duration_scale(self, guess_s: float, t_scale: float) -> float:
        """Between the phase's own length and the time unit (their geometric mean). With the
        time unit alone, a long coast outweighs a short burn in the scaled durations, and
        IPOPT's first steps can cut both far enough to end in a failed restoration; with the
        phase's own length alone the solve takes more iterations."""
        return math.sqrt(max(guess_s, 1.0) * t_scale)

    def _differentiation(self, N: int) -> np.ndarray:
        """D with X @ D = the derivative-times-h of every interval's polynomial at its Radau
        points: block k maps nodes k*d..(k+1)*d onto collocation points k*d..(k+1)*d-1."""
        d = self.degree
        D = np.zeros((N * d + 1, N * d))
        for k in range(N):
            D[k * d:(k + 1) * d + 1, k * d:(k + 1) * d] = self.C[:, 1:]
        return D

    def phase(self, nlp: NLP, ocp: OCP, ph: Phase, t0, T, p, pv) -> tuple[Endpoint, callable]:
        d, N = self.degree, ph.n_intervals
        b = ph.boundaries
        width = np.diff(b)
        frac = np.concatenate([[0.0]] + [b[k] + self.tau[1:] * width[k] for k in range(N)])
        t_guess = ph.guess.t[0] + frac * (ph.guess.t[-1] - ph.guess.t[0])
        xg, ug = ph.guess.at(t_guess)
        X, xs = nlp.var(f"{ph.name}.x", ph.nx * len(frac), np.tile(ph.x_lb, len(frac)),
                        np.tile(ph.x_ub, len(frac)), xg.ravel(), np.tile(ocp.x_scale, len(frac)))
        X = ca.reshape(X, ph.nx, len(frac))
        n_u = N * d
        U, us = nlp.var(f"{ph.name}.u", ph.nu * n_u, np.tile(ph.u_lb, n_u), np.tile(ph.u_ub, n_u),
                        ug[1:].ravel(), np.tile(ph.u_scale, n_u))
        U = ca.reshape(U, ph.nu, n_u)
        # t0, T and pv at every collocation point, from its interval's copy (``lifting``)
        Z, zs, z_scale = interval_copies(nlp, ph.name, ca.vertcat(t0, T, pv), N)
        C = spread(Z, d)
        tc = C[0, :] + C[1, :] * ca.DM(frac[1:]).T
        nodes = _Nodes(ph, ocp.x_scale, z_scale, d, frac, np.repeat(width, d),
                       (xs.start, us.start, zs.start))
        D = ca.sparsify(ca.DM(self._differentiation(N)))
        dyn = ph.dynamics
        nlp.node_con(f"{ph.name}.collocation", X @ D,
                     nodes.term(lambda t, x, u, pv, h: -h * dyn(t, x, u, pv)),
                     nodes.idx, nodes.data, 0, 0, ocp.x_scale)
        for pc in ph.path:
            nlp.node_con(f"{ph.name}.{pc.name}", ca.DM.zeros(pc.fn.size1_out(0), n_u),
                         nodes.term(lambda t, x, u, pv, h, fn=pc.fn: fn(t, x, u, pv)),
                         nodes.idx, nodes.data, pc.lb, pc.ub, pc.scale)
        rate_constraints(nlp, ph, tc, U)
        if ph.idle_final_control and ph.nu and n_u > 1:
            nlp.con(f"{ph.name}.control_rate.final", U[:, -1] - U[:, -2], 0, 0, ph.u_scale)
        end = Endpoint(t0=t0, tf=t0 + T, x0=X[:, 0], xf=X[:, -1], uf=U[:, -1], p=p)

        def read(wopt: np.ndarray, t_num: tuple[float, float]) -> PhaseSolution:
            xv = (wopt[xs] * np.tile(ocp.x_scale, len(frac))).reshape(len(frac), ph.nx)
            uv = (wopt[us] * np.tile(ph.u_scale, n_u)).reshape(n_u, ph.nu)
            tv = t_num[0] + frac * (t_num[1] - t_num[0])
            return PhaseSolution(ph.name, tv, xv, tv[1:], uv)

        return end, read


class _Nodes:
    """The decision variables one collocation point's functions see, as they are in w: its
    state, its control and its interval's copy of (t0, T, pv); the point's place in the phase
    and its interval's width (fractions of the duration) are data."""

    def __init__(self, ph: Phase, x_scale, z_scale, degree: int, frac, width, starts):
        nx, nu, m = ph.nx, ph.nu, len(z_scale)
        x0, u0, z0 = starts
        j = np.arange(len(frac) - 1)
        self.idx = np.vstack([x0 + (j + 1) * nx + np.arange(nx)[:, None],
                              u0 + j * nu + np.arange(nu)[:, None],
                              z0 + (j // degree) * m + np.arange(m)[:, None]])
        self.data = np.vstack([np.asarray(frac[1:], dtype=float), np.asarray(width, float)])
        self.scales = (np.asarray(x_scale, float), np.asarray(ph.u_scale, float),
                       np.asarray(z_scale, float))

    def term(self, body) -> ca.Function:
        """fn(z, d) = body(t, x, u, pv, h) at the point, in physical units, h being the length
        of its interval."""
        xs, us, zsc = self.scales
        nx, nu = len(xs), len(us)
        z, d = ca.SX.sym("z", self.idx.shape[0]), ca.SX.sym("d", 2)
        x = z[:nx] * xs
        u = z[nx:nx + nu] * us
        c = z[nx + nu:] * zsc
        return ca.Function("node", [z, d], [body(c[0] + c[1] * d[0], x, u, c[2:], c[1] * d[1])])
