"""Jacobian linearization of the 6-DoF model: against finite differences of the same rhs, and
against the analytic model of reference 000 equations (1)-(9) on a rigid vehicle."""

from __future__ import annotations

import numpy as np
import pytest
from lin_cases import trajectory

from engine.dynamics.sixdof import sixdof_layout
from engine.linearization import Effects, build_linear_model
from engine.linearization.from_trajectory import PointBuilder, poi_indices
from engine.linearization.jacobian import JacobianLinearizer, coordinate_map, finite_difference
from engine.linearization.trajectory import reference_command


def test_casadi_jacobian_equals_central_differences():
    """DESIGN.md 'Agreement across methods: CasADi Jacobians vs finite differences': df/dx and
    df/du of the 6-DoF rhs (slosh, bending, actuator, tail-wags-dog on) at a trajectory
    sample agree with central differences (step 1e-6 scaled by |x_j|) to 1e-5 of the column
    scale; a truncation error O(h^2 f''') and round-off O(eps f / h) sit far below that."""
    tr = trajectory()
    jl = JacobianLinearizer(tr)
    k = poi_indices(tr)[4]
    _, jx, ju = jl.jacobians(k)
    u = reference_command(tr, k)
    f = jl.function(int(tr.phase[k]))
    fx = f.slice("f", [0, 1, 2, 3], [0])
    dx, du = finite_difference(fx, tr.time_s[k], tr.x[k], u, tr.p_at(k))
    for exact, approx in ((jx, dx), (ju, du)):
        scale = np.maximum(np.abs(exact).max(axis=0), 1.0)
        assert np.all(np.abs(exact - approx) <= 1e-5 * scale + 1e-7)
    assert np.abs(jx).max() > 1.0  # not a trivially zero Jacobian


@pytest.mark.parametrize("position", [2, 4, 7])
def test_rigid_jacobian_model_equals_the_analytic_equations(position):
    """Issue 7: the analytic and Jacobian models agree at the points (rigid vehicle, no wind,
    matching coordinates). 6-DoF with slosh, bending, actuator, tail-wags-dog and dI/dt off;
    analytic with jet damping on and the l_CP theta'/V term off (the 6-DoF normal force acts
    at the CG velocity; its C_mq damping is ``pitch_damping_n_m_s``).

    The reference roll rate p (~1e-4 rad/s) couples the planes through Euler's equations,
    I_yy q' = -(I_xx - I_zz) p r (Thomson, "Introduction to Space Dynamics", ch. 5), checked
    against the formula, and, with the reference pitch rate of the pitch-over, through the
    attitude kinematics (entries of order of the body rate |omega_ref|); the analytic model
    has these only with ``pitch_yaw_coupling``, so the cross-plane blocks are bounded by
    1.1 |omega_ref| and then removed. The in-plane blocks must agree to ``tol`` of the
    largest entry. The analytic model is linear about a reference flown at small angles: it
    neglects, and the Jacobian keeps, the terms of second order in the reference angle of
    attack, sideslip and deflection (T cos(delta_ref), the axial and normal forces resolved
    through cos(alpha_ref): 1 - cos of the largest relative, large only in the pitch-over,
    where the kick turns the axis ahead of the velocity), the gravity gradient (mu/r^3 =
    1.5e-6 s^-2 in z''/z, 1e-7 relative) and Earth rotation in the air velocity: ``tol`` is
    the first plus 2e-6 for the others."""
    tr = trajectory(rigid=True)
    k = poi_indices(tr)[position]
    at = int(np.argmin(np.abs(tr.result.time_s - tr.time_s[k])))
    angles = [abs(float(tr.result.channel(c)[at])) for c in ("alpha_deg", "beta_deg")]
    angle = max(np.deg2rad(max(angles)), float(np.abs(reference_command(tr, k)[:2]).max()))
    tol = (1.0 - np.cos(angle)) + 2e-6
    pt = PointBuilder(tr).point(k)
    eff = Effects(jet_damping=True, aero_damping=False)
    m = build_linear_model(pt, eff, ("pitch", "yaw"))
    mj = JacobianLinearizer(tr).model(k, m, [], pt.mass_kg)
    th, thd = m.index("state", "theta"), m.index("state", "theta_dot")
    psd = m.index("state", "psi_dot")
    p, ixx, iyy = pt.roll_rate_rad_s, pt.roll_inertia_kg_m2, pt.pitch_inertia_kg_m2
    gyro = -(ixx - iyy) * p / iyy  # I_zz = I_yy
    assert mj.A[thd, psd] == pytest.approx(gyro, rel=1e-6, abs=1e-12)
    assert mj.A[psd, thd] == pytest.approx(-gyro, rel=1e-6, abs=1e-12)
    aj = mj.A.copy()
    pitch = np.array([sg.axis == "pitch" for sg in m.states])
    cross = np.outer(pitch, ~pitch) | np.outer(~pitch, pitch)
    omega_ref = np.linalg.norm(tr.x[k][sixdof_layout(tr.scenario).omega])
    assert np.abs(aj[cross]).max() <= 1.1 * omega_ref + 1e-9
    aj[cross] = 0.0
    assert np.abs(m.A - aj).max() <= tol * np.abs(m.A).max()
    assert np.abs(m.B - mj.B).max() <= tol * np.abs(m.B).max()
    # term by term on the pitch block, eq. (6): the destabilizing N_z l_CP / I_yy entry
    assert mj.A[thd, th] == pytest.approx(m.A[thd, th], rel=tol)
    n_z, l_cp = pt.normal_force_slope_n_per_rad, pt.cp_lever_arm_m
    assert m.A[thd, th] == pytest.approx(n_z * l_cp / pt.pitch_inertia_kg_m2, rel=1e-12)


def test_coordinate_map_is_a_left_inverse_with_flexible_states():
    """T L = I (checked inside coordinate_map) on every state group, and the slosh columns of
    L keep the rigid-frame z unchanged while moving the composite CG by m_j/M."""
    tr = trajectory()
    k = poi_indices(tr)[3]
    pt = PointBuilder(tr).point(k)
    from engine.linearization.from_trajectory import effects_for

    m = build_linear_model(pt, effects_for(tr.scenario), ("pitch", "yaw"))
    masses = [s.mass_kg for s in pt.slosh]
    cm = coordinate_map(m, tr.scenario, tr.x[k], masses, pt.mass_kg)
    assert np.allclose(cm.T @ cm.L, np.eye(len(m.states)), atol=1e-12)
    j = m.index("state", "slosh1")
    assert np.linalg.norm(cm.L[0:3, j]) == pytest.approx(masses[0] / pt.mass_kg, rel=1e-12)
