"""Flat-Earth verification mode (``environment.planet.model: "flat"``, constant gravity) against
textbook closed forms, in 3-DoF and 6-DoF, and what it refuses, with the field path."""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path

import numpy as np
import pytest
from builders import G0, aero_body, one_stage

from engine.simulation.run import Simulator
from engine.spec import ScenarioError, scenario_from_dict
from engine.summary import summarize

EXAMPLE = Path(__file__).resolve().parents[3] / "examples" / "small_launcher_2stage.json"


def _vertical(t, F, isp, m0, g, h0=0.0):
    """Vertical flight in vacuum, constant thrust F and mass flow F/(Isp g0), uniform gravity
    g (Sutton & Biblarz, Rocket Propulsion Elements, 9th ed., sec. 4.3: Tsiolkovsky with the
    gravity loss): v = ve ln(m0/m) - g t, and its integral
    h = h0 + ve t - ve (m/mdot) ln(m0/m) - g t^2 / 2."""
    ve = isp * G0
    mdot = F / ve
    m = m0 - mdot * t
    return (
        h0 + ve * t - ve * (m / mdot) * np.log(m0 / m) - 0.5 * g * t**2,
        ve * np.log(m0 / m) - g * t,
    )


def test_vertical_ascent_on_a_flat_earth_matches_tsiolkovsky_with_gravity_loss():
    """3-DoF, a settable gravity (9.0 m/s^2) and a launch site 1 km up: altitude is z, the
    state stays on the z axis, and altitude and speed follow the closed form; the orbital
    elements do not exist, so the summary reports them as null."""
    F, isp, dry, prop, g = 1.5e5, 280.0, 2000.0, 6000.0, 9.0
    scn = one_stage(
        thrust=F, isp=isp, dry=dry, prop=prop, planet={"model": "flat"}, gravity="constant"
    )
    data = scn.model_dump(mode="json")
    data["environment"]["gravity"]["g_m_s2"] = g
    data["mission"]["launch_site"]["altitude_m"] = 1000.0
    res = Simulator(scenario_from_dict(data)).run()
    t = res.time_s
    h, v = _vertical(t, F, isp, dry + prop, g, 1000.0)
    assert np.max(np.abs(res.channel("alt_m") - h)) < 1e-6 * np.max(h)
    assert np.max(np.abs(res.channel("r_I_z_m") - h)) < 1e-6 * np.max(h)
    assert np.max(np.abs(res.channel("v_I_z_m_s") - v)) < 1e-6 * np.max(v)
    assert np.max(np.abs(res.states[:, 0:2])) < 1e-6
    final = summarize(res)["final"]
    assert final["sma_m"] is None and final["inclination_deg"] is None
    assert final["alt_m"] == pytest.approx(h[-1], rel=1e-6)


def test_sixdof_vertical_ascent_on_a_flat_earth_matches_the_closed_form():
    """The same closed form in 6-DoF: the sounding rocket without aerodynamics, its motor a
    constant 3 kN for 2 s (constant mass flow), flown vertically; then its coast follows
    the constant-gravity parabola from its own burnout state (h_b + v_b t - g t^2 / 2).

    The burn is compared up to its last 6-DoF step: the fixed-step integrator loses the
    part of a step past a thrust table that ends at full thrust (2 g of propellant, 0.45 m/s
    here), a limitation of the 6-DoF stepping that a table ending at 0 N does not meet."""
    from sounding import sounding_rocket

    from engine.simulation.sixdof.run import Simulator6
    from engine.vehicle.model import VehicleModel

    data = sounding_rocket(aero=False).model_dump(mode="json")
    F, T, isp = 3000.0, 2.0, 230.0
    motor = data["vehicle"]["elements"][0]
    motor["propellant_mass_kg"] = F * T / (isp * G0)
    motor["solid_motor"] = {"time_s": [0.0, T], "thrust_vac_N": [F, F], "isp_vac_s": isp}
    data["environment"] = {"planet": {"model": "flat"}}
    data["mission"]["max_duration_s"] = 6.0
    scn = scenario_from_dict(data)
    m0 = sum(e["dry_mass_kg"] + e["propellant_mass_kg"] for e in data["vehicle"]["elements"])
    sim = Simulator6(scn)
    res = sim.result(sim.run_batch(VehicleModel(scn).nominal_params()[:, None], record=True), 0)
    t, alt, vz = res.time_s, res.channel("alt_m"), res.channel("v_I_z_m_s")
    burn = t < T - 0.01
    h, v = _vertical(t[burn], F, isp, m0, G0)
    assert np.max(np.abs(alt[burn] - h)) < 1e-9 * np.max(h)
    assert np.max(np.abs(vz[burn] - v)) < 1e-9 * np.max(v)
    coast = t >= T
    tc = t[coast] - t[coast][0]
    h_c = alt[coast][0] + vz[coast][0] * tc - 0.5 * G0 * tc**2
    assert np.max(np.abs(alt[coast] - h_c)) < 1e-6
    assert tc[-1] > 3.0 and np.max(np.abs(res.states[:, 0:2])) < 1e-6
    assert np.all(np.isnan(res.channel("sma_m"))) and summarize(res)["final"]["ecc"] is None


