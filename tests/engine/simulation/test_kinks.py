"""Steps end on the right-hand side's known kinks (``engine.simulation.kinks``).

A solid motor's thrust table is piecewise linear in time, so the propellant it burns over its
table is the trapezoidal integral of its vacuum thrust over Isp_vac g0, exactly (the flow is
F_vac / (Isp_vac g0): Sutton & Biblarz, Rocket Propulsion Elements, 9th ed., ch. 2). A
Dormand-Prince step whose interval holds no breakpoint integrates a linear flow exactly; a
step across one does not.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from engine.simulation.kinks import time_kinks
from engine.simulation.run import simulate
from engine.spec import load_scenario
from engine.vehicle.model import N_KINEMATIC, VehicleModel
from engine.vehicle.propulsion import G0

EXAMPLE = Path(__file__).resolve().parents[3] / "examples" / "boosted_3stage.json"


@pytest.mark.parametrize(("phase", "element"), [
    ("ground-lit burn", "ground-lit boosters"), ("air-lit burn", "air-lit boosters"),
    ("stage 3 burn", "stage3")])
def test_a_solid_motor_burns_its_table_impulse_over_isp_g0(phase, element):
    """Stepping across the breakpoints, the boosters had burned 29 g (ground-lit) and 32 g
    (air-lit) less than their tables, and the third stage 0.9 g less."""
    scn = load_scenario(EXAMPLE)
    res = simulate(scn, compiled=False)
    k = [e.name for e in scn.vehicle.elements].index(element)
    el = scn.vehicle.elements[k]
    motor = el.solid_motor
    i = [p.name for p in scn.mission.phases].index(phase)
    last = np.nonzero(res.phase_index == i)[0][-1]
    burned = el.count * el.propellant_mass_kg - res.states[last, N_KINEMATIC + k]
    impulse = np.trapezoid(motor.thrust_vac_N, motor.time_s)
    assert burned == pytest.approx(el.count * impulse / (motor.isp_vac_s * G0), abs=1e-6)


def test_the_kinks_of_a_phase():
    """A burning solid motor's breakpoints from its ignition, a time table's breakpoints
    (mission or phase time) and a kick's end."""
    scn = load_scenario(EXAMPLE)
    model = VehicleModel(scn)
    L = model.layout
    p = model.nominal_params()
    names = [ph.name for ph in scn.mission.phases]
    k = [e.name for e in scn.vehicle.elements].index("stage3")
    p[L.e(k, "t_ignition_s")] = 700.0
    p[L.ph("t_start_s")] = 700.0
    motor = scn.vehicle.elements[k].solid_motor
    assert time_kinks(scn, model, names.index("stage 3 burn"), p) == pytest.approx(
        [700.0 + t for t in motor.time_s])
    i = names.index("pitch-over")
    law = scn.mission.phases[i].attitude
    p[L.ph("t_start_s")] = 8.0
    p[L.ph("kick_rad")] = np.radians(law.kick_deg)
    p[L.ph("kick_rate_rad_s")] = np.radians(law.rate_deg_s)
    kicks = [t for t in time_kinks(scn, model, i, p) if t > 8.0 + 1e-9]
    # the pitch-over ends when the rate has ramped back to 0 (``attitude.onset_s`` after the
    # kick / rate of a stepped rate)
    assert law.onset_s > 0
    assert kicks[-1] == pytest.approx(8.0 + law.kick_deg / law.rate_deg_s + law.onset_s)
    j = names.index("stage 2 burn")
    tab = scn.mission.phases[j].attitude
    p[L.ph("t_start_s")] = 300.0
    offset = 300.0 if tab.time_reference == "phase" else 0.0
    assert time_kinks(scn, model, j, p)[-len(tab.x):] == pytest.approx(
        [offset + x for x in tab.x])
