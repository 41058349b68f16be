"""A liquid stage's burnout event against its closed-form time.

A liquid engine at constant throttle draws a constant mass flow, mdot = F_vac / (Isp_vac g0)
(Sutton & Biblarz, Rocket Propulsion Elements, 9th ed., ch. 2 and 3: the vacuum thrust is
mdot v_e plus the exit pressure term, and Isp_vac g0 = F_vac / mdot), whatever the ambient
pressure does to the delivered thrust. Its propellant therefore runs out at
t_ignition + m_prop Isp_vac g0 / F_vac.
"""

from __future__ import annotations

from pathlib import Path

from engine.simulation.run import simulate
from engine.spec import load_scenario
from engine.vehicle.propulsion import G0

EXAMPLE = Path(__file__).resolve().parents[3] / "examples" / "small_launcher_2stage.json"


def test_a_liquid_burnout_is_located_at_its_closed_form_time():
    """The two-stage example's first stage ignites at lift-off and separates at its burnout.
    The event locator's tolerance is 1e-7 s; with the flow cut at exactly empty, the
    propellant stayed at 0 past the burnout and the event came 3.3e-6 s late, anywhere on that
    plateau up to the step's end."""
    scn = load_scenario(EXAMPLE)
    stage = next(e for e in scn.vehicle.elements if e.name == "stage1")
    f_vac = sum(eng.count * eng.thrust_vac_N for eng in stage.engines)
    isp = stage.engines[0].isp_vac_s
    assert all(eng.isp_vac_s == isp for eng in stage.engines)
    t_burnout = stage.propellant_mass_kg * isp * G0 / f_vac
    res = simulate(scn, compiled=False)
    sep = next(e for e in res.events if e["name"] == "stage 1 separation")
    assert sep["reason"] == "burnout of stage1"
    assert abs(sep["time_s"] - t_burnout) < 2e-7