@pytest.mark.parametrize("compiled", [False, True], ids=["interpreted", "compiled"])
def test_constant_drag_body_falls_at_the_closed_form_speed(compiled):
    """A body of constant C_D (wind axes, one constant, no grid) dropped from rest in
    constant density under constant gravity: v(t) = v_t tanh(g t / v_t) and the distance
    fallen (v_t^2 / g) ln cosh(g t / v_t), with v_t = sqrt(2 m g / (rho S C_D)) (quadratic
    drag, vertical fall: Taylor, Classical Mechanics, sec. 2.4); on the interpreted CasADi
    functions and on their generated C (about 4 s of compiling)."""
    m, area, cd, rho, h0 = 10.0, 0.01, 0.5, 1.2, 20000.0
    table = {
        "altitude_m": [-1000.0, 30000.0],
        "temperature_K": [288.15, 288.15],
        "pressure_Pa": [101325.0, 101325.0],
        "density_kg_m3": [rho, rho],
    }
    data = aero_body(
        {"axes": "wind", "slope": {"cd": cd}},
        mass=m,
        area=area,
        duration_s=40.0,
        environment={"atmosphere": {"model": "table", "table": table}},
    )
    data["simulation"] = {"rtol": 1e-10, "coast_output_step_s": 2.0, "compiled": compiled}
    res = Simulator(scenario_from_dict(data)).run(x0=np.array([0, 0, h0, 0, 0, 0, 0, 0.0]))
    assert res.stats["compiled"] is compiled
    t = res.time_s
    v_t = math.sqrt(2 * m * G0 / (rho * area * cd))
    speed = v_t * np.tanh(G0 * t / v_t)
    fallen = v_t**2 / G0 * np.log(np.cosh(G0 * t / v_t))
    assert np.max(np.abs(-res.channel("v_I_z_m_s") - speed)) < 1e-6 * v_t
    assert np.max(np.abs(h0 - res.channel("alt_m") - fallen)) < 1e-6 * fallen[-1]
    assert speed[-1] > 0.97 * v_t  # close to terminal: the drag term is tested, not free fall
    drag = 0.5 * rho * speed**2 * area * cd
    assert np.allclose(res.channel("drag_N"), drag, rtol=1e-6, atol=1e-6)


def _flat_example() -> dict:
    data = json.loads(EXAMPLE.read_text())
    data["environment"] = {"planet": {"model": "flat"}}
    return data


@pytest.mark.parametrize(
    ("change", "path"),
    [
        (
            lambda d: d.update(
                environment={"planet": {"model": "flat"}, "gravity": {"model": "j2"}}
            ),
            "environment.gravity.model",
        ),
        (
            lambda d: d["environment"]["planet"].update(rotation_rate_rad_s=7e-5),
            "environment.planet.rotation_rate_rad_s",
        ),
        (lambda d: None, "mission.target_orbit"),
        (lambda d: d["mission"].pop("target_orbit"), "optimization"),
        (
            lambda d: (
                d["mission"].pop("target_orbit"),
                d.pop("optimization"),
                d["mission"]["phases"][0]["end"].update(
                    condition={"kind": "perigee_altitude", "value": 1e5}
                ),
            ),
            "mission.phases[0].end.condition",
        ),
    ],
)
def test_a_flat_planet_refuses_what_needs_an_orbit_with_the_field_path(change, path):
    data = _flat_example()
    change(data)
    with pytest.raises(ScenarioError) as err:
        scenario_from_dict(data)
    assert path in [p.path for p in err.value.problems], err.value.problems


def test_constant_gravity_refuses_the_strapdown_navigation():
    data = copy.deepcopy(json.loads(EXAMPLE.read_text()))
    data["environment"] = {"gravity": {"model": "constant"}}
    data.setdefault("gnc", {}).setdefault("sensors", {})["navigation"] = {"mode": "ins"}
    with pytest.raises(ScenarioError) as err:
        scenario_from_dict(data)
    assert "gnc.sensors.navigation.mode" in [p.path for p in err.value.problems]
