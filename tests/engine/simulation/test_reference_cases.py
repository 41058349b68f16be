"""3-DoF reference cases with closed-form or textbook answers."""

from __future__ import annotations

import math

import numpy as np
from builders import G0, coast, one_stage
from scipy.optimize import brentq

from engine.simulation.run import Simulator
from engine.spec.environment import WGS84_J2, WGS84_MU, WGS84_RE


def _orbit_state(r_p: float, e: float, inc_deg: float, mu: float = WGS84_MU) -> np.ndarray:
    """State at perigee on the x axis of an orbit of inclination inc (node on the x axis)."""
    v_p = math.sqrt(mu * (1 + e) / r_p)
    i = math.radians(inc_deg)
    return np.array([r_p, 0, 0, 0, v_p * math.cos(i), v_p * math.sin(i), 0.0, 0.0])


def test_vacuum_coast_conserves_energy_and_angular_momentum():
    """Two-body motion: specific energy and angular momentum are constants of the motion
    (Vallado, Fundamentals of Astrodynamics and Applications, 4th ed., sec. 1.4)."""
    r_p, e = 7.0e6, 0.1
    a = r_p / (1 - e)
    period = 2 * math.pi * math.sqrt(a**3 / WGS84_MU)
    res = Simulator(coast(period)).run(x0=_orbit_state(r_p, e, 51.6))
    r, v = res.states[:, 0:3], res.states[:, 3:6]
    energy = 0.5 * np.sum(v**2, axis=1) - WGS84_MU / np.linalg.norm(r, axis=1)
    h = np.linalg.norm(np.cross(r, v), axis=1)
    assert np.max(np.abs(energy / energy[0] - 1)) < 1e-9
    assert np.max(np.abs(h / h[0] - 1)) < 1e-9
    # and it comes back to perigee after one period (Kepler's third law)
    assert np.linalg.norm(r[-1] - r[0]) < 1.0


def test_j2_nodal_regression_matches_analytic_rate():
    """Secular node rate dOmega/dt = -3/2 n J2 (Re/p)^2 cos i
    (Vallado 4th ed., eq. 9-41; Curtis, Orbital Mechanics for Engineering Students, eq. 4.52)."""
    r_p, e, inc = 7.0e6, 0.001, 51.6
    a = r_p / (1 - e)
    n = math.sqrt(WGS84_MU / a**3)
    p = a * (1 - e**2)
    rate = -1.5 * n * WGS84_J2 * (WGS84_RE / p) ** 2 * math.cos(math.radians(inc))
    revs = 10
    duration = revs * 2 * math.pi / n
    res = Simulator(coast(duration, gravity="j2", rtol=1e-10, output_step=20.0)).run(
        x0=_orbit_state(r_p, e, inc))
    t = res.time_s
    raan = np.unwrap(np.radians(res.channel("raan_deg")))
    keep = t <= t[-1] - (t[-1] % (2 * math.pi / n))  # whole revolutions only
    slope = np.polyfit(t[keep], raan[keep], 1)[0]
    assert abs(slope / rate - 1) < 5e-3


def test_tsiolkovsky_delta_v_in_vacuum_without_gravity():
    """Constant thrust, no gravity, no atmosphere: dv = Isp g0 ln(m0/m1) (Tsiolkovsky, 1903;
    Sutton & Biblarz, Rocket Propulsion Elements, 9th ed., eq. 4-6)."""
    planet = {"mu_m3_s2": 1e-6, "rotation_rate_rad_s": 0.0, "j2": 0, "j3": 0, "j4": 0}
    scn = one_stage(thrust=2.0e4, isp=320.0, dry=500.0, prop=1500.0, planet=planet,
                    phases=[{"name": "burn", "configuration": "all", "burning": ["stage"],
                             "attitude": {"law": "hold"},
                             "end": {"condition": {"kind": "burnout", "element": "stage"}}}])
    x0 = np.array([1e9, 0, 0, 0, 0, 0, 0, 1500.0])
    res = Simulator(scn).run(x0=x0)
    dv = np.linalg.norm(res.states[-1, 3:6] - x0[3:6])
    expected = 320.0 * G0 * math.log(2000.0 / 500.0)
    assert abs(dv / expected - 1) < 1e-6
    assert abs(res.states[-1, 6] / expected - 1) < 1e-6  # non-gravitational velocity
    burn = 1500.0 / (2.0e4 / (320.0 * G0))
    assert abs(res.events[-1]["time_s"] - burn) < 1e-3


