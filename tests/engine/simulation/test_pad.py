"""Pad hold-down and launch rail (``engine.dynamics.pad``) against closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest
import sounding
from builders import G0, one_stage
from scipy.optimize import brentq

from engine.simulation.pad_run import rail_travel
from engine.simulation.run import Simulator
from engine.simulation.sixdof.run import Simulator6
from engine.spec import scenario_from_dict

R_E = 6.378137e6


def _still_planet() -> dict:
    """A sphere of the Earth's size that does not turn, with g = G0 at its surface."""
    return {"mu_m3_s2": G0 * R_E**2, "equatorial_radius_m": R_E, "flattening": 0.0,
            "rotation_rate_rad_s": 0.0, "j2": 0, "j3": 0, "j4": 0}


def _with_site(scn, **site) -> object:
    d = scn.model_dump(mode="json", exclude_none=True)
    d["mission"]["launch_site"].update(site)
    return scenario_from_dict(d)


def _ramp_motor(k: float, isp: float, m0: float):
    """A solid motor whose thrust rises linearly from 0 at ignition, T = k t for 20 s, on the
    still planet, flown vertically for 15 s."""
    prop = 0.5 * 20.0 * 20.0 * k / (isp * G0)  # the table's impulse
    data = {
        "name": "ramp",
        "environment": {"planet": _still_planet(), "gravity": {"model": "point"}},
        "vehicle": {"elements": [{"name": "motor", "dry_mass_kg": m0 - prop,
                                  "propellant_mass_kg": prop,
                                  "solid_motor": {"time_s": [0.0, 20.0],
                                                  "thrust_vac_N": [0.0, 20.0 * k],
                                                  "isp_vac_s": isp}}],
                    "configurations": [{"name": "all", "elements": ["motor"]}]},
        "mission": {"launch_site": {"latitude_deg": 10.0, "longitude_deg": 0.0},
                    "launch_azimuth_deg": 90.0,
                    "phases": [{"name": "burn", "configuration": "all", "burning": ["motor"],
                                "attitude": {"law": "vertical"},
                                "end": {"condition": {"kind": "time", "value": 15.0}}}],
                    "max_duration_s": 100.0},
        "simulation": {"rtol": 1e-10, "output_step_s": 0.5, "compiled": False},
    }
    return scenario_from_dict(data)


def test_hold_down_lifts_off_when_thrust_first_exceeds_weight():
    """Thrust T = k t from ignition; on the pad the mass falls by the burnt propellant,
    m(t) = m0 - k t^2 / (2 c) with c = Isp g0 (the mass flow T / c by the definition of the
    specific impulse, Sutton & Biblarz, Rocket Propulsion Elements, 9th ed., sec. 2.1), so
    the release is the positive root of k t = g (m0 - k t^2 / (2 c)), that is of
    (g k / 2c) t^2 + k t - g m0 = 0. Never below the pad, and
    without the hold-down the same vehicle sinks through it (what the hold-down fixes)."""
    k, isp, m0 = 2000.0, 250.0, 1000.0
    c = isp * G0
    a, b, cc = G0 * k / (2 * c), k, -G0 * m0
    t_lift = (-b + math.sqrt(b * b - 4 * a * cc)) / (2 * a)
    scn = _ramp_motor(k, isp, m0)
    res = Simulator(_with_site(scn, hold_down={"release": "thrust_exceeds_weight"})).run()
    assert abs(res.summary["pad"]["lift_off_time_s"] - t_lift) < 1e-6
    alt = res.channel("alt_m")
    assert np.min(alt) > -1e-6
    assert np.all(alt[res.time_s <= t_lift] < 1e-6)  # held: burning in place
    m_lift = np.interp(t_lift, res.time_s, res.channel("mass_kg"))
    assert abs(m_lift - (m0 - k * t_lift**2 / (2 * c))) < 1e-3  # propellant burnt on the pad
    free = Simulator(scn).run()
    assert np.min(free.channel("alt_m")[free.time_s < t_lift]) < -1.0


def _vertical_rise(t, thrust, c, m0, g):
    """Travel and speed of a vertical rise with constant thrust and mass flow, no drag,
    uniform gravity (Sutton & Biblarz, sec. 4.3; Curtis, Orbital Mechanics for Engineering
    Students, sec. 11.3): v = c ln(m0/m) - g t, s = c t - c (m/mdot) ln(m0/m) - g t^2/2."""
    mdot = thrust / c
    m = m0 - mdot * t
    return c * t - c * (m / mdot) * math.log(m0 / m) - 0.5 * g * t * t, \
        c * math.log(m0 / m) - g * t


