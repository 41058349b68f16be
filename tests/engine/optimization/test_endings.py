"""How phases end in the optimal control problem: back-up timers bound the durations."""

from __future__ import annotations

import json
from pathlib import Path

from engine.optimization.problem import build_problem
from engine.optimization.run import optimize
from engine.spec import scenario_from_dict

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def _two_stage(backup_s: float) -> dict:
    data = json.loads((EXAMPLES / "small_launcher_2stage.json").read_text())
    phase = next(p for p in data["mission"]["phases"] if p["name"] == "stage 2 early")
    phase["end"]["backup_time_s"] = backup_s
    return data


def test_a_back_up_timer_bounds_its_phase_duration():
    prob = build_problem(scenario_from_dict(_two_stage(120.0)))
    bounds = {ph.name: ph.duration_bounds for ph in prob.ocp.phases}
    assert 119.99 < bounds["stage 2 early"][1] <= 120.0
    assert bounds["vertical rise"] == (10.0, 10.0)  # a time end stays fixed
    assert prob.notes == []  # the nominal program meets its end conditions


def test_a_guess_cut_by_its_back_up_timer_is_reported():
    """With a 20 s timer the nominal program is still far below 120 km when the timer fires:
    the optimum has to meet the altitude anyway, and the problem says why its guess is poor."""
    prob = build_problem(scenario_from_dict(_two_stage(20.0)))
    (note,) = prob.notes
    assert "'stage 2 early' ended on its back-up timer" in note


def test_a_binding_back_up_timer_is_respected_by_the_optimum_and_its_replay():
    """The two-stage optimum spends about 49 s from stage-2 ignition to 120 km. With the phase's
    back-up timer at 45 s the optimum must get there sooner, and the optimal scenario, which
    keeps the timer, flies the same program to the target."""
    res = optimize(scenario_from_dict(_two_stage(45.0)))
    assert res.converged, res.summary()
    assert res.parameters["stage 2 early.duration_s"] <= 45.0
    (end,) = [e for e in res.trajectory.events
              if e["phase"] == "stage 2 early" and e["kind"] == "phase_end"]
    assert end["reason"] == "altitude above 120000"  # reached before the timer
    err = res.trajectory.summary["target_errors"]
    assert abs(err["perigee_alt_m"]) < 1000.0 and abs(err["apogee_alt_m"]) < 1000.0
