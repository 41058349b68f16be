"""Verification of the linear models against the nonlinear 6-DoF (reference 000 §4.2)."""

from __future__ import annotations

import numpy as np
from lin_cases import trajectory

from engine.linearization import Effects, build_linear_model
from engine.linearization.from_trajectory import (
    PointBuilder,
    autopilot_point,
    effects_for,
    poi_indices,
)
from engine.linearization.jacobian import JacobianLinearizer, coordinate_map
from engine.linearization.verify import frozen_point, ltv_closed_loop, ltv_window


def _frozen(tr, k, eff, which):
    pt = PointBuilder(tr).point(k)
    m = build_linear_model(pt, eff, ("pitch",))
    masses = [s.mass_kg for s in pt.slosh]
    cm = coordinate_map(m, tr.scenario, tr.x[k], masses, pt.mass_kg)
    model = m if which == "analytic" else JacobianLinearizer(tr).model(k, m, masses, pt.mass_kg)
    xi0 = np.zeros(len(m.states))
    xi0[m.index("state", "theta")] = 1e-3
    step = np.array([1e-3 if s.group == "control" else 0.0 for s in m.inputs])
    return frozen_point(tr, k, model, cm, xi0, lambda t: step)


def test_frozen_point_error_grows_with_dt_and_is_below_1_percent_at_half_a_second():
    """Reference 000 §4.2: the linear response is close to the 6-DoF's for small dt and
    diverges as dt grows. Issue 7: < 1 % at dt = 0.5 s on the example. Jacobian model of the
    full example (slosh, bending, actuator, tail-wags-dog) at 10, 25 and 40 s: a 1 mrad
    attitude perturbation and a 1 mrad deflection step. Measured 0.4 % at 0.5 s, 2-7 % at 2 s."""
    tr = trajectory()
    for k in poi_indices(tr)[1::3]:
        res = _frozen(tr, k, effects_for(tr.scenario), "jacobian")
        d = dict(zip(res.dt_s, res.error, strict=True))
        assert d[0.5] < 0.01, (tr.time_s[k], d)
        assert d[2.0] > 2 * d[0.1], (tr.time_s[k], d)
        # the responses are real: the attitude moved by more than its initial perturbation
        assert np.abs(res.nonlinear[:, 2]).max() > 2e-3


def test_rigid_analytic_frozen_point_is_below_1_percent_at_half_a_second():
    """The analytic model (equations 1-9 with jet damping and actuator off) against the 6-DoF
    with the matching rigid blocks, same perturbation as above."""
    tr = trajectory(rigid=True)
    k = poi_indices(tr)[4]
    res = _frozen(tr, k, Effects(jet_damping=True, aero_damping=False), "analytic")
    d = dict(zip(res.dt_s, res.error, strict=True))
    assert d[0.5] < 0.01, d
    assert d[2.0] > d[0.1]


def test_ltv_closed_loop_tracks_the_6dof_closed_loop():
    """Reference 000 §4.2 second approach: matrices on a 0.5 s grid, interpolated, in closed
    loop with the discrete autopilot, against the 6-DoF in closed loop with its own autopilot
    from the same 2 mrad attitude perturbation; the attitude error stays within 2 % of the
    response's peak (measured 0.4 %) and the response is a damped transient."""
    tr = trajectory()
    i, t_a, t_b = ltv_window(tr)
    k0, k1 = tr.index_at(t_a), tr.index_at(t_b)
    pb, eff = PointBuilder(tr), effects_for(tr.scenario)
    models, maps = [], []
    for k in list(range(k0, k1 + 1, 5)):
        pt = pb.point(k)
        models.append(build_linear_model(pt, eff, ("pitch", "yaw")))
        maps.append(coordinate_map(models[-1], tr.scenario, tr.x[k],
                                   [s.mass_kg for s in pt.slosh], pt.mass_kg))
    xi0 = np.zeros(len(models[0].states))
    xi0[models[0].index("state", "theta")] = 2e-3
    res = ltv_closed_loop(tr, k0, float(tr.time_s[k1]), models, maps,
                          autopilot_point(tr.scenario, t_a, 0.0), xi0)
    theta = res.states.index("theta")
    assert res.metrics["theta"]["relative"] < 0.02
    assert abs(res.nonlinear[-1, theta]) < 0.1 * 2e-3  # the autopilot removed the error