def test_vertical_rail_exit_speed_matches_the_closed_form():
    """Held 1.5 s (burning: the mass at release is m0 - mdot 1.5), then up a vertical 10 m
    rail: the exit time and speed of the variable-mass closed form. Gravity falls by 2 h / R
    = 3e-6 over the rail (the closed form's is uniform): 1e-5 relative."""
    F, isp, dry, prop = 1.5e5, 280.0, 2000.0, 6000.0
    c, hold, length = isp * G0, 1.5, 10.0
    scn = one_stage(thrust=F, isp=isp, dry=dry, prop=prop, planet=_still_planet(), lat=30.0)
    scn = _with_site(scn, hold_down={"release": "time", "time_s": hold},
                     rail={"length_m": length})
    res = Simulator(scn).run()
    m1 = dry + prop - F / c * hold
    tau = brentq(lambda t: _vertical_rise(t, F, c, m1, G0)[0] - length, 1e-3, 10.0)
    pad = res.summary["pad"]
    assert pad["lift_off_time_s"] == hold
    assert abs(pad["rail_exit_time_s"] - (hold + tau)) < 1e-5 * tau
    v_exit = _vertical_rise(tau, F, c, m1, G0)[1]
    assert abs(pad["rail_exit_speed_m_s"] / v_exit - 1) < 1e-5
    names = [e["name"] for e in res.events]
    assert names[:3] == ["ignition", "lift-off", "rail exit"]


@pytest.fixture(scope="module")
def inclined_rail():
    """The sounding rocket on a 5 m rail at 80 deg elevation, 30 deg off its azimuth, on the
    turning Earth, its thrust rising from 0 at ignition, flown 0.6 s."""
    thrust = list(sounding.THRUST_N)
    thrust[0] = 0.0
    scn = sounding.sounding_rocket()
    d = scn.model_dump(mode="json", exclude_none=True)
    d["vehicle"]["elements"][0]["solid_motor"]["thrust_vac_N"] = thrust
    d["mission"]["launch_site"].update(hold_down={"release": "thrust_exceeds_weight"},
                                       rail={"length_m": 5.0, "elevation_deg": 80.0,
                                             "azimuth_deg": 30.0})
    d["mission"]["phases"] = [dict(d["mission"]["phases"][0],
                                   end={"condition": {"kind": "time", "value": 0.6}})]
    return scenario_from_dict(d)


def test_inclined_rail_keeps_the_vehicle_on_its_line_and_axis(inclined_rail):
    """On the turning Earth the vehicle moves along the rail only (its position off the
    rail's line stays at the integration's error) with its axis the rail's, and the 6-DoF
    (fixed-step RK4, the exit interpolated) agrees with the 3-DoF (the exit located)."""
    res = Simulator(inclined_rail).run()
    pad = res.summary["pad"]
    on = (res.time_s > pad["lift_off_time_s"]) & (res.time_s < pad["rail_exit_time_s"])
    assert on.sum() >= 2
    s, _ = rail_travel(inclined_rail, res.params, res.time_s, res.states)
    site = res.states[0, 0:3]
    w = inclined_rail.environment.planet.rotation_rate_rad_s
    el, az = math.radians(80.0), math.radians(30.0)
    lat, lon = math.radians(69.29), math.radians(16.02)
    north = np.array([-math.sin(lat) * math.cos(lon), -math.sin(lat) * math.sin(lon),
                      math.cos(lat)])
    east = np.array([-math.sin(lon), math.cos(lon), 0.0])
    up = np.array([math.cos(lat) * math.cos(lon), math.cos(lat) * math.sin(lon), math.sin(lat)])
    u_E = math.cos(el) * (math.cos(az) * north + math.sin(az) * east) + math.sin(el) * up
    for j in np.nonzero(on)[0]:
        ang = w * res.time_s[j]
        rot = np.array([[math.cos(ang), -math.sin(ang), 0], [math.sin(ang), math.cos(ang), 0],
                        [0, 0, 1]])
        off = rot.T @ res.states[j, 0:3] - site - s[j] * u_E
        assert np.linalg.norm(off) < 1e-6
        b = np.array([res.channel(f"b_I_{a}")[j] for a in "xyz"])
        assert np.linalg.norm(b - rot @ u_E) < 1e-9
    r6 = Simulator6(inclined_rail).run()
    pad6 = r6.summary["pad"]
    assert pad6["lift_off_time_s"] == pytest.approx(pad["lift_off_time_s"], abs=1e-9)
    assert pad6["rail_exit_time_s"] == pytest.approx(pad["rail_exit_time_s"], rel=1e-3)
    assert pad6["rail_exit_speed_m_s"] == pytest.approx(pad["rail_exit_speed_m_s"], rel=1e-3)


def test_hold_down_fields_are_checked():
    scn = one_stage()
    with pytest.raises(ValueError, match="time_s: required"):
        _with_site(scn, hold_down={"release": "time"})
    with pytest.raises(ValueError, match="rail.length_m"):
        _with_site(scn, rail={"length_m": -1.0})


