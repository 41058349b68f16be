"""Rotation block: a torque-free rigid body conserves angular momentum and energy."""

from __future__ import annotations

import casadi as ca
import numpy as np
from sixdof_builders import rk4

from engine.dynamics.rotation import dcm_from_quat, euler_rates, quat_rate
from engine.gnc.navigation.rotations import dcm_to_quat


def _torque_free(inertia):
    q, w = ca.SX.sym("q", 4), ca.SX.sym("w", 3)
    xdot = ca.vertcat(quat_rate(q, w), euler_rates(ca.DM(inertia), w, ca.DM.zeros(3)))
    f = ca.Function("f", [q, w], [xdot])
    c = ca.Function("c", [q], [dcm_from_quat(q)])
    return (lambda t, x, u: np.array(f(x[:4], x[4:])).ravel()), c


def test_torque_free_body_conserves_momentum_and_energy():
    """Euler's equations without torque (Goldstein, "Classical Mechanics", §5.5): the
    inertial angular momentum C_IB I w and the energy w.I w / 2 are constant. A tumbling
    asymmetric body (rates near the intermediate axis, which is unstable) over 20 s."""
    inertia = np.array([1200.0, 9000.0, 9500.0])
    f, dcm = _torque_free(inertia)
    x0 = np.concatenate([[1.0, 0, 0, 0], [0.05, 0.6, 0.02]])
    _, xs = rk4(f, 0.0, x0, 1e-3, 20000)

    def momentum(x):
        c_bi = np.array(dcm(x[:4]))
        return c_bi.T @ (inertia * x[4:])

    h0, e0 = momentum(xs[0]), 0.5 * xs[0, 4:] @ (inertia * xs[0, 4:])
    for x in xs[::1000]:
        assert np.linalg.norm(momentum(x) - h0) <= 1e-9 * np.linalg.norm(h0)
        e = 0.5 * x[4:] @ (inertia * x[4:])
        assert abs(e - e0) <= 1e-9 * e0
    assert np.ptp(xs[:, 5]) > 0.1  # it really tumbles: the rates are far from constant


def test_quaternion_convention():
    """q_BI and C_BI agree: a rotation about body z by +a moves the body x axis toward +y of
    I; the DCM -> quaternion inversion (Shepperd 1978) returns the quaternion."""
    a = 0.3
    q = np.array([np.cos(a / 2), 0, 0, -np.sin(a / 2)])  # q_BI = conj(q_IB)
    c = np.array(ca.DM(dcm_from_quat(ca.DM(q))))
    assert np.allclose(c.T @ [1, 0, 0], [np.cos(a), np.sin(a), 0], atol=1e-15)
    assert np.allclose(dcm_to_quat(c), q, atol=1e-15)
