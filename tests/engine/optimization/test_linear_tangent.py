"""Linear-tangent steering: constant thrust acceleration over a flat Earth without drag,
minimum time to a given altitude and horizontal velocity with zero vertical velocity.
Bryson & Ho, Applied Optimal Control (1975), sec. 2.7: the optimal tan(theta) is linear in time."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from engine.optimization.ocp import OCP, BoundaryConstraint, Guess, Phase
from engine.optimization.solve import solve
from engine.optimization.transcription import make

A, G = 2.0 * 9.80665, 9.80665
HF, VXF = 100e3, 3000.0


def problem(n: int) -> OCP:
    t, x, u, p = ca.SX.sym("t"), ca.SX.sym("x", 4), ca.SX.sym("u"), ca.SX.sym("p", 1)
    f = ca.Function("lts", [t, x, u, p],
                    [ca.vertcat(x[2], x[3], A * ca.cos(u), A * ca.sin(u) - G)])
    tg = np.linspace(0, 250, 11)
    s = tg / 250
    guess = Guess(tg, np.column_stack([0.5 * VXF * tg * s, HF * s, VXF * s, 800 * (1 - s) * s]),
                  np.column_stack([np.radians(60 - 60 * s)]))
    inf = np.full(4, np.inf)
    ph = Phase("ascent", f, n, (50.0, 600.0), guess, -inf, inf,
               np.array([-np.pi / 2]), np.array([np.pi / 2]), np.array([1.0]))
    final = lambda ends, p: ca.vertcat(ends[-1].xf[1], ends[-1].xf[2], ends[-1].xf[3])  # noqa: E731
    return OCP(phases=[ph], x_scale=np.array([1e5, 1e5, 1e3, 1e3]), t_scale=100.0,
               p_nominal=np.zeros(1), objective=lambda ends, p: ends[-1].tf,
               objective_scale=100.0, x_initial=np.zeros(4),
               boundary=[BoundaryConstraint("target", final, np.array([HF, VXF, 0.0]),
                                            np.array([HF, VXF, 0.0]), 1e3)])


@pytest.mark.parametrize("method,opts,n", [("collocation", {"degree": 4}, 10),
                                            ("multiple_shooting", {"steps": 4}, 60)])
def test_optimal_tangent_is_linear_in_time(method, opts, n):
    built = make(method, **opts).build(problem(n))
    w, rep = solve(built)
    assert rep.converged, rep
    sol = built.phases(w)[0]
    t, tan = sol.u_t, np.tan(sol.u[:, 0])
    if method == "multiple_shooting":  # piecewise-constant control sits at interval midpoints
        t = t + 0.5 * (sol.t[1] - sol.t[0])
    fit = np.polyfit(t, tan, 1)
    resid = tan - np.polyval(fit, t)
    assert np.max(np.abs(resid)) < 1e-3 * max(1.0, np.ptp(tan))
