"""Optional effects of reference 000 Table 1: tail-wags-dog, bending, slosh, jet damping,
distributed aerodynamics, actuator, sensor position."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import eigvals

from engine.linearization import (
    Actuator,
    AeroStation,
    BendingMode,
    Effects,
    PlantPoint,
    SloshMass,
    TvcEngine,
    build_linear_model,
)


def point(**kw) -> PlantPoint:
    base = dict(
        time_s=30.0, mass_kg=40_000.0, pitch_inertia_kg_m2=1.5e6, yaw_inertia_kg_m2=1.5e6,
        cg_station_m=18.0, thrust_n=8.0e5, hinge_station_m=28.0, dynamic_pressure_pa=20_000.0,
        speed_m_s=300.0, reference_area_m2=3.0, cn_alpha_per_rad=2.8, cp_station_m=12.0,
        axial_force_n=5.0e4,
    )
    base.update(kw)
    return PlantPoint(**base)


def vacuum(**kw) -> PlantPoint:
    return point(dynamic_pressure_pa=0.0, axial_force_n=0.0, **kw)


def zeros_of(model, inp: str, out: str) -> np.ndarray:
    """Invariant zeros: finite generalized eigenvalues of the Rosenbrock pencil."""
    i, o = model.index("input", inp), model.index("output", out)
    n = model.A.shape[0]
    pencil = np.block([[model.A, model.B[:, [i]]], [model.C[[o]], model.D[[o]][:, [i]]]])
    e = np.zeros((n + 1, n + 1))
    e[:n, :n] = np.eye(n)
    ev = eigvals(pencil, e)
    return ev[np.isfinite(ev)]


def imaginary_zero(zeros: np.ndarray) -> float:
    pick = zeros[(np.abs(zeros.imag) > 1.0)]
    assert pick.size == 2 and np.all(np.abs(pick.real) < 1e-6 * np.abs(pick.imag))
    return float(np.abs(pick[0].imag))


ENGINE = TvcEngine(mass_kg=900.0, first_moment_kg_m=900.0 * 0.9, hinge_inertia_kg_m2=1100.0)


def test_tail_wags_dog_zeros_where_engine_inertia_puts_them():
    """Reference 001 §4 (and Greensite 1970): the engine reaction -(S_e l + I_e) delta''
    against the thrust moment -T l delta gives delta -> theta zeros at
    omega^2 = T l_PVP / (S_e l_PVP + I_e) (zero sensed axial acceleration, no aero)."""
    pt = vacuum(engine=ENGINE, actuator=Actuator(50.0, 0.7), axial_acceleration_m_s2=0.0)
    m = build_linear_model(pt, Effects(tail_wags_dog=True, actuator=True))
    w = imaginary_zero(zeros_of(m, "delta_theta_cmd", "theta"))
    arm = pt.tvc_lever_arm_m
    se, ie = ENGINE.first_moment_kg_m, ENGINE.hinge_inertia_kg_m2
    expected = math.sqrt(pt.thrust_n * arm / (se * arm + ie))
    assert w == pytest.approx(expected, rel=1e-6)
    # without the effect there is no such zero
    plain = build_linear_model(pt, Effects(actuator=True))
    assert not np.any(np.abs(zeros_of(plain, "delta_theta_cmd", "theta").imag) > 1.0)


def test_tail_wags_dog_roll_form_for_two_engines():
    """Reference 001 §4: p/delta_r ~ (s^2 + T/(2 S_e)) for two engines of first moment S_e
    and total thrust T. The pitch zero T l / (2 (S_e l + I_e)) tends to it when the engine's
    own inertia about the hinge is negligible against S_e l (l_e = 1 mm, l = 10 m: the ratio
    is (1 + l_e/l)^-1/2 = 1 - 5e-5)."""
    eng = TvcEngine(mass_kg=500.0, first_moment_kg_m=500.0 * 0.001,
                    hinge_inertia_kg_m2=500.0 * 0.001**2, count=2)
    pt = vacuum(engine=eng, actuator=Actuator(50.0, 0.7), axial_acceleration_m_s2=0.0)
    m = build_linear_model(pt, Effects(tail_wags_dog=True, actuator=True))
    w = imaginary_zero(zeros_of(m, "delta_theta_cmd", "theta"))
    assert w == pytest.approx(math.sqrt(pt.thrust_n / (2 * eng.first_moment_kg_m)), rel=1e-4)


def test_tail_wags_dog_with_axial_acceleration_and_the_ddot_input():
    """With the sensed axial acceleration a the engine's offset load a S_e delta adds to the
    thrust moment: omega^2 = (T l + a S_e)/(S_e l + I_e); in vacuum (a = T/M) the relative
    shift from the reference-001 form is m_e l_e / (M l_PVP) (0.2 % here). Without the
    actuator, Table 1 adds the input delta''."""
    pt = vacuum(engine=ENGINE)
    m = build_linear_model(pt, Effects(tail_wags_dog=True))
    assert "delta_theta_ddot" in m.input_names
    i_th = m.index("state", "theta_dot")
    b_d = m.B[i_th, m.index("input", "delta_theta")]
    b_dd = m.B[i_th, m.index("input", "delta_theta_ddot")]
    a, arm, se, ie = pt.axial_acceleration, pt.tvc_lever_arm_m, 810.0, 1100.0
    assert b_d / b_dd == pytest.approx((pt.thrust_n * arm + a * se) / (se * arm + ie), rel=1e-12)
    ref = pt.thrust_n * arm / (se * arm + ie)
    assert b_d / b_dd / ref - 1.0 == pytest.approx(810.0 / (pt.mass_kg * arm), rel=1e-9)
    assert m.B[m.index("state", "z_dot"), m.index("input", "delta_theta_ddot")] == pytest.approx(
        -se / pt.mass_kg)


MODE_X = (0.0, 15.0, 30.0)


def mode(w=25.0, zeta=0.02, slope=(-0.1, 0.02, 0.1)) -> BendingMode:
    return BendingMode(w, zeta, 2000.0, MODE_X, (1.0, -0.5, 1.2), slope)


def test_bending_mode_poles_and_sensor_output():
    """Uncoupled (no thrust, no aero) the mode is mu(eta'' + 2 zeta w eta' + w^2 eta) = 0:
    poles -zeta w +- j w sqrt(1 - zeta^2); a sensor at x_s sees theta + sigma(x_s) eta and
    z + (x_s - x_cg) theta + phi(x_s) eta (reference 000 Table 1, sensor position)."""
    pt = vacuum(thrust_n=0.0, bending=(mode(),), sensor_station_m=10.0)
    m = build_linear_model(pt, Effects(bending=True, sensor=True))
    blk = m.select(states="bending")
    w, z = 25.0, 0.02
    expected = np.array([-z * w - 1j * w * math.sqrt(1 - z * z), -z * w + 1j * w * math.sqrt(1 - z * z)])
    np.testing.assert_allclose(np.sort_complex(blk.poles()), expected, rtol=1e-12)
    assert not np.any(m.block("A", "rigid", "bending"))
    sig = -0.1 + (0.02 + 0.1) * 10.0 / 15.0  # linear interpolation of the slope table at 10 m
    phi = 1.0 + (-0.5 - 1.0) * 10.0 / 15.0
    row = m.C[m.index("output", "theta_sensor")]
    assert row[m.index("state", "theta")] == 1.0
    assert row[m.index("state", "eta1")] == pytest.approx(sig)
    rate = m.C[m.index("output", "theta_dot_sensor")]
    assert rate[m.index("state", "eta1_dot")] == pytest.approx(sig)
    pos = m.C[m.index("output", "z_sensor")]
    assert pos[m.index("state", "theta")] == pytest.approx(10.0 - 18.0)
    assert pos[m.index("state", "eta1")] == pytest.approx(phi)


def test_bending_modal_force_of_gimballed_thrust():
    """Greensite (1970) / Bisplinghoff: the generalized force of the gimballed thrust on mode i
    is -T phi_i(x_hinge) delta, so eta'' gains -T phi(x_e)/mu per radian of deflection."""
    pt = vacuum(bending=(mode(),))
    m = build_linear_model(pt, Effects(bending=True))
    phi_h = -0.5 + (1.2 + 0.5) * (28.0 - 15.0) / 15.0
    b = m.B[m.index("state", "eta1_dot"), m.index("input", "delta_theta")]
    assert b == pytest.approx(-pt.thrust_n * phi_h / 2000.0, rel=1e-12)


def test_slosh_free_vehicle_two_body_frequency():
    """A spring k = m w^2 between slosh mass m (station arm d) and a free vehicle of total mass
    M and inertia I: the relative coordinate has the reduced inertia
    m (1 - m/M - m d^2/I) (two-body problem, e.g. Abramson NASA SP-106 §6), so the poles are
    the roots of m_eff s^2 + 2 zeta w m s + m w^2; as M, I -> inf they tend to the given
    -zeta w +- j w sqrt(1 - zeta^2)."""
    sm = SloshMass(mass_kg=4000.0, station_m=12.0, frequency_rad_s=5.0, damping_ratio=0.05)
    pt = vacuum(thrust_n=0.0, slosh=(sm,))
    m = build_linear_model(pt, Effects(slosh=True))
    d = 12.0 - 18.0
    meff = 4000.0 * (1 - 4000.0 / 4e4 - 4000.0 * d**2 / 1.5e6)
    expected = np.roots([meff, 2 * 0.05 * 5.0 * 4000.0, 4000.0 * 25.0])
    osc = m.poles()[np.abs(m.poles().imag) > 1e-6]
    np.testing.assert_allclose(np.sort_complex(osc), np.sort_complex(expected), rtol=1e-10)
    big = vacuum(thrust_n=0.0, slosh=(sm,), mass_kg=4e9, pitch_inertia_kg_m2=1.5e14)
    osc = build_linear_model(big, Effects(slosh=True)).poles()
    osc = osc[np.abs(osc.imag) > 1e-6]
    np.testing.assert_allclose(np.sort_complex(osc), [-0.25 - 5j * math.sqrt(1 - 0.0025),
                                                       -0.25 + 5j * math.sqrt(1 - 0.0025)],
                               rtol=1e-6)


def test_slosh_internal_forces_conserve_momentum():
    """Newton's third law: for a free vehicle the slosh forces are internal, so the linear
    momentum M z' + sum m_j s_j' and the angular momentum I theta' + sum m_j d_j s_j' about
    the CG are constant (their rates are zero for every state)."""
    masses = (SloshMass(3000.0, 10.0, 4.0, 0.03), SloshMass(2000.0, 24.0, 6.0, 0.01))
    pt = vacuum(thrust_n=0.0, slosh=masses)
    m = build_linear_model(pt, Effects(slosh=True))
    lin, ang = np.zeros(m.A.shape[0]), np.zeros(m.A.shape[0])
    lin[m.index("state", "z_dot")] = pt.mass_kg
    ang[m.index("state", "theta_dot")] = pt.pitch_inertia_kg_m2
    for j, s in enumerate(masses):
        k = m.index("state", f"slosh{j + 1}_dot")
        lin[k] = s.mass_kg
        ang[k] = s.mass_kg * (s.station_m - pt.cg_station_m)
    scale = np.abs(m.A).max() * pt.pitch_inertia_kg_m2
    np.testing.assert_allclose(lin @ m.A, 0.0, atol=1e-12 * scale)
    np.testing.assert_allclose(ang @ m.A, 0.0, atol=1e-12 * scale)
    # the mass is accounted for: without the internal coupling this would fail
    assert np.any(np.abs(m.A[m.index("state", "z_dot")]) > 0)


def test_tilted_thrusting_vehicle_does_not_excite_slosh():
    """Under thrust the specific force stays along the body axis when the rigid vehicle tilts:
    from rest with theta = theta0 (vacuum, no deflection) the slosh masses feel no lateral
    specific force, s''(0) = 0, while the CG accelerates at -a theta0 (eq. 1)."""
    masses = (SloshMass(3000.0, 10.0, 4.0, 0.03),)
    pt = vacuum(slosh=masses)
    m = build_linear_model(pt, Effects(slosh=True))
    x0 = np.zeros(m.A.shape[0])
    x0[m.index("state", "theta")] = 0.01
    xd = m.A @ x0
    assert xd[m.index("state", "slosh1_dot")] == pytest.approx(0.0, abs=1e-15)
    assert xd[m.index("state", "z_dot")] == pytest.approx(-pt.thrust_n / pt.mass_kg * 0.01)


def test_jet_damping_term():
    """Jet damping (Thomson, Introduction to Space Dynamics, 1961, §9.6): the exhaust leaving
    at the nozzle exit carries angular momentum, a moment -mdot l_ne^2 theta'."""
    pt = point(mass_flow_kg_s=300.0, nozzle_exit_station_m=29.5)
    base = build_linear_model(pt)
    jd = build_linear_model(pt, Effects(jet_damping=True))
    diff = jd.A - base.A
    expected = -300.0 * (29.5 - 18.0) ** 2 / pt.pitch_inertia_kg_m2
    assert diff[3, 3] == pytest.approx(expected, rel=1e-12)
    diff[3, 3] = 0.0
    assert not np.any(diff)


def test_distributed_aero_reduces_to_lumped_and_sums_moments():
    """Normal force distributed over stations: one slice at the CP carrying C_Na is the lumped
    model of eq. (6); two slices with the same total force and moment give the same static
    terms but the damping sum N_k d_k^2 / (I V) instead of N d_cp^2 / (I V)."""
    one = point(aero_stations=(AeroStation(12.0, 2.8 / 2.0, 2.0),))
    lumped = build_linear_model(one)
    dist = build_linear_model(one, Effects(distributed_aero=True))
    np.testing.assert_allclose(dist.A, lumped.A, rtol=1e-12)
    np.testing.assert_allclose(dist.B, lumped.B, rtol=1e-12)
    # slices at 4 m and 20 m: N1 + N2 = N, N1 d1 + N2 d2 = N d_cp (d = x - x_cg)
    qs, n_tot = 20_000.0 * 3.0, 20_000.0 * 3.0 * 2.8
    d1, d2, dcp = 4.0 - 18.0, 20.0 - 18.0, 12.0 - 18.0
    n1 = n_tot * (dcp - d2) / (d1 - d2)
    n2 = n_tot - n1
    two = point(aero_stations=(AeroStation(4.0, n1 / qs, 1.0), AeroStation(20.0, n2 / qs, 1.0)))
    m2 = build_linear_model(two, Effects(distributed_aero=True))
    np.testing.assert_allclose(m2.A[:, 2], lumped.A[:, 2], rtol=1e-12)
    i, v = 1.5e6, 300.0
    assert m2.A[3, 3] == pytest.approx(-(n1 * d1**2 + n2 * d2**2) / (i * v), rel=1e-12)


def test_distributed_aero_forces_bending():
    """With distributed aerodynamics the slice forces do virtual work on the modes:
    eta'' gains -sum N_k phi(x_k) / mu per radian of theta."""
    pt = point(bending=(mode(),), aero_stations=(AeroStation(15.0, 1.0, 2.0),))
    m = build_linear_model(pt, Effects(bending=True, distributed_aero=True))
    nk = 20_000.0 * 3.0 * 1.0 * 2.0
    a = m.A[m.index("state", "eta1_dot"), m.index("state", "theta")]
    assert a == pytest.approx(-nk * (-0.5) / 2000.0, rel=1e-12)
    lumped = build_linear_model(pt, Effects(bending=True))
    assert lumped.A[m.index("state", "eta1_dot"), m.index("state", "theta")] == 0.0


def test_actuator_states_and_consistency_with_ideal_deflection():
    """Table 1: the input becomes delta_cmd, states delta and delta' are prepended (eq. 10
    order), the actuator poles are -zeta wn +- j wn sqrt(1 - zeta^2) with unit DC gain, and
    delta enters the rigid rows exactly as the input delta of the model without actuator."""
    pt = point(actuator=Actuator(40.0, 0.6))
    m = build_linear_model(pt, Effects(actuator=True))
    assert m.state_names[:2] == ("delta_theta", "delta_theta_dot")
    assert m.states[0].group == "actuator"
    act = m.select(states="actuator")
    wn, z = 40.0, 0.6
    np.testing.assert_allclose(np.sort_complex(act.poles()),
                               [-z * wn - 1j * wn * math.sqrt(1 - z * z),
                                -z * wn + 1j * wn * math.sqrt(1 - z * z)], rtol=1e-12)
    ideal = build_linear_model(pt)
    np.testing.assert_allclose(m.block("A", "rigid", "actuator")[:, 0], ideal.B[:, 0], rtol=1e-12)
    gain = -np.linalg.solve(act.A, act.B[:, [0]])[0, 0]
    assert gain == pytest.approx(1.0)


def test_all_effects_together_and_both_axes():
    eff = Effects.all()
    pt = point(bending=(mode(),), slosh=(SloshMass(2000.0, 14.0, 5.0, 0.02),), engine=ENGINE,
               mass_flow_kg_s=250.0, nozzle_exit_station_m=29.0, sensor_station_m=9.0,
               actuator=Actuator(50.0, 0.7), roll_inertia_kg_m2=2e5, roll_rate_rad_s=0.3,
               aero_stations=(AeroStation(6.0, 0.3, 6.0), AeroStation(20.0, 0.1, 10.0)))
    m = build_linear_model(pt, eff, axes=("pitch", "yaw"))
    assert m.A.shape == (20, 20)
    groups = [s.group for s in m.states if s.axis == "pitch"]
    assert groups == ["actuator"] * 2 + ["rigid"] * 4 + ["bending"] * 2 + ["slosh"] * 2
    assert m.block("A", "rigid", "rigid", axes="pitch").shape == (4, 4)
    assert np.any(m.block("A", "rigid", "slosh"))
    assert np.all(np.isfinite(m.A))
