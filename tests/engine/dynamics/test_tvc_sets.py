"""TVC loads per engine set (engine.dynamics.tvc): each set at its own hinge and roll arm, the
engines' pseudo-gravity a S_e delta, and ungimballed thrust left undeflected."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
from sixdof_builders import example, twin_engine_stage

from engine.dynamics.tvc import gimbal_loads, phase_tvc
from engine.spec import scenario_from_dict
from engine.vehicle.model import VehicleModel


def _loads(tvc, thrust_by_element, x_cg, delta, ddot, a=0.0, twd=True):
    f, m = gimbal_loads(tvc, [ca.DM(v) for v in thrust_by_element], x_cg, ca.DM(delta),
                        ca.DM(ddot), ca.DM.zeros(2), twd, a)
    return np.array(f).ravel(), np.array(m).ravel()


def _cluster():
    """A centre engine (no roll arm, hinge 9.0 m) and four outer engines (roll arm 0.6 m,
    hinge 9.2 m), 50 kN each."""
    data = twin_engine_stage()
    eng = data["vehicle"]["elements"][0]["engines"][0]
    centre = dict(eng, name="centre", count=1, thrust_vac_N=5.0e4,
                  gimbal=dict(eng["gimbal"], roll_arm_m=0.0, first_moment_kg_m=30.0))
    outer = dict(eng, name="outer", count=4, thrust_vac_N=5.0e4,
                 gimbal=dict(eng["gimbal"], hinge_m=9.2, roll_arm_m=0.6))
    data["vehicle"]["elements"][0]["engines"] = [centre, outer]
    scn = scenario_from_dict(data)
    model = VehicleModel(scn)
    return phase_tvc(model, model.phase(0))


def test_engine_pseudo_gravity_is_a_s_e_delta():
    """Reference 000 Table 1 (tail-wags-dog) and the analytic model's a S_e delta term: an
    engine of mass m_e with its CG l_e = S_e/m_e aft of the hinge, deflected by delta, is
    accelerated at a along the body axis by the vehicle; the reaction -m_e a x_B acts at the
    engine CG, offset laterally by -l_e sin(delta). Its moment about the vehicle CG, computed
    here as r x F, is what the deflection adds with a != 0."""
    tvc = _cluster()
    x_cg, delta, a = 5.0, math.radians(2.0), 25.0
    thrust = [2.5e5]
    _, m0 = _loads(tvc, thrust, x_cg, [delta, -0.5 * delta, 0], [0, 0, 0], a=0.0)
    _, m1 = _loads(tvc, thrust, x_cg, [delta, -0.5 * delta, 0], [0, 0, 0], a=a)
    expected = np.zeros(3)
    for s in tvc.sets:
        g = s.gimbal
        m_e = g.engine_mass_kg
        l_e = g.first_moment_kg_m / m_e
        for dp, dy in ((delta, 0.0), (0.0, -0.5 * delta)):
            # pitch deflection: the thrust turns to +z, the engine CG to -z (and yaw: +y)
            r = np.array([x_cg - g.hinge_m - l_e * math.cos(dp) * math.cos(dy),
                          l_e * math.sin(dy), -l_e * math.sin(dp)])
            expected += s.count * np.cross(r, [-m_e * a, 0.0, 0.0])
    assert np.allclose(m1 - m0, expected, rtol=1e-9, atol=1e-9)
    assert np.abs(expected).max() > 10.0  # N m: not a vanishing term


def test_each_engine_set_acts_at_its_own_roll_arm_and_hinge():
    """Reference 001 §4 per engine: each engine deflected tangentially by delta_r at its arm
    e adds e (T_engine delta_r + S_e delta_r''); summed over the engines of each set,
    M_x = sum_k e_k (T_k delta_r + n_k S_k delta_r''). The centre engine (e = 0) adds
    nothing: lumping all five at the outer arm overstates roll authority by 5/4. Pitch: each
    set at its own lever."""
    tvc = _cluster()
    thrust, x_cg, dr, ddr = 2.5e5, 5.0, 1e-3, 50.0
    f, m = _loads(tvc, [thrust], x_cg, [0, 0, dr], [0, 0, ddr])
    outer = 4 * 5.0e4 / 2.5e5 * thrust
    se = 40.0  # per outer engine (twin_engine_stage)
    assert m[0] == pytest.approx(0.6 * (outer * math.sin(dr) + 4 * se * ddr), rel=1e-12)
    lumped = 0.6 * (thrust * math.sin(dr) + (30.0 + 4 * se) * ddr)  # all five at 0.6 m
    assert abs(m[0] - lumped) > 0.05 * abs(m[0])
    dp = math.radians(1.0)
    f, m = _loads(tvc, [thrust], x_cg, [dp, 0, 0], [0, 0, 0], twd=False)
    centre = thrust / 5
    assert f[2] == pytest.approx(thrust * math.sin(dp), rel=1e-12)
    assert m[1] == pytest.approx(centre * math.sin(dp) * 4.0 + (thrust - centre)
                                 * math.sin(dp) * 4.2, rel=1e-12)


def test_ungimballed_booster_thrust_is_not_deflected():
    """The boosted example's ground-lit boosters have no gimbal: a deflection turns only the
    core engine's thrust."""
    scn = scenario_from_dict(example("boosted_3stage.json"))
    model = VehicleModel(scn)
    tvc = phase_tvc(model, model.phase(0))
    burning = model.phase(0).burning
    core = model.index("core")
    assert len(burning) > 1 and {s.element for s in tvc.sets} == {core}
    thrust = [0.0] * model.n_elements
    for k in burning:
        thrust[k] = 1.0e6
    dp = math.radians(1.0)
    f, _ = _loads(tvc, thrust, 20.0, [dp, 0, 0], [0, 0, 0], twd=False)
    assert f[2] == pytest.approx(1.0e6 * math.sin(dp), rel=1e-12)
