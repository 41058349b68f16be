"""The Jacobian model (CasADi derivatives of the nonlinear 6-DoF) and the analytic model of
reference 000 eqs. (1)-(10) agree on the rigid and slosh blocks across both stages.

Two derivations of one physics that share no code for the rigid-slosh coupling: the analytic
model writes Lagrange's equations with the full inertia and the mass-matrix couplings
M[z, s_j] = m_j, M[theta, s_j] = m_j (x_j - x_cg) (``engine.linearization.plane``); the 6-DoF
has a rigid body that excludes the slosh masses and Newton's law for each mass
(``engine.dynamics.slosh_coupling``). Before the coupling the control effectiveness differed
by about I / (I - sum m_j l_j^2) and the slosh blocks by 4-19 % (benchmarks/lin_agreement.py).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import pytest
from lin_cases import short_example

from engine.linearization import Effects, build_linear_model
from engine.linearization.from_trajectory import PointBuilder, effects_for
from engine.linearization.jacobian import JacobianLinearizer, coordinate_map, project
from engine.spec import scenario_from_dict

# 6-DoF blocks: slosh, tail-wags-dog, actuator, jet damping, dI/dt, CP rate term on
BLOCKS = {"bending": False}
TIMES = (30.0, 100.0, 150.0, 175.0)  # stage 1 (two tanks), stage 2 burning (one tank)


@lru_cache(maxsize=1)
def _flight():
    from engine.linearization.trajectory import fly

    return fly(scenario_from_dict(short_example(180.0, BLOCKS)))


def _block_errors(m, mj) -> dict[str, float]:
    groups = np.array([s.group for s in m.states])
    ctrl = [i for i, s in enumerate(m.inputs) if s.group == "control"]
    out = {}
    for r in ("rigid", "slosh"):
        rows = groups == r
        for c in ("rigid", "slosh", "actuator"):
            a, aj = m.A[np.ix_(rows, groups == c)], mj.A[np.ix_(rows, groups == c)]
            if a.size and np.abs(a).max() > 0:
                out[f"A {r}<-{c}"] = np.abs(a - aj).max() / np.abs(a).max()
        b, bj = m.B[np.ix_(rows, ctrl)], mj.B[np.ix_(rows, ctrl)]
        if np.abs(b).max() > 0:
            out[f"B {r}"] = np.abs(b - bj).max() / np.abs(b).max()
    return out


@pytest.mark.parametrize("time_s", TIMES)
def test_jacobian_and_analytic_models_agree_on_rigid_and_slosh_blocks(time_s):
    """Issue 18: within 0.5 % of each block's largest entry (measured: below 1e-4 % in the
    pitch plane; up to 0.3 % on the small yaw-plane aerodynamic entries at 150 s, where the
    analytic model neglects the reference angle of attack of the pitch plane), both planes,
    with slosh, tail-wags-dog (pseudo-gravity a S_e delta), the actuator, jet damping and the
    l_CP theta'/V term of eq. (3) on in both models. The slosh block is present at every point
    (two tanks in stage 1, the stage-2 tank after stage-1 burnout), and the engine block is
    checked through the actuator columns."""
    tr = _flight()
    k = int(np.argmin(np.abs(tr.time_s - time_s)))
    pt = PointBuilder(tr).point(k)
    assert pt.slosh, "the point has no slosh mass: the test would not test the coupling"
    eff = effects_for(tr.scenario)
    eff = Effects(slosh=True, tail_wags_dog=True, actuator=True, jet_damping=True,
                  aero_damping=eff.aero_damping)
    assert eff.aero_damping
    m = build_linear_model(pt, eff, ("pitch", "yaw"))
    _, jx, ju = JacobianLinearizer(tr).jacobians(k)
    cmap = coordinate_map(m, tr.scenario, tr.x[k], [s.mass_kg for s in pt.slosh], pt.mass_kg,
                          [s.tank_index for s in pt.slosh])  # stage 2: tank 1, not 0
    mj = project(jx, ju, cmap, m)
    errors = _block_errors(m, mj)
    assert {"A rigid<-slosh", "A slosh<-rigid", "A slosh<-slosh", "B rigid"} <= set(errors)
    worst = max(errors, key=errors.get)
    assert errors[worst] < 5e-3, (worst, errors)
    # the slosh coupling is not negligible here: dropping it changes theta''/delta by 0.3 %
    # (stage 2, one small tank) to 2 % (stage 1), far above the agreement measured
    th = m.index("state", "theta_dot")
    m_rigid = build_linear_model(pt, Effects(tail_wags_dog=True, actuator=True,
                                             jet_damping=True, aero_damping=True), ("pitch",))
    col = m.index("state", "delta_theta")
    d_rigid = m_rigid.A[m_rigid.index("state", "theta_dot"),
                        m_rigid.index("state", "delta_theta")]
    effect = abs(m.A[th, col] / d_rigid - 1)
    assert effect > 1e-3
    # the control effectiveness, which counted the slosh mass as rigid inertia before
    assert errors["B rigid"] < 0.1 * effect