def _vertical_closed_form(t, F, isp, m0, g):
    """h(t) = ve t - ve (m/mdot) ln(m0/m) - g t^2/2 for constant thrust and uniform gravity."""
    ve = isp * G0
    mdot = F / ve
    m = m0 - mdot * t
    return ve * t - ve * (m / mdot) * np.log(m0 / m) - 0.5 * g * t**2


def _flat_planet():
    """An Earth-gravity planet 1e5 times larger: gravity is uniform to 3e-7 over 100 km."""
    R = 6.378137e11
    return {"mu_m3_s2": G0 * R**2, "equatorial_radius_m": R, "flattening": 0.0,
            "rotation_rate_rad_s": 0.0, "j2": 0, "j3": 0, "j4": 0}


def test_vertical_ascent_matches_closed_form_altitude():
    """Vertical flight, constant thrust, no drag, no rotation (Sutton & Biblarz, sec. 4.3)."""
    F, isp, dry, prop = 1.5e5, 280.0, 2000.0, 6000.0
    scn = one_stage(thrust=F, isp=isp, dry=dry, prop=prop, planet=_flat_planet())
    res = Simulator(scn).run()
    t, h = res.time_s, res.channel("alt_m")
    expected = _vertical_closed_form(t, F, isp, dry + prop, G0)
    assert np.max(np.abs(h - expected)) < 1e-6 * np.max(expected) + 1e-3


def test_events_are_located_to_better_than_a_millisecond():
    """The altitude event time equals the root of the closed-form altitude."""
    F, isp, dry, prop = 1.5e5, 280.0, 2000.0, 6000.0
    target = 5000.0
    phases = [
        {"name": "climb", "configuration": "all", "burning": ["stage"],
         "attitude": {"law": "vertical"},
         "end": {"condition": {"kind": "altitude", "value": target}}},
        {"name": "rest", "configuration": "all", "burning": ["stage"],
         "attitude": {"law": "vertical"},
         "end": {"condition": {"kind": "burnout", "element": "stage"}}},
    ]
    scn = one_stage(thrust=F, isp=isp, dry=dry, prop=prop, planet=_flat_planet(), phases=phases,
                    rtol=1e-9, output_step=5.0)
    res = Simulator(scn).run()
    t_alt = brentq(lambda t: _vertical_closed_form(t, F, isp, dry + prop, G0) - target, 1, 100)
    t_burn = prop / (F / (isp * G0))
    times = {e["name"]: e["time_s"] for e in res.events}
    assert abs(times["end of climb"] - t_alt) < 1e-3
    assert abs(times["end of rest"] - t_burn) < 1e-3


def test_separation_drops_the_element_mass():
    phases = [
        {"name": "burn", "configuration": "all", "burning": ["stage"],
         "attitude": {"law": "vertical"},
         "end": {"condition": {"kind": "burnout", "element": "stage"}},
         "event": {"name": "separation", "drop": ["stage"]}},
        {"name": "coast", "configuration": "payload", "attitude": {"law": "coast"},
         "end": {"condition": {"kind": "time", "value": 5}}},
    ]
    scn = one_stage(thrust=1.5e5, isp=280.0, payload=300.0, planet=_flat_planet(), phases=phases)
    res = Simulator(scn).run()
    mass = res.channel("mass_kg")
    j = int(np.nonzero(res.phase_index == 1)[0][0])
    assert abs(mass[j - 1] - 1300.0) < 1e-6  # stage dry + payload at burnout
    assert abs(mass[j] - 300.0) < 1e-9
    assert res.time_s[j] == res.time_s[j - 1]
