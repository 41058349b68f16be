"""The Goddard rocket problem in the normalized form of COPS 3.0: Dolan, More and Munson,
'Benchmarking Optimization Software with COPS 3.0', Argonne ANL/MCS-TM-273 (2004), sec. 10.
Reported optimal final altitude: 1.01283 (to the digits COPS prints)."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from engine.optimization.ocp import OCP, BoundaryConstraint, Guess, Phase
from engine.optimization.solve import solve
from engine.optimization.transcription import make

H0, V0, M0, G0 = 1.0, 0.0, 1.0, 1.0
TC, HC, VC, MC = 3.5, 500.0, 620.0, 0.6
DC = 0.5 * VC * M0 / G0
C = 0.5 * np.sqrt(G0 * H0)
MF = MC * M0
TMAX = TC * G0 * M0
COPS_HF = 1.01283


def goddard(n_intervals: int) -> OCP:
    t, x, u, p = ca.SX.sym("t"), ca.SX.sym("x", 3), ca.SX.sym("u"), ca.SX.sym("p", 1)
    h, v, m = x[0], x[1], x[2]
    drag = DC * v**2 * ca.exp(-HC * (h - H0) / H0)
    g = G0 * (H0 / h) ** 2
    f = ca.Function("goddard", [t, x, u, p], [ca.vertcat(v, (u - drag) / m - g, -u / C)])
    tg = np.linspace(0, 0.2, 21)
    guess = Guess(tg, np.column_stack([1 + 0.01 * tg / 0.2, 0.6 * tg / 0.2 * (1 - tg / 0.2) + 0.05,
                                       1 - 0.4 * tg / 0.2]), np.full((21, 1), TMAX / 2))
    phase = Phase("flight", f, n_intervals, (0.05, 1.0), guess,
                  x_lb=np.array([H0, 0.0, MF]), x_ub=np.array([np.inf, np.inf, M0]),
                  u_lb=np.array([0.0]), u_ub=np.array([TMAX]), u_scale=np.array([TMAX]))
    return OCP(
        phases=[phase], x_scale=np.ones(3), t_scale=0.1, p_nominal=np.zeros(1),
        objective=lambda ends, p: -ends[-1].xf[0],
        x_initial=np.array([H0, V0, M0]),
        boundary=[BoundaryConstraint("final_mass", lambda ends, p: ends[-1].xf[2], MF, MF)],
    )


@pytest.fixture(scope="module")
def solutions():
    out = {}
    for method, opts, n in (("collocation", {"degree": 3}, 60),
                            ("multiple_shooting", {"steps": 4}, 150)):
        built = make(method, **opts).build(goddard(n))
        w, rep = solve(built, {"max_iter": 1000})
        out[method] = (-rep.objective, rep)
    return out


@pytest.mark.parametrize("method", ["collocation", "multiple_shooting"])
def test_goddard_final_altitude_matches_cops(solutions, method):
    hf, rep = solutions[method]
    assert rep.converged, rep
    assert abs(hf - COPS_HF) < 1e-4


def test_transcriptions_agree(solutions):
    assert abs(solutions["collocation"][0] - solutions["multiple_shooting"][0]) < 1e-4
