"""The pad hold-down and the launch rail on a flat planet (``engine.dynamics.pad`` in the
flat frame of ``engine.environment.flat``), against the closed form of a rail launch."""

from __future__ import annotations

import math

import numpy as np
import pytest
from builders import G0, one_stage
from scipy.optimize import brentq

from engine.simulation.run import Simulator
from engine.spec import scenario_from_dict

F, ISP, DRY, PROP = 1.5e5, 280.0, 2000.0, 6000.0


def _along_rail(t, m0, g_along):
    """Travel and speed along a frictionless rail, constant thrust F along it and constant
    mass flow F/(Isp g0), gravity's component g_along against it, no drag: the vertical
    rise's closed form (Sutton & Biblarz, Rocket Propulsion Elements, 9th ed., sec. 4.3;
    Curtis, Orbital Mechanics for Engineering Students, sec. 11.3) with g sin(elevation),
    the exact variable-mass (rocket-equation) form: v = c ln(m0/m) - g t,
    s = c t - c (m/mdot) ln(m0/m) - g t^2 / 2."""
    c = ISP * G0
    mdot = F / c
    m = m0 - mdot * t
    return (c * t - c * (m / mdot) * math.log(m0 / m) - 0.5 * g_along * t * t,
            c * math.log(m0 / m) - g_along * t)


def _flat(**site):
    scn = one_stage(thrust=F, isp=ISP, dry=DRY, prop=PROP, planet={"model": "flat"},
                    gravity="constant", output_step=0.1)
    d = scn.model_dump(mode="json", exclude_none=True)
    d["mission"]["launch_site"].update(site)
    d["mission"]["phases"][0]["end"] = {"condition": {"kind": "time", "value": 4.0}}
    return scenario_from_dict(d)


@pytest.mark.parametrize(("elevation", "azimuth"), [(90.0, None), (80.0, 30.0)],
                         ids=["vertical", "inclined"])
def test_rail_exit_on_a_flat_planet_matches_the_closed_form(elevation, azimuth):
    """Held 1 s on the pad (burning, so m1 = m0 - mdot 1 s), then up a 10 m rail: the exit
    time and speed of the exact closed form (gravity is uniform on a flat planet, so it is
    exact): the time to 1e-7 relative, the speed to 2e-6 (the exit is located to the event
    tolerance, 1e-7 s). The constant-mass form v = sqrt(2 L (F/m - g)) brackets it, at the
    release mass below (0.7 % low here: the mass falls 1 % on the rail), at the exit mass
    above. On the rail the vehicle stays on its line (x east, y north, z up), and it never
    sinks."""
    hold, length = 1.0, 10.0
    rail = {"length_m": length, "elevation_deg": elevation}
    if azimuth is not None:
        rail["azimuth_deg"] = azimuth
    scn = _flat(hold_down={"release": "time", "time_s": hold}, rail=rail)
    res = Simulator(scn).run()
    el = math.radians(elevation)
    m1 = DRY + PROP - F / (ISP * G0) * hold
    g_along = G0 * math.sin(el)
    tau = brentq(lambda t: _along_rail(t, m1, g_along)[0] - length, 1e-3, 10.0, xtol=1e-14)
    pad = res.summary["pad"]
    assert pad["lift_off_time_s"] == hold
    assert pad["rail_exit_time_s"] == pytest.approx(hold + tau, rel=1e-7)
    v_exit = _along_rail(tau, m1, g_along)[1]
    assert pad["rail_exit_speed_m_s"] == pytest.approx(v_exit, rel=2e-6)
    m_exit = m1 - F / (ISP * G0) * tau
    assert math.sqrt(2 * length * (F / m1 - g_along)) < v_exit
    assert v_exit < math.sqrt(2 * length * (F / m_exit - g_along))
    az = math.radians(azimuth if azimuth is not None else 90.0)
    u = np.array([math.cos(el) * math.sin(az), math.cos(el) * math.cos(az), math.sin(el)])
    t, r = res.time_s, res.states[:, 0:3]
    on = t <= pad["rail_exit_time_s"]
    assert np.all(np.abs(r[t <= hold]) < 1e-9)  # held at the origin: the site's foot
    off = r[on] - np.outer(r[on] @ u, u)
    assert np.max(np.linalg.norm(off, axis=1)) < 1e-9
    assert np.min(res.channel("alt_m")) > -1e-9


