"""6-DoF simulation: agreement with 3-DoF, and one code path for compiled, interpreted,
batched and single runs."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest

from engine.simulation.run import simulate
from engine.simulation.sixdof.run import Simulator6
from engine.spec import scenario_from_dict
from engine.vehicle.model import VehicleModel

EXAMPLE = Path(__file__).resolve().parents[3] / "examples" / "small_launcher_2stage.json"
STIFF = {"autopilot": {"pitch": {"kp": [8.0], "kd": [2.0]}, "yaw": {"kp": [8.0], "kd": [2.0]}},
         "sixdof": {"blocks": {"slosh": False, "bending": False}}}


def _steered_program() -> dict:
    """The example with its first-stage gravity turn replaced by the pitch and yaw history it
    flies (a table vs time at 4 s nodes). A gravity turn's instantaneous attitude jump at the
    end of the kick cannot be flown by a vehicle that must rotate; a steering table can."""
    data = json.loads(EXAMPLE.read_text())
    r3 = simulate(scenario_from_dict(data), compiled=True)
    nodes = np.append(np.arange(10.0, 132.0, 4.0), 132.0)
    pitch = np.interp(nodes, r3.time_s, r3.channel("pitch_deg"))
    yaw = np.interp(nodes, r3.time_s, r3.channel("yaw_deg"))
    ph = data["mission"]["phases"]
    ph[1] = {"name": "pitch program", "configuration": "lift-off", "burning": ["stage1"],
             "attitude": {"law": "table", "schedule": "time", "x": nodes.tolist(),
                          "pitch_deg": pitch.tolist(), "yaw_deg": yaw.tolist()},
             "end": {"condition": {"kind": "burnout", "element": "stage1"},
                     "backup_time_s": 200}, "event": ph[2]["event"]}
    del ph[2]
    data["gnc"] = copy.deepcopy(STIFF)
    return data


def _state_at(res, name: str) -> tuple[float, np.ndarray]:
    t = next(e["time_s"] for e in res.events if e["name"] == name)
    j = int(np.nonzero(np.isclose(res.time_s, t, atol=1e-9, rtol=0))[0][-1])
    return t, res.states[j, 0:6]


def test_sixdof_with_stiff_control_reproduces_3dof():
    """Issue acceptance (a second method): on a steered program, 6-DoF with stiff attitude
    control flies the 3-DoF trajectory. At the launcher's injection (stage-2 cutoff) the
    positions agree within 1 km and the velocities within 1 m/s."""
    scn = scenario_from_dict(_steered_program())
    r3 = simulate(scn, compiled=True)
    r6 = Simulator6(scn, compiled=True).run()
    for event, dr_max, dv_max in (("stage 1 separation", 200.0, 1.0),
                                  ("stage 2 separation", 1000.0, 1.0)):
        t3, s3 = _state_at(r3, event)
        t6, s6 = _state_at(r6, event)
        assert abs(t3 - t6) < 0.1
        assert np.linalg.norm(s3[:3] - s6[:3]) < dr_max, event
        assert np.linalg.norm(s3[3:] - s6[3:]) < dv_max, event
    i3, i6 = r3.summary["injection"], r6.summary["injection"]
    assert abs(i3["inclination_deg"] - i6["inclination_deg"]) < 0.01
    assert r6.summary["dof"] == 6
    assert r6.summary["max_tvc_deflection_deg"] <= 6.0 + 0.1


def _short(compiled: bool) -> tuple:
    data = json.loads(EXAMPLE.read_text())
    data["mission"]["max_duration_s"] = 40.0
    data["simulation"] = {"compiled": compiled}
    scn = scenario_from_dict(data)
    return scn, VehicleModel(scn)


@pytest.fixture(scope="module")
def compiled_sim():
    scn, model = _short(True)
    sim = Simulator6(scn)
    sim.prepare()
    return sim, model


def test_compiled_interpreted_batched_and_single_runs_agree(compiled_sim):
    """The issue's agreement check, to 1e-9 over 40 s of powered, controlled flight with
    slosh and bending on: a batch of three dispersed trajectories equals three single runs,
    and the compiled C equals the interpreted CasADi functions."""
    sim_c, model = compiled_sim
    assert sim_c.prepare().compiled
    p0 = model.nominal_params()
    ps = np.tile(p0[:, None], (1, 3))
    k = model.layout.e(0, "thrust_mult")
    ps[k, 1] *= 1.01
    ps[k, 2] *= 0.99
    batch = sim_c.run_batch(ps, record=False)
    for s in range(3):
        single = sim_c.run_batch(ps[:, s:s + 1], record=False)
        assert np.allclose(batch.state.a[:, s], single.state.a[:, 0], rtol=1e-9, atol=1e-9)
    scn_i, _ = _short(False)
    interp = Simulator6(scn_i).run_batch(ps[:, 1:2], record=False)
    a_c, a_i = batch.state.a[:, 1], interp.state.a[:, 0]
    assert np.allclose(a_c, a_i, rtol=1e-9, atol=1e-9)
    assert not np.allclose(batch.state.a[:, 0], batch.state.a[:, 1], rtol=1e-6)


def test_a_batch_on_simd_lanes_equals_the_mapped_casadi_batch_over_a_whole_mission():
    """Lift-off to the end of the mission (PEG cutoff, coast, circularization, payload coast):
    11 dispersed trajectories (two lane groups, the second padded) flown by the SIMD lane
    blocks equal, to the last bit, the same batch on CasADi's mapped generated C. Any
    difference would grow over the coasts' attitude-control pulses, so equality is the test."""
    scn = scenario_from_dict(json.loads(EXAMPLE.read_text()))
    model = VehicleModel(scn)
    ps = np.tile(model.nominal_params()[:, None], (1, 11))
    rng = np.random.default_rng(8)
    for k in range(model.n_elements):
        ps[model.layout.e(k, "thrust_mult")] *= 1 + 0.01 * rng.standard_normal(11)
    runs = [Simulator6(scn, lanes=lanes).run_batch(ps) for lanes in (True, False)]
    assert runs[0].stats["compiled"]
    assert np.array_equal(runs[0].state.a, runs[1].state.a)
    assert [[o.reason for o in s] for s in runs[0].state.outcomes] == \
        [[o.reason for o in s] for s in runs[1].state.outcomes]
    assert len(runs[0].state.outcomes[0]) == len(scn.mission.phases)


def test_sixdof_result_has_its_channels_and_summary(compiled_sim):
    sim, _ = compiled_sim
    res = sim.run()
    for name in ("attitude_pitch_deg", "q_deg_s", "alpha_pitch_deg", "beta_deg",
                 "tvc_pitch_deg", "tvc_rate_yaw_deg_s", "slosh0_amplitude_m", "bend0_pitch",
                 "att_err_pitch_deg", "x_cg_m"):
        assert np.all(np.isfinite(res.channel(name))), name
    assert res.status == "max_duration"
    assert res.summary["max_tvc_rate_deg_s"] >= 0
    df = res.to_pandas()
    assert df.attrs["units"]["tvc_pitch_deg"] == "deg"
