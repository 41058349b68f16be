"""Closed-loop guidance (PEG) in the 3-DoF simulator, on the bundled examples."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from engine.simulation.run import Simulator
from engine.spec import load_scenario, scenario_from_dict

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def _cutoff(res):
    """The last guidance cutoff event and the row of its state."""
    cut = [e for e in res.events if e["reason"] == "guidance cutoff"]
    assert cut, [(e["name"], e["reason"]) for e in res.events]
    j = int(np.nonzero(np.isclose(res.time_s, cut[-1]["time_s"]))[0][-1])
    return cut[-1], j


@pytest.fixture(scope="module")
def runs():
    out = {}
    for name in ("small_launcher_2stage.json", "boosted_3stage.json"):
        scn = load_scenario(EXAMPLES / name)
        out[name] = (scn, Simulator(scn).run(), Simulator(scn, guidance=False).run())
    return out


@pytest.mark.parametrize("name", ["small_launcher_2stage.json", "boosted_3stage.json"])
def test_peg_flies_the_3dof_to_its_target_orbit(runs, name):
    """At PEG's cutoff the osculating perigee and apogee are within 2 km of the burn's target
    and the inclination within 0.02 deg. The reference is the guidance spec's target orbit, an
    element set the simulation does not produce; the open-loop flight of the same scenario
    misses it (small: 205 x 500 km; the boosted example's open-loop tables now fly the attitude
    PEG flies and are cut on the parking orbit's semi-major axis, so they come within 3 km)."""
    scn, guided, open_loop = runs[name]
    cut, j = _cutoff(guided)
    target = next(pg.target for pg in scn.gnc.guidance.phases if pg.phase == cut["phase"])
    assert abs(guided.channel("perigee_alt_m")[j] - target.perigee_alt_m) < 2000.0
    assert abs(guided.channel("apogee_alt_m")[j] - target.apogee_alt_m) < 2000.0
    assert abs(guided.channel("inc_deg")[j] - target.inclination_deg) < 0.02
    assert guided.summary["guidance_margin_s"] > 0
    assert guided.status == "completed"
    assert not [e for e in open_loop.events if e["reason"] == "guidance cutoff"]
    if name == "boosted_3stage.json":
        return  # its open-loop tables fly PEG's attitude and cut on the parking orbit's a too
    k = int(np.nonzero(open_loop.phase_index == scn.mission.phases.index(
        next(ph for ph in scn.mission.phases if ph.name == cut["phase"])))[0][-1])
    miss = max(abs(open_loop.channel("perigee_alt_m")[k] - target.perigee_alt_m),
               abs(open_loop.channel("apogee_alt_m")[k] - target.apogee_alt_m))
    assert miss > 20e3


def test_a_guided_phase_keeps_its_own_end_condition(runs):
    """The boosted example's 'stage 2 burn' is guided by PEG but ends on its own 60 s time
    condition, before any cutoff: the phase's own end conditions stay armed under guidance."""
    scn, guided, open_loop = runs["boosted_3stage.json"]
    ev = next(e for e in guided.events if e["phase"] == "stage 2 burn" and e["kind"] == "phase_end")
    start = next(e for e in guided.events if e["phase"] == "core burn" and e["kind"] == "phase_end")
    assert ev["reason"] != "guidance cutoff"
    assert ev["time_s"] - start["time_s"] == pytest.approx(60.0, abs=1e-6)
    i = [ph.name for ph in scn.mission.phases].index("stage 2 burn")
    steer = [r.channel("pitch_deg")[r.phase_index == i][-1] for r in (guided, open_loop)]
    assert abs(steer[0] - steer[1]) > 0.5  # PEG steers it, not the phase's table


def test_the_margin_is_the_propellant_left_at_cutoff_over_the_flow(runs):
    """guidance_margin_s (reference 001 sec. 14): the stage's propellant at the cutoff state
    divided by its nominal mass flow F / (Isp g0), computed here from the spec."""
    scn, guided, _ = runs["small_launcher_2stage.json"]
    cut, j = _cutoff(guided)
    i = [ph.name for ph in scn.mission.phases].index(cut["phase"])
    k = [e.name for e in scn.vehicle.elements].index("stage2")
    eng = scn.vehicle.elements[k].engines[0]
    flow = eng.thrust_vac_N * eng.count / (eng.isp_vac_s * 9.80665)
    left = guided.states[j, 7 + k]
    assert guided.summary["guidance_margin_s"] == pytest.approx(
        left / (flow * scn.mission.phases[i].throttle), rel=1e-12)


def test_3dof_and_6dof_guided_flights_agree(runs):
    """Second method: the 6-DoF (fixed-step RK4 with attitude dynamics, autopilot and TVC,
    written apart from the 3-DoF's Dormand-Prince) flies the same PEG. Their cutoffs agree to
    0.5 s, 2 km of altitude and downrange, 2 m/s and 0.1 s of margin (measured: 0.02 s,
    0.54 km, 0.43 km, 0.63 m/s, 0.02 s), and their injections after the open-loop kick stage
    (the 6-DoF flying it on tables of the guided 3-DoF run) to 2 km and 0.01 deg (measured:
    0.2 km of apogee; 22 km when the tables came from an open-loop 3-DoF run whose parking
    orbit the 6-DoF never flew)."""
    from engine.simulation.sixdof.run import Simulator6

    scn, guided, _ = runs["small_launcher_2stage.json"]
    six = Simulator6(scn).run()
    (c3, j3), (c6, j6) = _cutoff(guided), _cutoff(six)
    assert c3["phase"] == c6["phase"]
    assert abs(c3["time_s"] - c6["time_s"]) < 0.5
    for name, tol in (("alt_m", 2000.0), ("downrange_m", 2000.0), ("speed_I_m_s", 2.0)):
        assert abs(guided.channel(name)[j3] - six.channel(name)[j6]) < tol, name
    assert abs(guided.summary["guidance_margin_s"] - six.summary["guidance_margin_s"]) < 0.1
    i3, i6 = guided.summary["injection"], six.summary["injection"]
    for key in ("perigee_alt_m", "apogee_alt_m"):
        assert abs(i3[key] - i6[key]) < 2000.0, key
    assert abs(i3["inclination_deg"] - i6["inclination_deg"]) < 0.01


def test_peg_on_a_coast_is_a_clear_error():
    data = json.loads((EXAMPLES / "small_launcher_2stage.json").read_text())
    data["gnc"]["guidance"]["phases"][0]["phase"] = "coast to apogee"
    with pytest.raises(ValueError, match=r"gnc\.guidance\.phases\[0\]\.mode: PEG steers a burn"):
        Simulator(scenario_from_dict(data), compiled=False).run(samples=False)
