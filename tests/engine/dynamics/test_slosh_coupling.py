"""Slosh masses coupled to the rigid body (engine.dynamics.slosh_coupling) and the inclined
slosh of reference 001 §2 (engine.dynamics.slosh), against closed-form mechanics."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from engine.dynamics.slosh import TankState, surface_basis, window_rates
from engine.dynamics.slosh_coupling import coupled_rates
from engine.spec.sixdof import SloshTank

LATERAL = ca.DM([[0, 0], [1, 0], [0, 1]])


def _tank(m, arm, lam=(0.0, 0.0), lam_dot=(0.0, 0.0), w_s=0.0, basis=LATERAL):
    lam, lam_dot = ca.DM(lam), ca.DM(lam_dot)
    return TankState(ca.DM(m), ca.DM([arm, 0, 0]), basis, lam, lam_dot,
                     -(w_s**2) * lam, ca.DM(0))


def _rates(inertia, omega, moment, a_c, mass, tanks):
    out = coupled_rates(ca.DM(inertia), ca.DM(omega), ca.DM(moment), ca.DM(a_c), ca.DM(mass),
                        tanks)
    return (np.array(out.omega_dot).ravel(), [np.array(v).ravel() for v in out.lambda_dd],
            np.array(out.a0_sensed).ravel())


def test_a_free_slosh_mass_is_not_rigid_inertia():
    """Reference 000 §4.1 (the Lagrangian mass matrix [[M, 0, m], [0, I, m l], [m, m l, m]] in
    z, theta, s) and 001 §2: with an unrestrained slosh mass m at arm l, a pure pitch moment
    accelerates the vehicle as a body of inertia I - m l^2 M / (M - m) (eliminate s and z),
    not I: the mass does not turn with the tank. The old 6-DoF (full inertia, spring force
    only) gave M_y / I."""
    big_m, inertia, m, arm, moment = 1.0e4, 2.0e5, 300.0, 6.0, 1.0e4
    wd, lam_dd, _ = _rates([1e4, inertia, inertia], [0, 0, 0], [0, moment, 0], [0, 0, 0],
                           big_m, [_tank(m, arm)])
    i_eff = inertia - m * arm**2 * big_m / (big_m - m)
    assert wd[1] == pytest.approx(moment / i_eff, rel=1e-12)
    assert abs(wd[1] - moment / inertia) > 0.05 * moment / inertia  # 5.7 % here
    # the mass stays in inertial space: its lateral acceleration relative to the tank cancels
    # the tank's (z'' + l theta'' with z'' = m l theta'' / (M - m), the body x axis forward)
    tank_accel = -arm * wd[1] * (1 + m / (big_m - m))
    assert lam_dd[0][1] == pytest.approx(-tank_accel, rel=1e-12)


def test_two_body_slosh_frequency():
    """A slosh spring k = m w_s^2 between the mass m and the rest of the vehicle M - m (tank at
    the CG, no rotation): the relative coordinate oscillates at w^2 = k (1/m + 1/(M - m)) =
    w_s^2 M / (M - m) (two-body oscillator)."""
    big_m, m, w_s, lam = 5.0e3, 500.0, 3.0, 0.01
    _, lam_dd, _ = _rates([1e3, 1e4, 1e4], [0, 0, 0], [0, 0, 0], [0, 0, 0], big_m,
                          [_tank(m, 0.0, (0.0, lam), w_s=w_s)])
    assert lam_dd[0][1] == pytest.approx(-(w_s**2) * big_m / (big_m - m) * lam, rel=1e-12)


def test_centripetal_lambda_thetadot_squared_term():
    """Reference 001 eq. (1): lambda'' + 2 zeta w lambda' + w^2 lambda = lambda theta'^2 + ...;
    with a pitch rate theta' and no spring, a displaced mass (tank at the CG, vehicle much
    heavier) accelerates outward at lambda theta'^2."""
    q, lam = 0.3, 0.02
    _, lam_dd, _ = _rates([1e9, 1e9, 1e9], [0, q, 0], [0, 0, 0], [0, 0, 0], 1e9,
                          [_tank(1.0, 0.0, (0.0, lam))])
    assert lam_dd[0][1] == pytest.approx(lam * q**2, rel=1e-8)


