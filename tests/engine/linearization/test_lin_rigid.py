"""Rigid pitch/yaw model of reference 000 §4.1 equations (1)-(9), its structure and files."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.io import loadmat

from engine.linearization import (
    BendingMode,
    Effects,
    PlantPoint,
    SloshMass,
    build_linear_model,
    linearize_points,
    points_of_interest,
    save_grid,
)


def rigid_point(**kw) -> PlantPoint:
    base = dict(
        time_s=60.0, mass_kg=50_000.0, pitch_inertia_kg_m2=2.0e6, yaw_inertia_kg_m2=2.5e6,
        cg_station_m=20.0, thrust_n=1.0e6, hinge_station_m=30.0, dynamic_pressure_pa=25_000.0,
        speed_m_s=500.0, reference_area_m2=4.0, cn_alpha_per_rad=2.5, cp_station_m=14.0,
        axial_force_n=80_000.0,
    )
    base.update(kw)
    return PlantPoint(**base)


def test_matrices_equal_equations_4_5_8_term_by_term():
    """Reference 000 eq. (4), (5) (A, B) and (8) (C, D), entered by hand from the paper.

    N = Q S C_Na = 25e3 * 4 * 2.5 = 2.5e5 N/rad, l_CP = 20 - 14 = 6 m, l_PVP = 30 - 20 = 10 m.
    The (theta', theta') entry is -N l_CP^2/(I V) as in eq. (5); the matrix of eq. (6) prints
    it without the minus sign, which would make aerodynamic damping destabilizing.
    """
    m = build_linear_model(rigid_point())
    M, Iyy, T, D, V, Q = 5e4, 2e6, 1e6, 8e4, 500.0, 25e3
    N, lcp, lpvp = 2.5e5, 6.0, 10.0
    A = np.array([
        [0, 1, 0, 0],
        [0, -N / (M * V), -(T + N - D) / M, N * lcp / (M * V)],
        [0, 0, 0, 1],
        [0, N * lcp / (Iyy * V), N * lcp / Iyy, -N * lcp**2 / (Iyy * V)],
    ])
    B = np.array([[0, 0], [-T / M, N / (M * V)], [0, 0], [-T * lpvp / Iyy, -N * lcp / (Iyy * V)]])
    C = np.vstack([[0, Q / V, Q, -Q * lcp / V], np.eye(4)])
    Dm = np.array([[0, -Q / V], [0, 0], [0, 0], [0, 0], [0, 0]])
    assert m.state_names == ("z", "z_dot", "theta", "theta_dot")
    assert m.input_names == ("delta_theta", "v_wz")
    assert m.output_names == ("q_alpha", "z", "z_dot", "theta", "theta_dot")
    np.testing.assert_allclose(m.A, A, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(m.B, B, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(m.C, C, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(m.D, Dm, rtol=1e-12, atol=1e-15)


def test_unstable_vehicle_poles_at_plus_minus_sqrt_mu_alpha():
    """Greensite, Analysis and Design of Space Vehicle Flight Control Systems (1970), rigid
    short-period: without aerodynamic damping and drift coupling (V -> inf) and with delta = 0
    the attitude obeys theta'' = mu_a theta, mu_a = N l_CP / I, poles +-sqrt(mu_a)."""
    pt = rigid_point(speed_m_s=1e9)
    m = build_linear_model(pt, Effects(aero_damping=False))
    mu = pt.normal_force_slope_n_per_rad * pt.cp_lever_arm_m / pt.pitch_inertia_kg_m2
    poles = np.sort(m.poles().real)
    np.testing.assert_allclose(poles[[0, -1]], [-math.sqrt(mu), math.sqrt(mu)], rtol=1e-6)
    np.testing.assert_allclose(poles[1:3], 0.0, atol=1e-6)


def test_characteristic_polynomial_with_drift_matches_hand_expansion():
    """det(sI - A) for eq. (6) expanded by hand (z is a free integrator):
    s [ (s - a22)(s^2 - a44 s - a43) - a42 (a23 + a24 s) ]."""
    pt = rigid_point()
    m = build_linear_model(pt)
    M, Iyy, V = pt.mass_kg, pt.pitch_inertia_kg_m2, pt.speed_m_s
    N, lcp, T, D = pt.normal_force_slope_n_per_rad, pt.cp_lever_arm_m, pt.thrust_n, pt.axial_force_n
    a22, a23, a24 = -N / (M * V), -(T + N - D) / M, N * lcp / (M * V)
    a42, a43, a44 = N * lcp / (Iyy * V), N * lcp / Iyy, -N * lcp**2 / (Iyy * V)
    p = np.polymul([1, 0], np.polysub(np.polymul([1, -a22], [1, -a44, -a43]),
                                      np.polymul([a42], [a24, a23])))
    np.testing.assert_allclose(np.poly(m.A), p, rtol=1e-9, atol=1e-12)


def test_yaw_plane_is_the_rotated_pitch_plane():
    """The yaw plane is the pitch plane rotated +90 deg about the roll axis (z -> -y,
    theta -> psi): same poles for equal inertias; a positive delta_psi pushes the tail to
    +y (y'' = +T/M delta) and yaws the nose left (psi'' = -T l_PVP / I_zz delta)."""
    pt = rigid_point(yaw_inertia_kg_m2=2.0e6)
    mp = build_linear_model(pt)
    my = build_linear_model(pt, axes=("yaw",))
    np.testing.assert_allclose(my.poles(), mp.poles(), rtol=1e-12)
    assert my.state_names == ("y", "y_dot", "psi", "psi_dot")
    b = my.B[:, my.index("input", "delta_psi")]
    assert b[1] == pytest.approx(pt.thrust_n / pt.mass_kg)
    assert b[3] == pytest.approx(-pt.thrust_n * pt.tvc_lever_arm_m / pt.yaw_inertia_kg_m2)
    # a wind along +Y_D produces a relative wind from the right: the vehicle drifts to +y
    assert my.B[1, my.index("input", "v_wy")] > 0 and mp.B[1, mp.index("input", "v_wz")] > 0


def test_roll_coupling_free_spinning_body_nutation():
    """Torque-free axisymmetric body seen in axes rolling with it at p (Kaplan, Modern
    Spacecraft Dynamics and Control, 1976, ch. 2; Wertz 1978 §15.2): the attitude modes are
    the body-frame nutation at lambda = (I_xx - I) p / I and the apparent rotation -p of a
    fixed inertial tilt; the translation shows Coriolis/centripetal roots 0, 0, +-j p."""
    pt = rigid_point(thrust_n=0.0, axial_force_n=0.0, dynamic_pressure_pa=0.0,
                     yaw_inertia_kg_m2=2.0e6, roll_inertia_kg_m2=3.0e5, roll_rate_rad_s=2.0)
    m = build_linear_model(pt, Effects(pitch_yaw_coupling=True), axes=("pitch", "yaw"))
    att = m.select(states="rigid").A
    idx = [m.state_names.index(n) for n in ("theta", "theta_dot", "psi", "psi_dot")]
    ev = np.sort(np.linalg.eigvals(m.A[np.ix_(idx, idx)]).imag)
    lam = (3.0e5 - 2.0e6) / 2.0e6 * 2.0
    np.testing.assert_allclose(ev, np.sort([lam, -lam, 2.0, -2.0]), rtol=1e-10)
    assert att.shape == (8, 8)
    tr = [m.state_names.index(n) for n in ("z", "z_dot", "y", "y_dot")]
    evt = np.linalg.eigvals(m.A[np.ix_(tr, tr)])
    np.testing.assert_allclose(np.sort(np.abs(evt.imag)), [2.0, 2.0, 2.0, 2.0], atol=1e-6)


def test_zero_roll_rate_coupling_is_block_diagonal():
    pt = rigid_point()
    both = build_linear_model(pt, Effects(pitch_yaw_coupling=True), axes=("pitch", "yaw"))
    np.testing.assert_array_equal(both.block("A", axes="pitch"), build_linear_model(pt).A)
    assert not np.any(both.A[np.ix_(range(4), range(4, 8))])


def test_blocks_select_and_pandas_labels():
    modes = (BendingMode(40.0, 0.01, 1e3, (0.0, 40.0), (1.0, -1.0), (-0.05, -0.05)),)
    pt = rigid_point(bending=modes, slosh=(SloshMass(1e3, 15.0, 5.0, 0.02),))
    m = build_linear_model(pt, Effects(bending=True, slosh=True))
    assert m.block("A", "rigid", "bending").shape == (4, 2)
    assert m.block("A", "slosh", "rigid").shape == (2, 4)
    sub = m.select(states=("rigid",), inputs="control", outputs="rigid")
    assert sub.state_names == ("z", "z_dot", "theta", "theta_dot")
    frames = m.to_pandas()
    assert list(frames["A"].columns) == list(m.state_names)
    assert frames["A"].loc["theta_dot", "eta1"] == m.A[3, 4]
    assert set(frames["signals"]["group"]) >= {"rigid", "bending", "slosh", "wind", "aero"}


def test_save_npz_mat_and_grid(tmp_path):
    m = build_linear_model(rigid_point())
    paths = m.save(tmp_path, "p60")
    npz = np.load(paths["npz"])
    np.testing.assert_array_equal(npz["A"], m.A)
    mat = loadmat(paths["mat"])
    np.testing.assert_array_equal(mat["B"], m.B)
    assert [str(x[0]) for x in mat["state_names"].ravel()] == list(m.state_names)
    models = linearize_points([rigid_point(time_s=t) for t in (0.0, 5.0, 10.0)])
    grid = np.load(save_grid(models, tmp_path)["npz"])
    assert grid["A"].shape == (3, 4, 4)
    np.testing.assert_array_equal(grid["time_s"], [0.0, 5.0, 10.0])


def test_to_control_keeps_names_and_poles():
    m = build_linear_model(rigid_point())
    sys = m.to_control()
    assert list(sys.state_labels) == list(m.state_names)
    np.testing.assert_allclose(np.sort_complex(sys.poles()), np.sort_complex(m.poles()))


def test_errors_name_the_field_path():
    bad = rigid_point(slosh=(SloshMass(-1.0, 10.0, 5.0, 0.01),))
    with pytest.raises(ValueError, match=r"points\[1\]\.slosh\[0\]\.mass_kg: must be > 0"):
        good = rigid_point(slosh=(SloshMass(1.0, 10.0, 5.0, 0.01),))
        linearize_points([good, bad], Effects(slosh=True))
    with pytest.raises(ValueError, match=r"point\.engine: effect 'tail_wags_dog'"):
        build_linear_model(rigid_point(), Effects(tail_wags_dog=True))
    short = BendingMode(40.0, 0.01, 1e3, (0.0, 25.0), (1.0, 1.0), (0.0, 0.0))
    with pytest.raises(ValueError, match=r"point\.bending\[0\]\.station_m: table"):
        build_linear_model(rigid_point(bending=(short,)), Effects(bending=True))
    with pytest.raises(ValueError, match=r"point\.speed_m_s: must be > 0"):
        build_linear_model(dataclasses.replace(rigid_point(), speed_m_s=0.0))
    with pytest.raises(ValueError, match="pitch_yaw_coupling"):
        build_linear_model(rigid_point(), Effects(pitch_yaw_coupling=True))


def test_points_of_interest_default_every_5_s():
    """Reference 000 §3.4: one point of interest every 5 s of the trajectory."""
    t = np.linspace(0.0, 23.0, 100)
    np.testing.assert_allclose(points_of_interest(t), [0, 5, 10, 15, 20])
    np.testing.assert_allclose(points_of_interest(t, include_end=True), [0, 5, 10, 15, 20, 23])
    np.testing.assert_allclose(points_of_interest(t, times_s=[30, 7, -1, 7, 1]), [1, 7])
    with pytest.raises(ValueError, match="step_s"):
        points_of_interest(t, step_s=0.0)
