"""End conditions (edge-triggered, and/or, back-up timer) and attitude-table schedules."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from engine.simulation.run import simulate
from engine.spec import scenario_from_dict

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def _example() -> dict:
    d = json.loads((EXAMPLES / "small_launcher_2stage.json").read_text())
    d["simulation"] = {"compiled": False}
    return d


def _truncate(d: dict, n_phases: int) -> dict:
    d["mission"]["phases"] = d["mission"]["phases"][:n_phases]
    d["mission"]["phases"][-1].pop("event", None)
    d.pop("gnc", None)  # its guidance names phases cut here (3-DoF ignores it anyway)
    return d


def test_dynamic_pressure_below_fires_after_max_q():
    d = _truncate(_example(), 3)
    d["mission"]["phases"][2]["end"] = {
        "condition": {"kind": "dynamic_pressure", "value": 20000, "direction": "below"}}
    res = simulate(scenario_from_dict(d))
    t_end = res.events[-1]["time_s"]
    assert t_end > res.summary["max_q"]["time_s"]
    q = res.channel("q_Pa")
    assert abs(q[-1] - 20000) < 1.0  # located on the crossing
    assert np.max(q) > 20000


def test_semi_major_axis_fires_on_the_vis_viva_value():
    """The stage-2 burn is cut when the osculating semi-major axis reaches 6,700 km; checked
    against vis-viva, a = 1 / (2/r - v^2/mu) (Vallado, Fundamentals of Astrodynamics and
    Applications, 4th ed., eq. 1-31), from the simulator's own position and velocity."""
    d = _truncate(_example(), 5)
    target = 6.70e6
    d["mission"]["phases"][4]["end"] = {"condition": {"any": [
        {"kind": "semi_major_axis", "value": target},
        {"kind": "burnout", "element": "stage2"}]}}
    scn = scenario_from_dict(d)
    res = simulate(scn)
    assert res.events[-1]["reason"] != "back-up timer"
    mu = scn.environment.planet.mu_m3_s2
    r, v = res.states[-1, 0:3], res.states[-1, 3:6]
    a = 1.0 / (2.0 / np.linalg.norm(r) - v @ v / mu)
    assert abs(a - target) < 10.0  # located on the crossing
    assert abs(res.channel("sma_m")[-1] - a) < 1.0
    sel = res.phase_index == 4
    assert res.channel("sma_m")[sel][0] < target


def test_backup_timer_fires_when_the_condition_does_not():
    d = _truncate(_example(), 3)
    d["mission"]["phases"][2]["end"] = {"condition": {"kind": "altitude", "value": 1e7},
                                        "backup_time_s": 5.0}
    res = simulate(scenario_from_dict(d))
    ev = res.events[-1]
    assert ev["reason"] == "back-up timer"
    assert abs(ev["time_s"] - (16.0 + 5.0)) < 1e-6


def test_all_of_waits_for_every_condition():
    d = _truncate(_example(), 3)
    d["mission"]["phases"][2]["end"] = {"condition": {"all": [
        {"kind": "mission_time", "value": 30},
        {"kind": "altitude", "value": 2000}]}}
    res = simulate(scenario_from_dict(d))
    ev = res.events[-1]
    assert abs(ev["time_s"] - 30.0) < 1e-6  # altitude passes 2 km before 30 s
    assert res.channel("alt_m")[-1] > 2000


def test_pitch_table_by_altitude_is_followed():
    d = _truncate(_example(), 2)
    d["mission"]["phases"][1]["attitude"] = {
        "law": "table", "schedule": "altitude", "x": [0, 2000, 6000], "pitch_deg": [90, 80, 60]}
    d["mission"]["phases"][1]["end"] = {"condition": {"kind": "altitude", "value": 5000}}
    res = simulate(scenario_from_dict(d))
    sel = res.phase_index == 1
    alt, pitch = res.channel("alt_m")[sel], res.channel("pitch_deg")[sel]
    expected = np.interp(alt, [0, 2000, 6000], [90, 80, 60])
    assert np.max(np.abs(pitch - expected)) < 1e-6


def test_pitch_table_by_non_gravitational_velocity_is_followed():
    d = _truncate(_example(), 2)
    d["mission"]["phases"][1]["attitude"] = {
        "law": "table", "schedule": "velocity_ng", "x": [0, 400, 800], "pitch_deg": [89, 85, 75],
        "yaw_deg": [190, 192, 194]}
    d["mission"]["phases"][1]["end"] = {"condition": {"kind": "time", "value": 20}}
    res = simulate(scenario_from_dict(d))
    sel = res.phase_index == 1
    vng = res.channel("velocity_ng_m_s")[sel]
    pitch = res.channel("pitch_deg")[sel]
    yaw = np.mod(res.channel("yaw_deg")[sel], 360)
    assert np.max(np.abs(pitch - np.interp(vng, [0, 400, 800], [89, 85, 75]))) < 1e-6
    assert np.max(np.abs(yaw - np.interp(vng, [0, 400, 800], [190, 192, 194]))) < 1e-6


def test_a_run_without_samples_flies_the_same_trajectory():
    """Samples are steps taken off the integration, which does not follow them: without them
    the phase ends, events and injection orbit are the same to the last bit."""
    from engine.simulation.run import Simulator

    sim = Simulator(scenario_from_dict(_example()), compiled=False)
    full, ends = sim.run(), sim.run(samples=False)
    assert len(ends.time_s) < len(full.time_s) / 10
    assert ends.events == full.events
    assert ends.summary["injection"] == full.summary["injection"]
    assert ends.summary["target_errors"] == full.summary["target_errors"]
    np.testing.assert_array_equal(ends.states[-1], full.states[-1])
