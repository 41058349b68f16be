"""Powered Explicit Guidance in closed loop: orbit accuracy, batching, optimality, margin.

The simulator below is written for these tests: a point mass in vacuum, state r_I (N, 3) [m],
v_I (N, 3) [m/s] (inertial, Earth-centred), mass (N,) [kg]; J2 gravity from
engine.environment.gravity (or a given field); constant thrust along the commanded direction;
RK4 at 0.1 s; guidance at 1 Hz, the thrust cut at the exact cutoff time the guidance gives.
The orbit achieved is the osculating two-body orbit at cutoff (engine.environment.orbit), the
quantity PEG targets.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import fsolve, minimize

from engine.environment.gravity import gravity_accel_np
from engine.environment.orbit import orbital_elements
from engine.gnc.peg import PegConfig, peg_update
from engine.gnc.peg_target import PegTarget, target_from_orbit
from engine.gnc.peg_vehicle import G0_M_S2, PegStage, PegVehicle
from engine.spec.environment import WGS84_J2 as J2
from engine.spec.environment import WGS84_MU as MU
from engine.spec.environment import WGS84_RE as RE

ISP_S, THRUST_N, MASS_KG, PROPELLANT_KG = 343.0, 25e3, 3000.0, 2800.0


def j2_gravity(r: np.ndarray) -> np.ndarray:
    return gravity_accel_np(r, MU, RE, J2, 0.0, 0.0, "j2")


def rk4_burn(r, v, m, t, hh, thrust, mdot, direction, gravity):
    """One RK4 step of length hh (N,) of the powered point mass; direction(t (N,)) -> (N, 3)."""
    def f(tt, r_, v_, m_):
        return v_, gravity(r_) + (thrust / m_)[:, None] * direction(tt)

    H = hh[:, None]
    k1 = f(t, r, v, m)
    k2 = f(t + hh / 2, r + H / 2 * k1[0], v + H / 2 * k1[1], m - mdot * hh / 2)
    k3 = f(t + hh / 2, r + H / 2 * k2[0], v + H / 2 * k2[1], m - mdot * hh / 2)
    k4 = f(t + hh, r + H * k3[0], v + H * k3[1], m - mdot * hh)
    r = r + H / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
    v = v + H / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
    return r, v, m - mdot * hh


@dataclass
class Flight:
    r: np.ndarray  # at cutoff (N, 3) [m]
    v: np.ndarray  # at cutoff (N, 3) [m/s]
    propellant_kg: np.ndarray  # left at cutoff (N,)
    t_cutoff_s: np.ndarray
    solutions: list
    vehicles: list


def fly(r, v, target, thrust=THRUST_N, isp=ISP_S, mass=MASS_KG, propellant=PROPELLANT_KG,
        config=None, gravity=j2_gravity, h=0.1, dt_guidance=1.0, t_max=1500.0) -> Flight:
    """Closed loop of a batch of upper stages under PEG (module docstring)."""
    n = r.shape[0]
    thrust, ve = np.broadcast_to(thrust, (n,)) * 1.0, np.broadcast_to(isp * G0_M_S2, (n,))
    m = np.broadcast_to(mass, (n,)) * 1.0
    prop = np.broadcast_to(propellant, (n,)) * 1.0
    mdot = thrust / ve
    t, t_cut, sol = 0.0, np.full(n, np.inf), None
    solutions, vehicles = [], []
    while np.any(t_cut - t > 1e-9) and t < t_max:
        veh = PegVehicle.from_stages([PegStage(thrust, ve, m, np.maximum(prop, 0.0) / mdot)], n)
        sol = peg_update(r, v, t, veh, target, config, dt_guidance, sol)
        solutions.append(sol)
        vehicles.append(veh)
        t_cut = np.where(sol.cutoff & np.isinf(t_cut), sol.t_cutoff_s, t_cut)
        for _ in range(int(round(dt_guidance / h))):
            hh = np.clip(t_cut - t, 0.0, h)
            if not np.any(hh > 0):
                break
            r, v, m_new = rk4_burn(r, v, m, t, hh, thrust, mdot, sol.direction, gravity)
            prop, m, t = prop - (m - m_new), m_new, t + h
    return Flight(r, v, prop, t_cut, solutions, vehicles)


def initial_state(n=1, alt=120e3, speed=2500.0, fpa_deg=15.0, lat_deg=5.0, az_deg=-7.0):
    """After first-stage burnout: altitude [m], inertial speed [m/s], fpa, heading (azimuth
    from north) at latitude lat_deg on the x-z plane of I."""
    lat, az, fpa = (math.radians(x) for x in (lat_deg, az_deg, fpa_deg))
    up = np.array([math.cos(lat), 0.0, math.sin(lat)])
    north, east = np.array([-math.sin(lat), 0.0, math.cos(lat)]), np.array([0.0, 1.0, 0.0])
    heading = math.cos(az) * north + math.sin(az) * east
    r = (RE + alt) * up
    v = speed * (math.sin(fpa) * up + math.cos(fpa) * heading)
    return np.tile(r, (n, 1)), np.tile(v, (n, 1))


def achieved(flight: Flight) -> np.ndarray:
    """(perigee alt [m], apogee alt [m], inclination [deg]) per sample."""
    rows = []
    for r, v in zip(flight.r, flight.v, strict=True):
        el = orbital_elements(r, v, MU)
        rows.append((float(el.rp) - RE, float(el.ra) - RE, math.degrees(float(el.i))))
    return np.array(rows)


def assert_orbit(flight, perigee_m, apogee_m, inc_deg):
    got = achieved(flight)
    np.testing.assert_array_less(np.abs(got[:, 0] - perigee_m), 2e3)
    np.testing.assert_array_less(np.abs(got[:, 1] - apogee_m), 2e3)
    np.testing.assert_array_less(np.abs(got[:, 2] - inc_deg), 0.02)
    assert np.all(flight.propellant_kg > 0) and np.all(np.isfinite(flight.t_cutoff_s))


@pytest.mark.parametrize("perigee_m, apogee_m", [(500e3, 500e3), (200e3, 500e3)])
def test_closed_loop_reaches_target_orbit(perigee_m, apogee_m):
    """Upper stage from a state after first-stage burnout (120 km, 2.5 km/s, fpa 15 deg; 25 kN,
    Isp 343 s, 3 t) to (a) a 500 km circular orbit at 97.4 deg and (b) 200 x 500 km (insertion
    at perigee): perigee and apogee within 2 km and inclination within 0.02 deg (Vallado's
    RV2COE in engine.environment.orbit as the yardstick)."""
    r, v = initial_state()
    target = target_from_orbit(perigee_m, apogee_m, 97.4, MU, RE, r, v)
    flight = fly(r, v, target)
    assert_orbit(flight, perigee_m, apogee_m, 97.4)
    assert all(s.converged.all() for s in flight.solutions[-20:])


def dispersed(n=20, seed=7):
    rng = np.random.default_rng(np.random.SeedSequence(seed))
    rows = [initial_state(1, 120e3 + rng.normal(0, 3e3), 2500 + rng.normal(0, 30),
                          15 + rng.normal(0, 0.5), 5 + rng.normal(0, 0.2),
                          -7 + rng.normal(0, 0.3)) for _ in range(n)]
    thrust = THRUST_N * (1 + rng.normal(0, 0.03, n))
    return np.vstack([a for a, _ in rows]), np.vstack([b for _, b in rows]), thrust


def test_batch_of_dispersed_samples_matches_single_runs():
    """N = 20 dispersed initial states and thrusts, guided in one vectorized call per step to
    one target plane (so every sample also corrects its plane): every sample within the bounds,
    and samples 0, 9 and 19 flown alone give the batched result to 1e-9."""
    r, v, thrust = dispersed()
    nominal_r, nominal_v = initial_state()
    plane = target_from_orbit(200e3, 500e3, 97.4, MU, RE, nominal_r, nominal_v)
    target = PegTarget(plane.radius_m, plane.speed_m_s, plane.fpa_rad, plane.normal_I[0])
    flight = fly(r, v, target, thrust=thrust)
    assert_orbit(flight, 200e3, 500e3, 97.4)
    for k in (0, 9, 19):
        alone = fly(r[k:k + 1], v[k:k + 1], target, thrust=thrust[k:k + 1])
        np.testing.assert_allclose(alone.r[0], flight.r[k], rtol=1e-9, atol=0)
        np.testing.assert_allclose(alone.v[0], flight.v[k], rtol=1e-9, atol=0)
        assert alone.t_cutoff_s[0] == pytest.approx(flight.t_cutoff_s[k], rel=1e-12)


def _open_loop_final(params, r0, v0, steps, basis):
    """Fly unit(a + b t) for T, a = e0 + p0 e1 + p1 e2, b = p[2:5] / 1e3, T = 100 p[5], with the
    simulator of these tests (same RK4 step function), one row of params per sample."""
    e0, e1, e2 = basis
    a = e0 + params[:, :1] * e1 + params[:, 1:2] * e2
    b = params[:, 2:5] * 1e-3
    burn = params[:, 5] * 100.0
    n = params.shape[0]
    r, v, m = np.tile(r0, (n, 1)), np.tile(v0, (n, 1)), np.full(n, MASS_KG)
    thrust = np.full(n, THRUST_N)
    mdot = thrust / (ISP_S * G0_M_S2)

    def direction(tt):
        d = a + b * tt[:, None]
        return d / np.linalg.norm(d, axis=1)[:, None]

    hh, t = burn / steps, np.zeros(n)
    for _ in range(steps):
        r, v, m = rk4_burn(r, v, m, t, hh, thrust, mdot, direction, j2_gravity)
        t = t + hh
    return r, v


def direct_optimum(r0, v0, target, steps):
    """Minimum burn time over linear-tangent laws unit(a + b t) (6 parameters with T), by
    SLSQP (scipy) with the terminal radius, speed, fpa and plane as equality constraints and
    forward-difference Jacobians from one batched simulation; started from an ad-hoc guess
    (20 deg above the target-plane horizontal, -0.1 deg/s, rocket-equation time), not from PEG.
    """
    up = r0[0] / np.linalg.norm(r0[0])
    n_hat = np.asarray(target.normal_I, float).ravel()
    horizontal = np.cross(n_hat, up)
    e0 = math.cos(math.radians(20)) * horizontal + math.sin(math.radians(20)) * up
    e1 = np.cross(e0, n_hat)
    e1 /= np.linalg.norm(e1)
    basis = (e0, e1, np.cross(e0, e1))
    dv = 1.1 * np.linalg.norm(target.speed_m_s * horizontal - v0[0])
    ve = ISP_S * G0_M_S2
    burn0 = MASS_KG * ve / THRUST_N * (1 - math.exp(-dv / ve))
    p0 = np.concatenate([[0.0, 0.0], -math.radians(0.1) * up * 1e3, [burn0 / 100.0]])
    cache = {}

    def constraints(p):
        key = p.tobytes()
        if key not in cache:
            ps = np.tile(p, (7, 1))
            ps[1:] += 1e-7 * np.eye(6)
            r, v = _open_loop_final(ps, r0, v0, steps, basis)
            radius, speed = np.linalg.norm(r, axis=1), np.linalg.norm(v, axis=1)
            c = np.stack([(radius - target.radius_m) / 1e3, speed - target.speed_m_s,
                          np.sum(r * v, axis=1) / radius, r @ n_hat / 1e3, v @ n_hat], axis=1)
            cache[key] = (c[0], (c[1:] - c[0]).T / 1e-7)
        return cache[key]

    res = minimize(lambda p: p[5], p0, jac=lambda p: np.eye(6)[5], method="SLSQP",
                   constraints=[{"type": "eq", "fun": lambda p: constraints(p)[0],
                                 "jac": lambda p: constraints(p)[1]}],
                   options={"maxiter": 8, "ftol": 1e-9})
    feasible = np.max(np.abs(constraints(res.x)[0])) < 1e-3
    return res.x[5] * 100.0, feasible


def test_burn_time_is_optimal_against_direct_optimization():
    """The 200 x 500 km transfer solved as a direct optimization (SLSQP over linear-tangent
    laws, in the same simulator's RK4 step at 0.2 s) needs the burn time PEG flies, to 0.5 %.

    (In the lofted 500 km circular case, thrust/weight 0.85 at ignition, UPFG's restricted
    family, lambda_dot perpendicular to lambda and t_lambda = J / L, flies about 0.6 % longer
    than this optimum; that case is not asserted here.)"""
    r, v = initial_state()
    target = target_from_orbit(200e3, 500e3, 97.4, MU, RE, r, v)
    peg_burn = fly(r, v, target).t_cutoff_s[0]
    best, feasible = direct_optimum(r, v, target, steps=int(round(peg_burn / 0.2)))
    assert feasible
    assert abs(peg_burn - best) / best < 0.005, (peg_burn, best)


def _flat_earth_optimum(thrust, mass, ve, h0, state0, hf, speed_f):
    """Bryson & Ho, Applied Optimal Control (1975), sec. 2.7: over a flat Earth in uniform
    gravity, the minimum-time steering to an altitude and horizontal speed (downrange free) is
    tan(theta) = A - B t for any thrust-acceleration history. (A, B, T) by shooting."""
    mdot = thrust / ve

    def miss(p):
        a_, b_, burn = p

        def rhs(t, s):
            th = math.atan(a_ - b_ * t)
            acc = thrust / (mass - mdot * t)
            return [s[2], s[3], acc * math.cos(th), acc * math.sin(th) - G0_M_S2]

        s = solve_ivp(rhs, [0, burn], [0.0, h0, *state0], rtol=1e-11, atol=1e-9).y[:, -1]
        return [(s[1] - hf) / 1e3, s[2] - speed_f, s[3]]

    return fsolve(miss, [0.8, 0.01, 90.0], xtol=1e-12)


def test_flat_earth_steering_is_the_linear_tangent_optimum():
    """Flat-Earth, uniform-gravity limit (planet radius 1e10 m, g = 9.80665 m/s^2 down, both in
    the guidance and in the simulator): 100 km, 1500 m/s downrange and 200 m/s up to 120 km at
    4000 m/s horizontal, thrust/weight 2. PEG's burn time is the Bryson & Ho optimum to 1e-4 and
    the flown tan(theta) follows the optimal straight line in time.

    Tolerance: UPFG's law unit(lambda + lambda_dot (t - t_lambda)) with lambda_dot
    perpendicular to lambda gives tan(theta) = (tan a + k s) / (1 - tan a k s) (a the angle of
    lambda above the horizontal, k = |lambda_dot|, s = t - t_lambda), linear only to first
    order: it departs from a line by about |tan a| (1 + tan^2 a) (k T / 2)^2, which is the
    bound used (times 1.5), computed from the first update."""
    big_r = 1e10

    def uniform(r):
        return np.tile([0.0, -G0_M_S2, 0.0], (r.shape[0], 1))

    cfg = PegConfig(gravity=uniform, equatorial_radius_m=big_r - 1e4)
    r = np.array([[0.0, big_r + 100e3, 0.0]])
    v = np.array([[-1500.0, 200.0, 0.0]])  # downrange is -x: n x r_hat = z x y
    target = PegTarget(big_r + 120e3, 4000.0, 0.0, [0.0, 0.0, 1.0])
    flight = fly(r, v, target, thrust=60e3, propellant=2500.0, config=cfg, gravity=uniform)
    a_opt, b_opt, burn_opt = _flat_earth_optimum(60e3, MASS_KG, ISP_S * G0_M_S2, 100e3,
                                                 (1500.0, 200.0), 120e3, 4000.0)
    assert flight.t_cutoff_s[0] == pytest.approx(burn_opt, rel=1e-4)
    assert abs(flight.r[0, 1] - big_r - 120e3) < 10.0 and abs(flight.v[0, 1]) < 0.2
    times = np.array([s.t_s[0] for s in flight.solutions])
    dirs = np.array([s.thrust_dir_I[0] for s in flight.solutions])
    tan = dirs[:, 1] / -dirs[:, 0]
    first = flight.solutions[0]
    tan_a = first.lambda_I[0, 1] / -first.lambda_I[0, 0]
    k = np.linalg.norm(first.lambda_dot_I[0])
    bound = 1.5 * abs(tan_a) * (1 + tan_a**2) * (k * first.t_go_s[0] / 2) ** 2
    assert bound < 0.1 * np.ptp(tan)  # the test means something: curvature small vs the turn
    np.testing.assert_array_less(np.abs(tan - (a_opt - b_opt * times)), bound)
    line = np.polyval(np.polyfit(times, tan, 1), times)
    np.testing.assert_array_less(np.abs(tan - line), bound)


def test_guidance_margin_reports_the_extra_propellant():
    """Reference 001 sec. 14: with 3 % more propellant loaded than the 200 x 500 km insertion
    needs (same lift mass, so the same trajectory), the margin at cutoff is that 3 % of the
    need in kg and its burn time (propellant / mass flow), to 1 %; the need is what the
    simulator burned with ample propellant."""
    r, v = initial_state()
    target = target_from_orbit(200e3, 500e3, 97.4, MU, RE, r, v)
    need = PROPELLANT_KG - fly(r, v, target).propellant_kg[0]
    flight = fly(r, v, target, propellant=1.03 * need)
    last = flight.solutions[-1]
    assert last.cutoff[0]
    margin = last.margin(flight.vehicles[-1])
    extra = 0.03 * need
    assert margin.propellant_kg[0] == pytest.approx(extra, rel=0.01)
    mdot = THRUST_N / (ISP_S * G0_M_S2)
    assert margin.burn_time_s[0] == pytest.approx(extra / mdot, rel=0.01)
    assert flight.propellant_kg[0] == pytest.approx(margin.propellant_kg[0], abs=0.05)
    assert margin.stage_index[0] == 0 and not margin.depleted[0]


def test_circularisation_burn_with_free_cutoff_radius():
    """cutoff = "current_radius": near the apogee of a 200 x 500 km orbit, a 5 kN burn to the
    500 km circular orbit, speed and fpa being those of the target orbit at the radius reached
    (the radius is free): perigee and apogee within 2 km of 500 km, plane kept."""
    rp, ra = RE + 200e3, RE + 500e3
    sma = 0.5 * (rp + ra)
    nu = math.radians(175.0)
    p = sma * (1 - ((ra - rp) / (ra + rp)) ** 2)
    e = (ra - rp) / (ra + rp)
    radius = p / (1 + e * math.cos(nu))
    r = np.array([[radius * math.cos(nu), 0.0, radius * math.sin(nu)]])
    v_r, v_t = math.sqrt(MU / p) * e * math.sin(nu), math.sqrt(MU / p) * (1 + e * math.cos(nu))
    r_hat = r[0] / radius
    t_hat = np.array([-math.sin(nu), 0.0, math.cos(nu)])
    v = (v_r * r_hat + v_t * t_hat)[None, :]  # orbit in the x-z plane: inclination 90 deg
    target = target_from_orbit(500e3, 500e3, 90.0, MU, RE, r, v, cutoff="current_radius")
    assert target.cutoff == "current_radius"
    flight = fly(r, v, target, thrust=5e3, isp=320.0, mass=1000.0, propellant=200.0)
    assert 10.0 < flight.t_cutoff_s[0] < 60.0
    assert_orbit(flight, 500e3, 500e3, 90.0)


def test_two_stage_closed_loop_through_staging():
    """Second and third stage (60 kN, Isp 320 s, 9 t with 5 t propellant; then 25 kN, Isp 343 s,
    3 t with 2.4 t) from 90 km, 1.8 km/s, fpa 25 deg to a 400 km circular orbit at 97.4 deg:
    the guidance plans across the staging, the burned-out stage is dropped from the vehicle
    (the node gravities restart), and the orbit is within the bounds."""
    stages = [(60e3, 320.0 * G0_M_S2, 9000.0, 5000.0), (25e3, 343.0 * G0_M_S2, 3000.0, 2400.0)]
    r, v = initial_state(alt=90e3, speed=1800.0, fpa_deg=25.0)
    target = target_from_orbit(400e3, 400e3, 97.4, MU, RE, r, v)
    k, (thrust, ve, m, prop) = 0, stages[0]
    t, t_cut, sol, staged_at, converged = 0.0, math.inf, None, None, []
    while t < t_cut - 1e-9:
        mdot = thrust / ve
        burns = [PegStage(thrust, ve, m, prop / mdot)]
        burns += [PegStage(f, e, mass, p / (f / e)) for f, e, mass, p in stages[k + 1:]]
        sol = peg_update(r, v, t, PegVehicle.from_stages(burns, 1), target, None, 1.0, sol)
        converged.append(bool(sol.converged[0]))
        if sol.cutoff[0] and k == len(stages) - 1:
            t_cut = float(sol.t_cutoff_s[0])
        t_next = t + 1.0
        while t < min(t_next, t_cut) - 1e-9:
            hh = min(0.1, t_next - t, t_cut - t, prop / mdot if k < len(stages) - 1 else math.inf)
            r, v, m_new = rk4_burn(r, v, np.array([m]), t, np.array([hh]), np.array([thrust]),
                                   np.array([mdot]), sol.direction, j2_gravity)
            prop, m, t = prop - (m - m_new[0]), m_new[0], t + hh
            if k < len(stages) - 1 and prop <= 1e-9:
                k, staged_at = k + 1, t
                thrust, ve, m, prop = stages[k]
                break
    assert staged_at == pytest.approx(5000.0 / (60e3 / (320.0 * G0_M_S2)))
    assert converged[0] and all(converged[-30:]) and np.mean(converged) > 0.9
    assert_orbit(Flight(r, v, np.array([prop]), np.array([t_cut]), [], []), 400e3, 400e3, 97.4)
