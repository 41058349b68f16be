"""Runaway input bounces at its field: a phase's time conditions and back-up timer lie within its
maximum duration, every condition value within its unit's bound, an Isp of at least 1 s."""

from __future__ import annotations

from engine.spec import json_schema, scenario_from_dict
from support.scenarios import problems_of


def test_a_phase_of_1e308_s_is_an_input_error(data):
    """From the CLI a first phase of 1e308 s flew 3,255,774 steps to an impact at 713 s."""
    data["mission"]["phases"][0]["end"]["condition"]["value"] = 1e308
    assert problems_of(data) == [
        "mission.phases[0].end.condition.value: must be at most 1e+06 s in magnitude for kind "
        "time"]


def test_time_conditions_lie_within_the_phase_limit(data):
    phases = data["mission"]["phases"]
    phases[0]["end"]["condition"]["value"] = 5000.0
    assert problems_of(data) == [
        "mission.phases[0].end.condition.value: 5000 s is beyond the phase's maximum duration, "
        "mission.max_phase_duration_s = 3600 s"]
    phases[0]["max_duration_s"] = 6000.0  # the phase's own limit overrides the mission's
    scenario_from_dict(data)
    data["mission"]["max_phase_duration_s"] = 2e6
    assert problems_of(data) == [
        "mission.max_phase_duration_s: must be at most 1e+06 s in magnitude"]


def test_backup_timers_and_nested_leaves_are_checked(data):
    phases = data["mission"]["phases"]
    phases[5]["end"]["backup_time_s"] = 4000.0
    assert problems_of(data) == [
        "mission.phases[5].end.backup_time_s: 4000 s is beyond the phase's maximum duration, "
        "mission.max_phase_duration_s = 3600 s"]
    phases[5]["end"]["backup_time_s"] = 3000.0
    phases[4]["end"]["condition"]["any"][1]["value"] = 1e300  # an apogee never reached
    assert problems_of(data) == [
        "mission.phases[4].end.condition.any[1].value: must be at most 1e+09 m in magnitude "
        "for kind apogee_altitude"]


def test_isp_below_1_s_is_refused(data):
    """An Isp of 1e-300 s ended in a bare 'step size underflow at t = 0.000000 s'."""
    data["vehicle"]["elements"][1]["engines"][0]["isp_vac_s"] = 1e-300
    assert problems_of(data) == ["vehicle.elements[1].engines[0].isp_vac_s: must be >= 1"]


def test_the_schema_states_the_guards():
    defs = json_schema()["$defs"]
    mission = defs["Mission"]["properties"]["max_phase_duration_s"]
    assert mission["default"] == 3600.0 and mission["unit"] == "s"
    assert defs["Phase"]["properties"]["max_duration_s"]["anyOf"][0]["maximum"] == 1e6
    steps = defs["SimulationSettings"]["properties"]["max_steps_per_s"]
    assert steps["default"] == 1000.0 and steps["maximum"] == 1e6
    assert defs["Engine"]["properties"]["isp_vac_s"]["minimum"] == 1.0