def test_thrust_exceeds_weight_release_on_a_flat_planet():
    """A thrust below the weight at ignition (F < m0 g) held until the burnt propellant
    brings the weight down to it: m0 - mdot t = F / g, t = (m0 - F/g) / mdot exactly
    (constant thrust and flow), and no altitude below the pad."""
    m0, thrust = DRY + PROP, 0.95 * (DRY + PROP) * G0
    scn = one_stage(thrust=thrust, isp=ISP, dry=DRY, prop=PROP, planet={"model": "flat"},
                    gravity="constant", output_step=0.5)
    d = scn.model_dump(mode="json", exclude_none=True)
    d["mission"]["launch_site"]["hold_down"] = {"release": "thrust_exceeds_weight"}
    d["mission"]["phases"][0]["end"] = {"condition": {"kind": "time", "value": 60.0}}
    res = Simulator(scenario_from_dict(d)).run()
    mdot = thrust / (ISP * G0)
    t_lift = (m0 - thrust / G0) / mdot
    assert res.summary["pad"]["lift_off_time_s"] == pytest.approx(t_lift, rel=1e-9)
    assert np.min(res.channel("alt_m")) > -1e-9
    assert res.channel("alt_m")[-1] > 100.0


def test_sixdof_rail_exit_on_a_flat_planet_matches_the_closed_form():
    """The 6-DoF sounding rocket without aerodynamics on a flat planet, its motor a constant
    3 kN (constant mass flow), held 0.2 s then up a vertical 5 m rail: its exit (the fixed
    steps' samples interpolated, ``pad_run.pad_events``) at the closed form's time and
    speed, 1e-6 relative, with its axis the rail's (up) until then."""
    from sounding import sounding_rocket

    from engine.simulation.sixdof.run import Simulator6

    data = sounding_rocket(aero=False).model_dump(mode="json")
    thrust, burn, isp, hold, length = 3000.0, 2.0, 230.0, 0.2, 5.0
    motor = data["vehicle"]["elements"][0]
    motor["propellant_mass_kg"] = thrust * burn / (isp * G0)
    motor["solid_motor"] = {"time_s": [0.0, burn], "thrust_vac_N": [thrust, thrust],
                            "isp_vac_s": isp}
    data["environment"] = {"planet": {"model": "flat"}}
    data["mission"]["launch_site"].update(hold_down={"release": "time", "time_s": hold},
                                          rail={"length_m": length})
    data["mission"]["max_duration_s"] = 1.5
    res = Simulator6(scenario_from_dict(data)).run()
    c = isp * G0
    mdot = thrust / c
    m1 = sum(e["dry_mass_kg"] + e["propellant_mass_kg"]
             for e in data["vehicle"]["elements"]) - mdot * hold

    def rise(t):
        m = m1 - mdot * t
        return (c * t - c * (m / mdot) * math.log(m1 / m) - 0.5 * G0 * t * t,
                c * math.log(m1 / m) - G0 * t)

    tau = brentq(lambda t: rise(t)[0] - length, 1e-3, 5.0, xtol=1e-14)
    pad = res.summary["pad"]
    assert pad["lift_off_time_s"] == pytest.approx(hold, abs=1e-12)
    assert pad["rail_exit_time_s"] == pytest.approx(hold + tau, rel=1e-6)
    assert pad["rail_exit_speed_m_s"] == pytest.approx(rise(tau)[1], rel=1e-6)
    on = res.time_s < pad["rail_exit_time_s"]
    b = np.column_stack([res.channel(f"b_I_{a}")[on] for a in "xyz"])
    np.testing.assert_allclose(b, np.tile([0.0, 0.0, 1.0], (on.sum(), 1)), atol=1e-9)
    assert np.max(np.abs(res.states[on, 0:2])) < 1e-9
