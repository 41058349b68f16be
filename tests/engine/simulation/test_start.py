"""Starting a flight from a state or a recorded trajectory (``mission.start``).

The reference is the full run itself: a flight continued from its own record at a phase
boundary must be that flight (DESIGN.md, agreement across methods), which a continuation that
lost any of the state, the phase's start time, its held axis or an ignition time is not.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import sounding

from engine.simulation.run import Simulator
from engine.simulation.sixdof.run import Simulator6
from engine.spec import scenario_from_dict

EXAMPLE = Path(__file__).resolve().parents[3] / "examples" / "small_launcher_2stage.json"


def _with_start(data: dict, start: dict):
    d = json.loads(json.dumps(data))
    d["mission"]["start"] = start
    return scenario_from_dict(d)


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """The two-stage example's 3-DoF flight (interpreted), saved as Ascent saves it, at
    rtol 1e-11: a state start begins v_ng at 0, which changes the step-size control's error
    scale and so the steps; the two flights then differ by the integration error, 2e-8 at
    the default 1e-9, 3e-10 at 1e-11."""
    data = json.loads(EXAMPLE.read_text())
    data.setdefault("simulation", {}).update(compiled=False, rtol=1e-11)
    full = Simulator(scenario_from_dict(data)).run()
    out = tmp_path_factory.mktemp("record")
    full.save(out)
    return data, full, str(out / "trajectory.parquet")


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1.0)))


def test_a_continued_record_is_the_full_run(recorded):
    """Continued from its trajectory.parquet at stage 1 separation, the flight flies the
    same phases to the same end (PEG phase included): every state after the start, 1e-9."""
    data, full, path = recorded
    t_sep = next(e["time_s"] for e in full.events if e["name"] == "stage 1 separation")
    cont = Simulator(_with_start(data, {"kind": "result", "file": path, "time_s": t_sep})).run()
    assert cont.events[0]["kind"] == "start" and cont.events[0]["phase"] == "stage 2 early"
    later = [e for e in full.events if e["time_s"] > t_sep + 1e-9]
    assert [e["name"] for e in cont.events[1:]] == [e["name"] for e in later]
    for a, b in zip(cont.events[1:], later, strict=True):
        assert a["time_s"] == pytest.approx(b["time_s"], rel=1e-9)
    assert _rel(cont.states[-1], full.states[-1]) < 1e-9
    assert cont.summary["injection"]["sma_m"] == pytest.approx(
        full.summary["injection"]["sma_m"], rel=1e-9)
    assert not [f for f in cont.summary["audit"] if f["code"] == "no_liftoff"]


def test_a_state_at_staging_flies_the_upper_stage(recorded):
    """The staging state given by hand (position, velocity, attitude, the upper elements'
    propellant): the phase rule picks the first phase flying exactly those propulsive
    elements, and the flight is the full run's (v_ng, which it starts at 0, aside)."""
    data, full, _ = recorded
    t_sep = next(e["time_s"] for e in full.events if e["name"] == "stage 1 separation")
    j = int(np.nonzero((np.abs(full.time_s - t_sep) < 1e-9) & (full.phase_index == 3))[0][0])
    x = full.states[j]
    scn = scenario_from_dict(data)
    props = {e.name: float(x[7 + k]) for k, e in enumerate(scn.vehicle.elements)
             if e.has_propulsion and e.name != "stage1"}
    start = {"kind": "state", "position_I_m": x[0:3].tolist(), "velocity_I_m_s": x[3:6].tolist(),
             "attitude_deg": {"pitch": float(full.channel("pitch_deg")[j]),
                              "yaw": float(full.channel("yaw_deg")[j])},
             "propellant_kg": props, "time_s": t_sep}
    cont = Simulator(_with_start(data, start)).run()
    assert cont.events[0]["phase"] == "stage 2 early"
    keep = [0, 1, 2, 3, 4, 5] + list(range(7, x.size))  # all but v_ng
    assert _rel(cont.states[-1][keep], full.states[-1][keep]) < 1e-9