def test_inclined_slosh_is_driven_only_by_transients_along_the_surface():
    """Reference 001 eqs. (3)-(4): the free surface is normal to the smooth (averaged) sensed
    acceleration, so a steady acceleration tilted off the body axis (here by a normal force,
    8 deg) drives no inclined slosh, while the vertical model, driven by the body-lateral
    acceleration, swings; a transient along the surface drives it by its tangential part."""
    a_s = np.array([20.0, 0.0, 20.0 * np.tan(np.radians(8.0))])
    basis = surface_basis(ca.DM(a_s))
    n = a_s / np.linalg.norm(a_s)
    # t_i lie in the surface (to the 1e-6 m/s^2 that keeps the normal defined in free flight)
    assert np.allclose(np.array(basis).T @ n, 0.0, atol=1e-7)
    assert np.allclose(np.array(basis.T @ basis), np.eye(2), atol=1e-12)
    heavy = dict(inertia=[1e9, 1e9, 1e9], omega=[0, 0, 0], moment=[0, 0, 0], mass=1e9)
    _, incl, _ = _rates(a_c=a_s, tanks=[_tank(1.0, 0.0, basis=basis)], **heavy)
    _, vert, _ = _rates(a_c=a_s, tanks=[_tank(1.0, 0.0)], **heavy)
    assert np.abs(incl[0]).max() < 1e-6
    assert vert[0][1] == pytest.approx(-a_s[2], rel=1e-8)
    gust = np.array([0.0, 0.0, 1.5])
    _, incl, _ = _rates(a_c=a_s + gust, tanks=[_tank(1.0, 0.0, basis=basis)], **heavy)
    along = np.array(basis).T @ gust
    assert np.allclose(incl[0], -along, atol=1e-6)
    assert abs(along[1]) < abs(gust[2])  # the tangential part, not the body-lateral one


def test_averaging_window_keeps_the_moving_average_of_a_quadratic():
    """Reference 001 §2.1 orients the surface by the acceleration averaged over T = 300 ms.
    The window's state-space form (1 + sT/2 + s^2 T^2/12)^-1 keeps its first two moments, so
    for an input a(t) = t^2 its steady output is the moving average exactly,
    (1/T) int_{t-T}^t tau^2 dtau = t^2 - T t + T^2/3 (a first-order lag of time constant T
    lags a ramp by T, twice the window's T/2)."""
    tank = SloshTank(name="t", element="e", fill=[0, 1], mass_fraction=[0.1, 0.1],
                     station_m=[1, 1], frequency_1g_hz=[1, 1], damping=[0.01, 0.01],
                     model="inclined", surface_time_constant_s=0.3)
    win = tank.surface_time_constant_s
    s, sd, tt = ca.SX.sym("s", 3), ca.SX.sym("sd", 3), ca.SX.sym("t")
    d1, d2 = window_rates(tank, s, sd, ca.vertcat(tt**2, tt, 0))
    f = ca.Function("f", [tt, ca.vertcat(s, sd)], [ca.vertcat(d1, d2)])
    ode = {"t": tt, "x": ca.vertcat(s, sd), "ode": f(tt, ca.vertcat(s, sd))}
    sim = ca.integrator("w", "cvodes", ode, 0.0, 6.0, {"abstol": 1e-12, "reltol": 1e-12})
    xf = np.array(sim(x0=np.zeros(6))["xf"]).ravel()
    t = 6.0
    assert xf[0] == pytest.approx(t**2 - win * t + win**2 / 3, abs=1e-7)
    assert xf[1] == pytest.approx(t - win / 2, abs=1e-8)
