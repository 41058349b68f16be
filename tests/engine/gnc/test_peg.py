"""Powered Explicit Guidance (engine.gnc.peg): building blocks against independent methods.

The closed-loop, optimality and flat-Earth cases are in test_peg_closed_loop.py.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

from engine.environment.gravity import gravity_accel_np
from engine.environment.orbit import orbital_elements, state_from_elements
from engine.gnc.peg import PegConfig, peg_update
from engine.gnc.peg_predict import gravity_point_j2
from engine.gnc.peg_target import PegTarget, plane_normal, target_from_orbit
from engine.gnc.peg_vehicle import (
    PegStage,
    PegVehicle,
    guidance_margin,
    stage_burn_times,
    thrust_moments,
)
from engine.spec.environment import WGS84_J2 as J2
from engine.spec.environment import WGS84_MU as MU
from engine.spec.environment import WGS84_RE as RE

TWO_STAGES = [PegStage.from_isp(60e3, 320.0, 9000.0, propellant_kg=5000.0),
              PegStage.from_isp(25e3, 343.0, 3000.0, propellant_kg=2400.0)]


def _accel(vehicle: PegVehicle, t: float) -> float:
    """Thrust acceleration t seconds from now, stages back to back (rocket with constant
    thrust: a = F / (m0 - mdot t)), written directly from the stage data."""
    start = 0.0
    for k in range(vehicle.thrust_N.shape[1]):
        b = vehicle.burn_time_s[0, k]
        if t < start + b or k == vehicle.thrust_N.shape[1] - 1:
            m = vehicle.mass_kg[0, k] - vehicle.mass_flow_kg_s[0, k] * (t - start)
            return vehicle.thrust_N[0, k] / m
        start += b
    raise AssertionError("unreachable")


@pytest.mark.parametrize("horizon_s", [0.05, 40.0, 150.0, 261.6, 320.0, 500.0])
def test_thrust_moments_match_quadrature(horizon_s):
    """L, J and H (int a t^2) over two stages (UPFG thrust integrals, Jaggers AIAA 77-1051)
    against adaptive quadrature (scipy.integrate.quad) of the acceleration written directly
    from the rocket mass history; 0.05 s and 261.6 s (0.1 s into stage 2) use the series."""
    veh = PegVehicle.from_stages(TWO_STAGES)
    dv = -np.sum(veh.exhaust_velocity_m_s * np.log1p(-veh.burn_time_s / veh.tau_s))
    burn = stage_burn_times(veh, np.array([dv]))
    got = thrust_moments(veh, burn, np.array([[horizon_s]]))
    split = [veh.burn_time_s[0, 0]] if horizon_s > veh.burn_time_s[0, 0] else []
    for j, moment in enumerate(got):  # L, J, H
        ref = quad(lambda t, j=j: _accel(veh, t) * t**j, 0.0, horizon_s, points=split,
                   epsabs=0, epsrel=1e-12)[0]
        assert moment[0, 0] == pytest.approx(ref, rel=1e-9), j


def test_stage_burn_times_follow_the_rocket_equation():
    """Tsiolkovsky: sum of ve ln(m_start / m_end) over the burns equals the requested dv; the
    first stage burns to depletion before the second ignites; a dv beyond the propellant
    extends the last stage (negative margin)."""
    veh = PegVehicle.from_stages(TWO_STAGES)
    dv = np.array([1500.0, 4000.0, 9000.0])
    veh3 = PegVehicle.from_stages(TWO_STAGES, n=3)
    burn = stage_burn_times(veh3, dv)
    m0 = veh3.mass_kg
    m1 = m0 - veh3.mass_flow_kg_s * burn
    got = np.sum(veh3.exhaust_velocity_m_s * np.log(m0 / m1), axis=1)
    np.testing.assert_allclose(got, dv, rtol=1e-12)
    stage0 = veh.burn_time_s[0, 0]
    assert burn[0, 1] == 0.0 and burn[0, 0] < stage0
    assert burn[1, 0] == pytest.approx(stage0) and burn[1, 1] > 0
    margin = guidance_margin(veh3, burn.sum(axis=1))
    assert margin.depleted.tolist() == [False, False, True]
    assert margin.stage_index.tolist() == [0, 1, 1]


def test_guidance_margin_from_stage_data():
    """Margin (reference 001 sec. 14) = burn time and propellant left in the burning stage."""
    veh = PegVehicle.from_stages(TWO_STAGES)
    b0, b1 = veh.burn_time_s[0]
    margin = guidance_margin(veh, np.array([b0 + 0.25 * b1]))
    assert margin.stage_index[0] == 1
    assert margin.burn_time_s[0] == pytest.approx(0.75 * b1)
    assert margin.propellant_kg[0] == pytest.approx(0.75 * 2400.0)
    df = margin.to_pandas()
    assert list(df.columns) == ["stage_index", "burn_time_s", "propellant_kg"]
    assert df.attrs["units"]["propellant_kg"] == "kg"


def test_predictor_gravity_matches_engine_gravity():
    """The guidance's numpy central + J2 model against engine.environment.gravity."""
    rng = np.random.default_rng(3)
    r = rng.normal(size=(50, 3))
    r *= (RE + rng.uniform(100e3, 2000e3, 50))[:, None] / np.linalg.norm(r, axis=1)[:, None]
    ref = gravity_accel_np(r, MU, RE, J2, 0.0, 0.0, "j2")
    np.testing.assert_allclose(gravity_point_j2(r.T, MU, RE, J2).T, ref, rtol=1e-12)