def test_start_errors_name_the_field(recorded):
    data, full, path = recorded
    with pytest.raises(ValueError, match="mission.start.time_s: no recorded sample"):
        Simulator(_with_start(data, {"kind": "result", "file": path, "time_s": 1.2345})).run()
    with pytest.raises(ValueError, match="mission.start.job: a job's trajectory"):
        Simulator(_with_start(data, {"kind": "result", "job": "42", "time_s": 10.0})).run()
    state = {"kind": "state", "position_I_m": [7e6, 0, 0], "velocity_I_m_s": [0, 7.5e3, 0],
             "propellant_kg": {"stage1": 10.0, "stage2": 10.0}}
    with pytest.raises(ValueError, match="mission.start.propellant_kg: no phase's"):
        Simulator(_with_start(data, state)).run()
    state["propellant_kg"] = {"nothing": 1.0}
    with pytest.raises(ValueError, match="propellant_kg.nothing: no element"):
        Simulator(_with_start(data, state)).run()
    with pytest.raises(ValueError, match="give exactly one of job and file"):
        _with_start(data, {"kind": "result", "time_s": 1.0})


def test_sixdof_continued_at_burnout_is_the_full_run(tmp_path):
    """The 6-DoF sounding rocket continued from its record at burnout flies the same coast
    (its whole state from the states6.npz saved beside the record): the same apogee and
    final position; a lost phase, start time or state would move them by metres."""
    scn = sounding.sounding_rocket()
    full = Simulator6(scn).run()
    full.save(tmp_path)
    t_bo = full.events[1]["time_s"]
    data = scn.model_dump(mode="json", exclude_none=True)
    cont = Simulator6(_with_start(data, {"kind": "result", "time_s": t_bo,
                                         "file": str(tmp_path / "trajectory.parquet")})).run()
    assert [e["name"] for e in cont.events] == ["start", "end of coast"]
    assert cont.summary["final"]["alt_m"] == pytest.approx(full.summary["final"]["alt_m"],
                                                           abs=1e-3)
    assert np.linalg.norm(cont.states[-1, 0:3] - full.states[-1, 0:3]) < 1e-2


def _continued6(data: dict, full, record: Path, t: float, with_states6: bool):
    """``full`` continued in 6-DoF from its record at ``t``, with or without the
    states6.npz beside the record."""
    if not with_states6:
        (record / "states6.npz").unlink(missing_ok=True)
    j = int(np.argmin(np.abs(full.time_s - t)))
    return Simulator6(_with_start(data, {"kind": "result", "time_s": float(full.time_s[j]),
                                         "file": str(record / "trajectory.parquet")})).run()


def _at(res, t: float) -> np.ndarray:
    return res.full_states["x"][int(np.argmin(np.abs(res.time_s - t)))]


def test_sixdof_start_carries_roll_and_body_rates(tmp_path):
    """The sounding rocket started from a state rolled 40 deg, pitched 6 deg off the
    vertical in a 8 m/s crosswind: it weathercocks (body rates of 20 deg/s) about axes the
    roll sets. Continued mid-burn (1 s) from trajectory.parquet alone (attitude as 2-3-1
    angles with its roll, body rates, actuator), it is the full run to the apogee within
    the angles' float64 round trip (6e-13 m measured): no autopilot (RCS off, no gimbal) and
    no slosh, so nothing unrecorded matters. Started with roll and rates 0 (the axis alone),
    its apogee point moved by 6.3 m."""
    scn = sounding.sounding_rocket()
    x0 = Simulator(scn).initial_state(Simulator(scn).model.nominal_params())
    data = scn.model_dump(mode="json", exclude_none=True)
    data["environment"]["wind"] = {"altitude_m": [0.0, 1e5], "speed_m_s": [8.0, 8.0],
                                   "direction_deg": [90.0, 90.0]}
    data["mission"]["start"] = {
        "kind": "state", "position_I_m": x0[0:3].tolist(), "velocity_I_m_s": x0[3:6].tolist(),
        "attitude_deg": {"pitch": 84.0, "yaw": 10.0, "roll": 40.0},
        "propellant_kg": {"motor": float(x0[7])}, "time_s": 0.0}
    full = Simulator6(scenario_from_dict(data)).run()
    full.save(tmp_path)
    j = int(np.argmin(np.abs(full.time_s - 1.0)))
    assert abs(full.channel("attitude_roll_deg")[j] - 40.0) < 1.0
    assert np.hypot(full.channel("q_deg_s")[j], full.channel("r_deg_s")[j]) > 1.0
    for with_states6 in (True, False):
        cont = _continued6(data, full, tmp_path, 1.0, with_states6)
        assert cont.events[0]["kind"] == "start"
        assert np.abs(cont.full_states["x"][-1] - full.full_states["x"][-1]).max() < 1e-6
        assert cont.summary["final"]["alt_m"] == pytest.approx(
            full.summary["final"]["alt_m"], abs=1e-6)