RHO, AREA, CA = 1.2, 4.0, 1.0  # a uniform atmosphere, a constant axial force coefficient


def _held_then_rail(elevation_deg: float):
    """The stage of the vertical-rail test, with a constant C_A in a uniform atmosphere,
    held 1.5 s, then up a 10 m rail at ``elevation_deg`` (azimuth that of the launch), on
    the still planet."""
    scn = one_stage(thrust=1.5e5, isp=280.0, dry=2000.0, prop=6000.0, planet=_still_planet(),
                    lat=30.0, output_step=0.05)
    d = scn.model_dump(mode="json", exclude_none=True)
    d["vehicle"]["elements"][0].update(length_m=12.0, diameter_m=1.2, mass_properties={
        "dry_cg_m": 7.0, "dry_ixx_kg_m2": 400.0, "dry_iyy_kg_m2": 2.0e4,
        "propellant": {"kind": "liquid", "top_m": 2.0, "bottom_m": 10.0, "radius_m": 0.6}})
    d["mission"]["phases"][0]["end"] = {"condition": {"kind": "time", "value": 3.0}}
    d["environment"]["atmosphere"] = {"model": "table", "table": {
        "altitude_m": [-1e3, 1e5], "temperature_K": [288.15, 288.15],
        "pressure_Pa": [101325.0, 101325.0], "density_kg_m3": [RHO, RHO]}}
    d["vehicle"]["aerodynamics"] = [{"name": "body", "reference_area_m2": AREA,
                                     "reference_length_m": 12.0,
                                     "slope": {"mach": [0.0, 5.0], "ca": [CA, CA],
                                               "cn_alpha_per_rad": [2.0, 2.0],
                                               "x_cp_m": [5.0, 5.0]}}]
    d["vehicle"]["configurations"][0]["aerodynamics"] = "body"
    return _with_site(scenario_from_dict(d), hold_down={"release": "time", "time_s": 1.5},
                      rail={"length_m": 10.0, "elevation_deg": elevation_deg})


@pytest.mark.parametrize("elevation_deg", [90.0, 80.0])
def test_sensed_acceleration_counts_the_pad_and_rail_reaction(elevation_deg):
    """The accelerometer reads the specific force f = a - g, the non-gravitational force
    (the reaction included) over the mass (Titterton & Weston, Strapdown Inertial Navigation
    Technology, 2nd ed., sec. 3.2). Held on a planet that does not turn, a = 0: f = -g, one
    g0 up (g = mu / R^2 = G0 at the surface of the still planet), along the rail's axis
    g0 sin(el) and normal to it g0 cos(el). On the frictionless rail the reaction is normal
    to it: along it f = (T - D) / m with m = m1 - (T / c) (t - t_hold) and the drag
    D = rho v^2 S C_A / 2 at the rail speed v (alpha = 0 on the rail), normal to it
    the weight's component |g x u| (g the point mass's at the vehicle's place, u the rail's
    axis; g cos(el) at the rail's foot). 3-DoF and 6-DoF alike."""
    F, c, m0, hold = 1.5e5, 280.0 * G0, 8000.0, 1.5
    el = math.radians(elevation_deg)
    scn = _held_then_rail(elevation_deg)
    for res in (Simulator(scn).run(), Simulator6(scn).run()):
        t, pad = res.time_s, res.summary["pad"]
        n_ax, n_no = res.channel("n_axial_g"), res.channel("n_normal_g")
        held = t < hold - 1e-9
        assert held.sum() >= 5
        assert np.allclose(n_ax[held], math.sin(el), rtol=1e-9, atol=0)
        # the normal channel is sqrt(|f|^2 - f_axial^2): its roundoff is sqrt(eps) |f|, 1e-7 g
        assert np.allclose(n_no[held], math.cos(el), rtol=1e-9, atol=1e-7)
        rail = (t > hold + 1e-9) & (t < pad["rail_exit_time_s"] - 1e-9)
        assert rail.sum() >= 3
        m = m0 - F / c * t[rail]
        v = np.linalg.norm(res.states[rail, 3:6], axis=1)  # along the rail: alpha = 0
        drag = 0.5 * RHO * v**2 * AREA * CA
        assert drag.max() > 1e-3 * F  # the drag counts
        assert np.allclose(n_ax[rail] * G0, (F - drag) / m, rtol=1e-9, atol=0)
        r = res.states[rail, 0:3]
        g = -G0 * R_E**2 * r / np.linalg.norm(r, axis=1)[:, None] ** 3
        u = np.column_stack([res.channel(f"b_I_{a}")[rail] for a in "xyz"])
        normal = np.linalg.norm(np.cross(g, u), axis=1)  # |g x u|: cos(el) g at the foot
        assert np.allclose(n_no[rail] * G0, normal, rtol=1e-9, atol=1e-6)