def test_plane_normal_matches_orbital_elements_convention():
    """plane_normal(i, RAAN) is the angular-momentum direction of an orbit built by
    engine.environment.orbit.state_from_elements (Vallado COE2RV) with that i and RAAN."""
    for inc, raan in [(0.3, 1.1), (1.7, 4.0), (2.9, 0.2)]:
        r, v = state_from_elements(7.0e6, 0.01, inc, raan, 0.4, 1.0, MU)
        h = np.cross(np.asarray(r).ravel(), np.asarray(v).ravel())
        np.testing.assert_allclose(plane_normal(inc, raan), h / np.linalg.norm(h), atol=1e-12)


def _planes_through(r, inc):
    """Both unit normals (sin i cos p, sin i sin p, cos i) with n . r = 0, by root bracketing
    on a fine grid of p (brentq), independent of the closed form in engine.gnc.peg_target."""
    def f(p):
        return math.sin(inc) * (r[0] * math.cos(p) + r[1] * math.sin(p)) + math.cos(inc) * r[2]

    grid = np.linspace(0.0, 2 * math.pi, 721)
    roots = [brentq(f, a, b) for a, b in zip(grid[:-1], grid[1:], strict=True)
             if f(a) * f(b) < 0]
    return [np.array([math.sin(inc) * math.cos(p), math.sin(inc) * math.sin(p), math.cos(inc)])
            for p in roots]


def test_target_from_orbit_through_current_position():
    """RAAN None: of the two planes of the given inclination through r, the one whose normal
    is nearer r x v, for ascending and descending passes; RAAN given: plane_normal; speed at
    perigee from vis-viva."""
    lat = math.radians(30.0)
    r = (RE + 120e3) * np.array([math.cos(lat), 0.0, math.sin(lat)])
    inc = math.radians(97.4)
    for north in (1.0, -1.0):
        v = 2500.0 * np.array([0.0, 0.2, north])
        tgt = target_from_orbit(500e3, 500e3, 97.4, MU, RE, r, v)
        planes = _planes_through(r, inc)
        assert len(planes) == 2
        best = max(planes, key=lambda n, v=v: float(n @ np.cross(r, v)))
        np.testing.assert_allclose(tgt.normal_I, best, atol=1e-9)
        assert tgt.speed_m_s == pytest.approx(math.sqrt(MU / (RE + 500e3)))
    tgt = target_from_orbit(200e3, 500e3, 51.6, MU, RE, r, v, raan_deg=30.0)
    np.testing.assert_allclose(tgt.normal_I, plane_normal(math.radians(51.6), math.radians(30)))
    rp, ra = RE + 200e3, RE + 500e3
    assert tgt.speed_m_s == pytest.approx(math.sqrt(MU * 2 * ra / (rp * (rp + ra))))