def test_sixdof_continued_mid_phase_carries_the_autopilot(tmp_path):
    """The Monte Carlo example's launcher (gimballed, its autopilot's integrators and
    filters running) continued in 6-DoF from its record at 12 s, mid pitch-over, compared
    at 15.9 s, before that phase ends: with states6.npz (the whole state x, the autopilot's
    z, the guidance vector g) the continuation steps the same fixed RK4 periods from the
    same state, 1e-9 m (0 measured). From trajectory.parquet alone the autopilot's
    integrator and filter states are not recorded and restart at 0 (and so would slosh and
    bending states): the TVC transient that follows moves the vehicle by millimetres
    (4 mm measured), hence 5 cm. Compared within the phase: the next phase's calm-air
    gravity-turn program is computed from the start (``engine.simulation.program``), in
    3-DoF too, so it is not the full run's."""
    data = json.loads((EXAMPLE.parent / "small_launcher_montecarlo.json").read_text())
    data.pop("dispersions", None)
    data["mission"]["max_duration_s"] = 18.0
    data["simulation"] = {**data.get("simulation", {}), "compiled": False}
    full = Simulator6(scenario_from_dict(data)).run()
    full.save(tmp_path)
    j = int(np.argmin(np.abs(full.time_s - 12.0)))
    assert full.phase_index[j] == 1 and np.abs(full.full_states["z"][j]).max() > 1e-3
    for with_states6, tol in ((True, 1e-9), (False, 0.05)):
        cont = _continued6(data, full, tmp_path, 12.0, with_states6)
        off = np.linalg.norm(_at(cont, 15.9)[0:3] - _at(full, 15.9)[0:3])
        assert off < tol, (with_states6, off)


def test_monte_carlo_disperses_the_start_state(recorded):
    """A dispersion of a start field moves each sample's start (the sample's scenario is made
    from its drawn values, ``engine.montecarlo``)."""
    from engine import rerun_sample

    data, full, _ = recorded
    d = json.loads(json.dumps(data))
    d["mission"]["start"] = {"kind": "state", "position_I_m": [6.5e6, 0.0, 0.0],
                             "velocity_I_m_s": [0.0, 7.6e3, 0.0], "time_s": 100.0,
                             "propellant_kg": {"stage2": 1000.0, "kick stage": 10.0}}
    d["mission"]["phases"] = d["mission"]["phases"][3:4]  # stage 2 to the fairing jettison
    d["gnc"]["guidance"]["phases"] = []
    d["dispersions"] = {"samples": 2, "seed": 1, "parameters": [
        {"name": "vy", "path": "mission.start.velocity_I_m_s[1]", "mode": "delta",
         "distribution": {"kind": "normal", "sigma": 5.0}},
        {"name": "m2", "path": "mission.start.propellant_kg.stage2", "mode": "scale",
         "distribution": {"kind": "normal", "sigma": 0.01}}]}
    scn = scenario_from_dict(d)
    runs = [rerun_sample(scn, k, 1, samples=2) for k in range(2)]
    for r in runs:
        assert r.events[0]["kind"] == "start" and r.time_s[0] == 100.0
        assert r.states[0][4] != 7.6e3 and r.states[0][8] != 1000.0
    assert runs[0].states[0][4] != runs[1].states[0][4]
