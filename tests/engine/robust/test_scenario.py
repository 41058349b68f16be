"""The robust analysis of the two-stage example: item 5 of issue 22 (a worst case written into
the scenario and linearized at its time reproduces its margin, to 1e-6) on 40 s of flight with
a fast field (C_N_alpha scale), a scenario field (the actuator's bandwidth) and a field that
rebuilds the plant functions (the bending frequency); and a whole flight (both stages' burns)
with the frozen-point check, the 6-DoF rerun and the files, on entries of p (C_N_alpha,
thrust) so that the rerun flies the compiled nominal 6-DoF functions."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from robust_cases import EXAMPLE, short_example, short_trajectory

from engine.robust.reproduce import reproduce
from engine.robust.run import robust
from engine.spec import scenario_from_dict

UNCERTAIN = [
    {"path": "vehicle.cn_scale", "mode": "absolute",
     "distribution": {"kind": "uniform", "low": 0.8, "high": 1.2}},
    {"path": "gnc.actuator.natural_frequency_rad_s",
     "distribution": {"kind": "uniform", "low": 0.8, "high": 1.2}},
    {"path": "vehicle.flexibility.bending[0].frequency_hz[0]",
     "distribution": {"kind": "normal", "sigma": 0.03}},
]
# within 1 %: the example reaches orbit with 2 % less first-stage thrust, but not 5 % (its
# worst case's re-run then reports the failed flight, rerun_error, in place of a trajectory)
THRUST = {"path": "vehicle.elements[0].engines[0].thrust_vac_N",
          "distribution": {"kind": "normal", "three_sigma": 0.01}}


def test_worst_cases_written_into_the_scenario_reproduce_their_margins():
    data = short_example()
    data["robust"] = {"parameters": UNCERTAIN}
    scn = scenario_from_dict(data)
    traj = short_trajectory()
    res = robust(scn, samples=4, times=[30.0], trajectory=traj, verify=False, rerun=False)
    assert not res.summary["fast_path"] and res.summary["points"] == 1
    assert {w["margin"] for w in res.worst_cases} >= {"gm_low_db", "pm_deg", "bending_1_db"}
    for w in res.worst_cases:
        again = reproduce(scn, traj, w["time_s"], w["parameters"])
        assert again[w["margin"]] == pytest.approx(w["value"], abs=1e-6), w
        # and the worst case is not the nominal: the fields moved the margin
        assert w["parameters"] != {p["path"]: p["nominal"] for p in res.summary["parameters"]}
    df = res.margins
    for w in res.worst_cases:  # each worst case is no better than any sample at its point
        at = df[(df.time_s == w["time_s"]) & (df["sample"] >= -1)][w["margin"]].to_numpy()
        s = -1.0 if w["margin"] == "gm_low_db" else 1.0
        assert s * w["value"] <= np.nanmin(s * at) + 1e-9


def test_whole_flight_of_the_example(tmp_path):
    data = json.loads(EXAMPLE.read_text())
    data["robust"] = {"parameters": [UNCERTAIN[0], THRUST]}  # p entries: the compiled 6-DoF
    scn = scenario_from_dict(data)
    res = robust(scn, samples=3, times=[20.0, 60.0, 100.0, 140.0, 200.0, 400.0], seed=1)
    files = {p.name for p in res.write(tmp_path)}
    assert files >= {"robust.parquet", "nichols.parquet", "worst_cases.json", "summary.json",
                     "worst_case_models.npz", "worst_case_models.mat", "trajectory.parquet"}
    df = pd.read_parquet(tmp_path / "robust.parquet")
    assert set(df["sample"]) >= {-1, 0, 1, 2, -2, -4}
    assert {"vehicle.cn_scale", THRUST["path"], "gm_low_db", "pm_deg"} <= set(df)
    s = res.summary
    assert s["points"] >= 6 and s["times_s"][-1] > 150.0  # both stages' burns
    assert [v["name"] for v in res.verdicts] == ["low gain margin", "high gain margin",
                                                  "phase margin", "delay margin"]
    # the worst-case models against the nonlinear 6-DoF with those values: within 2 % over
    # the first second (the frozen model drifts from the time-varying flight beyond)
    assert res.frozen and all(r["error"] < 0.02 for f in res.frozen for r in f["table"]
                              if r["dt_s"] <= 1.0)
    assert res.rerun is not None and res.rerun.summary
    worst = json.loads((tmp_path / "worst_cases.json").read_text())
    assert worst and set(worst[0]) >= {"time_s", "margin", "value", "nominal", "parameters"}


def test_fast_fields_inside_the_box_are_the_validated_scenario():
    """The worst-case search's vectors skip the validation per vector (``with_box_values``):
    the scenario is field for field the validated one (``with_values``), its bound reference
    has the same p, and a vector outside the box or a non-fast field takes ``with_values``."""
    from engine.robust.family import Family
    from engine.robust.parameters import uncertain_parameters, with_box_values, with_values

    data = short_example()
    data["robust"] = {"parameters": [
        {"path": "vehicle.cn_scale", "mode": "absolute",
         "distribution": {"kind": "uniform", "low": 0.8, "high": 1.2}}, THRUST,
        {"path": "gnc.actuator.natural_frequency_rad_s",
         "distribution": {"kind": "uniform", "low": 0.8, "high": 1.2}},
        {"path": "gnc.autopilot.pitch.kp[0]",
         "distribution": {"kind": "uniform", "low": 0.8, "high": 1.2}},
        {"path": "gnc.autopilot.delay_s", "mode": "absolute",
         "distribution": {"kind": "uniform", "low": 0.0, "high": 0.025}}]}
    scn = scenario_from_dict(data)
    params = uncertain_parameters(scn)
    fam = Family.of(scn, params, [30.0], short_trajectory())
    lo, hi = np.array([p.low for p in params]), np.array([p.high for p in params])
    theta = lo + np.array([0.3, 0.9, 0.5, 0.1, 0.7]) * (hi - lo)
    vals = dict(zip(fam.paths, map(float, theta), strict=True))
    direct = with_box_values(scn, vals)
    assert direct.model_dump() == with_values(scn, vals).model_dump()
    assert direct.model_dump() != scn.model_dump()
    got, ref = fam._bound(theta)
    assert fam._box and got.model_dump() == direct.model_dump()
    validated = Family.of(scn, params, [30.0], short_trajectory())
    validated._box = False  # every vector validated, as before
    again = validated._bound(theta)[1].params
    assert again.keys() == ref.params.keys()
    for i, p in ref.params.items():
        np.testing.assert_array_equal(again[i], p)
    # vectors that differ in the autopilot's fields share one analytic model, not its autopilot
    kp = theta.copy()
    kp[3] = hi[3]
    (m1, a1), (m2, a2) = fam.models(np.stack([theta, kp]), [0])[0]
    (m3, a3), = validated.models(kp[None], [0])[0]
    assert m1.A is m2.A and m1.info is not m2.info
    np.testing.assert_array_equal(m3.A, m2.A)
    assert a2 == a3 and a1 != a2
    # a vector that differs in the actuator's bandwidth: its scenario written from the last
    # vector's (one field) is the validated one, and so is its p (the last one's); it shares
    # the point's planes, and its model equals the one the plant functions of its own
    # scenario give (``point_model``)
    from engine.robust.family import ValuesBuilder, point_model

    act = kp.copy()
    act[2] = lo[2]
    (m4, _), = fam.models(act[None], [0])[0]
    own = dict(zip(fam.paths, map(float, act), strict=True))
    assert fam._bound(act)[0].model_dump() == with_values(scn, own).model_dump()
    for i, p in validated._bound(act)[1].params.items():  # p taken from the last vector's
        np.testing.assert_array_equal(fam._bound(act)[1].params[i], p)
    assert len(fam._frames) == 1 and len(fam._plants) == 2
    s5, r5 = validated._bound(act)
    m5, _ = point_model(s5, ValuesBuilder(r5), 0, fam.axes)
    for k in "ABCD":
        np.testing.assert_allclose(getattr(m4, k), getattr(m5, k), rtol=1e-12, atol=1e-12)
    assert m4.info.keys() == m5.info.keys() and not np.allclose(m4.A, m1.A)
    for k, v in m5.info.items():
        assert m4.info[k] == (pytest.approx(v, rel=1e-12) if isinstance(v, float) else v), k
    assert with_box_values(scn, {"vehicle.flexibility.bending[0].mode_shape": 1.0}) is None
    assert not fam._in_box(hi + 1e-9 * (hi - lo))