def _fly_open_loop(sol, veh, r, v, h=0.05):
    """RK4 of the steering law of one update through the stages, J2 gravity from
    engine.environment.gravity, staging by a mass jump at each stage's burnout."""
    burn = stage_burn_times(veh, np.linalg.norm(sol.v_go_I, axis=1))[0]
    t = float(sol.t_s[0])
    for k, b in enumerate(burn):
        if b <= 0:
            continue
        thrust, mdot = veh.thrust_N[0, k], veh.mass_flow_kg_s[0, k]
        m = veh.mass_kg[0, k]
        n = max(1, int(math.ceil(b / h)))
        dt = b / n

        def f(tt, r_, v_, m_, thrust=thrust):
            a = gravity_accel_np(r_, MU, RE, J2, 0.0, 0.0, "j2") + thrust / m_ * sol.direction(tt)
            return v_, a

        for _ in range(n):
            k1 = f(t, r, v, m)
            k2 = f(t + dt / 2, r + dt / 2 * k1[0], v + dt / 2 * k1[1], m - mdot * dt / 2)
            k3 = f(t + dt / 2, r + dt / 2 * k2[0], v + dt / 2 * k2[1], m - mdot * dt / 2)
            k4 = f(t + dt, r + dt * k3[0], v + dt * k3[1], m - mdot * dt)
            r = r + dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
            v = v + dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
            m, t = m - mdot * dt, t + dt
    return r, v


def test_predicted_cutoff_state_matches_integration_two_stages():
    """The predictor (thrust and gravity integrals along the planned arc) against an RK4
    integration of the same steering law, two stages and J2: the cutoff state agrees to 1 m and
    1 mm/s (measured 1 mm) and the orbit flown open loop is the target one."""
    lat = math.radians(5.0)
    up = np.array([math.cos(lat), 0.0, math.sin(lat)])
    r = (RE + 90e3) * up[None, :]
    v = (1800.0 * (math.sin(math.radians(25)) * up + math.cos(math.radians(25))
                   * np.array([-math.sin(lat), 0.0, math.cos(lat)])))[None, :]
    veh = PegVehicle.from_stages(TWO_STAGES)
    tgt = target_from_orbit(300e3, 300e3, 97.0, MU, RE, r, v)
    sol = peg_update(r, v, 10.0, veh, tgt, PegConfig(tolerance_m_s=1e-6, tolerance_rel=0.0,
                                                     cold_start_iterations=200))
    assert sol.converged[0]
    r_f, v_f = _fly_open_loop(sol, veh, r, v)
    assert np.linalg.norm(r_f - sol.r_cutoff_I) < 1.0
    assert np.linalg.norm(v_f - sol.v_cutoff_I) < 1e-3
    el = orbital_elements(r_f[0], v_f[0], MU)
    assert float(el.rp) - RE == pytest.approx(300e3, abs=200.0)
    assert float(el.ra) - RE == pytest.approx(300e3, abs=200.0)
    assert math.degrees(float(el.i)) == pytest.approx(97.0, abs=1e-3)


def test_solution_outputs_and_steering_between_updates():
    """direction(t) = unit(lambda + lambda_dot (t - t_ref)), lambda_dot perpendicular to
    lambda (UPFG), thrust_dir_I the law at the update time, direction_rate its derivative
    (against a central difference); to_pandas has one row a sample."""
    r = (RE + 150e3) * np.array([[1.0, 0.0, 0.0], [0.999, 0.0, 0.0447]])
    v = np.array([[600.0, 1500.0, 2598.0], [500.0, 1550.0, 2550.0]])
    veh = PegVehicle.from_stages([PegStage.from_isp(30e3, 340.0, 3000.0, propellant_kg=2500.0)],
                                 n=2)
    tgt = target_from_orbit(250e3, 250e3, 60.0, MU, RE, r, v)
    sol = peg_update(r, v, 5.0, veh, tgt)
    np.testing.assert_allclose(np.sum(sol.lambda_I * sol.lambda_dot_I, axis=1), 0, atol=1e-15)
    np.testing.assert_allclose(sol.direction(5.0), sol.thrust_dir_I)
    later = sol.direction(25.0)
    manual = sol.lambda_I + sol.lambda_dot_I * (25.0 - sol.t_ref_s)[:, None]
    np.testing.assert_allclose(later, manual / np.linalg.norm(manual, axis=1)[:, None])
    step = 1e-3  # central difference of direction(t) against the analytic rate
    rate = (sol.direction(25.0 + step) - sol.direction(25.0 - step)) / (2 * step)
    np.testing.assert_allclose(sol.direction_rate(25.0), rate, rtol=1e-6, atol=1e-12)
    assert np.max(np.abs(rate)) > 1e-4
    df = sol.to_pandas()
    assert len(df) == 2 and df.attrs["units"]["t_go_s"] == "s"
    assert not sol.cutoff.any() and np.all(sol.t_cutoff_s == sol.t_s + sol.t_go_s)


