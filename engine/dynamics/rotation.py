"""Rotational kinematics and dynamics: quaternion q_BI and Euler's equations.

q_BI = [w, x, y, z] (scalar first) is the attitude of the body frame B relative to I; its
direction cosine matrix C_BI takes I components into B (v_B = C_BI v_I). With omega_B the body
rates, the kinematics are q_BI' = -1/2 [0, omega_B] (x) q_BI (Hamilton product).

Euler's equations for a body of time-varying inertia with jet damping (Thomson, "Introduction
to Space Dynamics", 1961, ch. 8; Ellis & McArthur, "Applicability of Euler's dynamical
equations to rocket motion", ARS J. 29, 1959):

    I omega' = M - omega x (I omega) - I' omega - mdot l_e^2 omega_perp

with I' the rate of change of the inertia as propellant burns, mdot >= 0 the mass flow and
l_e the distance from the CG to the nozzle exit (the transverse rates omega_perp = (0, q, r)).
"""

from __future__ import annotations

import casadi as ca


def quat_mul(a, b):
    """Hamilton product a (x) b of scalar-first quaternions."""
    aw, av = a[0], a[1:4]
    bw, bv = b[0], b[1:4]
    return ca.vertcat(aw * bw - ca.dot(av, bv), aw * bv + bw * av + ca.cross(av, bv))


def dcm_from_quat(q):
    """C_BI of q_BI (v_B = C_BI v_I): the rotation matrix of q_BI, which is the conjugate of
    q_IB (v_I = C_IB v_B). q need not be exactly unit (it is normalized)."""
    q = q / ca.norm_2(q)
    w, x, y, z = q[0], q[1], q[2], q[3]
    return ca.vertcat(
        ca.horzcat(1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)),
        ca.horzcat(2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)),
        ca.horzcat(2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)),
    )


def quat_rate(q_bi, omega_b):
    """q_BI' from the body rates."""
    return -0.5 * quat_mul(ca.vertcat(0, omega_b), q_bi)


def euler_rates(inertia_diag, omega, moment, inertia_rate_diag=None, jet=None):
    """omega' for principal inertias (Ixx, Iyy, Izz), external moment M (body).

    ``inertia_rate_diag``: I' (principal); ``jet``: mdot * l_e^2 (kg m^2/s) for jet damping.
    """
    i_omega = inertia_diag * omega
    rhs = moment - ca.cross(omega, i_omega)
    if inertia_rate_diag is not None:
        rhs = rhs - inertia_rate_diag * omega
    if jet is not None:
        rhs = rhs - jet * ca.vertcat(0, omega[1], omega[2])
    return rhs / inertia_diag


def small_angle_error(c_bi, c_ri):
    """phi (body axes): the small rotation of the body that reaches the reference frame R.

    C_IR = C_IB exp([phi x]) gives C_BR = C_BI C_IR = I + [phi x] to first order.
    """
    c_br = c_bi @ c_ri.T
    m = 0.5 * (c_br - c_br.T)
    return ca.vertcat(m[2, 1], m[0, 2], m[1, 0])