def test_bad_inputs_name_the_field():
    """Errors carry the field path (project rule)."""
    r = np.array([[RE + 150e3, 0.0, 0.0]])
    v = np.array([[0.0, 3000.0, 600.0]])
    veh = PegVehicle.from_stages([PegStage.from_isp(30e3, 340.0, 3000.0, propellant_kg=2500.0)])
    low = PegTarget(RE - 1e3, 7800.0, 0.0, [0.0, 0.0, 1.0])
    with pytest.raises(ValueError, match=r"^target\.radius_m: must be > planet radius"):
        peg_update(r, v, 0.0, veh, low)
    tgt = PegTarget(RE + 300e3, 7700.0, 0.0, [0.0, 0.0, 1.0])
    with pytest.raises(ValueError, match=r"^r_I: must have shape \(N, 3\)"):
        peg_update(r[0], v, 0.0, veh, tgt)
    with pytest.raises(ValueError, match=r"^vehicle: batch size 1 differs"):
        peg_update(np.vstack([r, r]), np.vstack([v, v]), 0.0, veh, tgt)
    cases = [
        (lambda: PegTarget(RE, 7700.0, 0.0, [0.0, 0.0, 2.0]), r"^target\.normal_I: must be a unit"),
        (lambda: PegTarget(RE, -1.0, 0.0, [0.0, 0.0, 1.0]), r"^target\.speed_m_s: must be > 0"),
        (lambda: PegTarget(RE, 7.7e3, 0.0, [0, 0, 1.0], "apogee"), r"^target\.cutoff: must be"),
        (lambda: PegVehicle.from_stages([PegStage(0.0, 3000.0, 1000.0, 10.0)]),
         r"^vehicle\.stages\[0\]\.thrust_N: must be > 0"),
        (lambda: PegVehicle.from_stages([PegStage(3e4, 3000.0, 1000.0, 200.0)]),
         r"^vehicle\.stages\[0\]\.burn_time_s: must be < mass_kg"),
        (lambda: PegConfig(nodes=2), r"^config\.nodes: must be in"),
        (lambda: target_from_orbit(500e3, 400e3, 97.0, MU, RE, r[0], v[0]),
         r"^target\.apogee_alt_m: must be >= perigee_alt_m"),
        (lambda: PegStage.from_isp(3e4, 340.0, 3000.0), r"^stage: give exactly one of"),
    ]
    for build, message in cases:
        with pytest.raises(ValueError, match=message):
            build()


def test_a_low_thrust_circularization_converges_from_a_cold_start():
    """A 120 N kick stage (205 kg, Isp 320 s) at the apoapsis of a 250 x 500 km orbit,
    targeted at the 500 km circle: the burn lasts about two minutes, over which gravity alone
    would add 1000 m/s, all but cancelled by the orbit's turning. The frozen-gravity cold
    start diverged here (|v_go| 4.5e6 m/s after 60 passes); the coasting one converges, and
    the velocity to gain is the Hohmann second impulse sqrt(mu/r_a) - v_a (vis-viva) to
    within the finite burn's loss (an arc of 8 deg begun at the apoapsis and ended at its
    radius: 1.2 %)."""
    rp, ra = RE + 250e3, RE + 500e3
    a, e = 0.5 * (rp + ra), (ra - rp) / (ra + rp)
    r, v = (np.array(c, float).ravel() for c in state_from_elements(
        a, e, math.radians(97.4), 0.3, 0.2, math.pi, MU))
    veh = PegVehicle.from_stages([PegStage.from_isp(120.0, 320.0, 205.0, propellant_kg=15.0)])
    tgt = PegTarget(ra, math.sqrt(MU / ra), 0.0, np.cross(r, v) / np.linalg.norm(np.cross(r, v)))
    sol = peg_update(r[None], v[None], 0.0, veh, tgt, PegConfig(gravity=lambda x: (
        -MU * x / np.linalg.norm(x, axis=1, keepdims=True) ** 3)))
    hohmann = math.sqrt(MU / ra) - math.sqrt(MU * (2 / ra - 1 / a))
    assert sol.converged[0]
    assert np.linalg.norm(sol.v_go_I[0]) == pytest.approx(hohmann, rel=0.02)
    assert 100.0 < sol.t_go_s[0] < 160.0
