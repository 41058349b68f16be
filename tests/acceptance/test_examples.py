"""Every bundled example, flown as shipped over the whole mission, meets its own requirements.

Each example is flown once per module in 3-DoF and once in 6-DoF (closed loop: autopilot, TVC,
PEG where the scenario guides), and each run is checked as an engineer reads it:
- the example's own ``requirements`` (injection windows, max q, propellant reserves), through
  the engine's requirement evaluation;
- every booster group burns out before it is jettisoned (at most 0.1 % of its propellant left);
- a PEG-guided run keeps a guidance margin of at least 2 s of burn at cutoff (reference 001
  §14: the margin that covers the dispersions of the guided stage);
- the TVC stays under its rate limit outside the transients that follow a phase start
  (staging, guidance engagement), and at the rate limit for at most 5 % of a powered phase;
- the flight audit (``engine.audit``) finds no error in either run (issue 18: "has an audit
  with no error"), among them a TVC deflection past its gimbal stop.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import engine
from engine.audit import audit_flight
from engine.requirements import evaluate_all

EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "examples").glob("*.json"))
TRANSIENT_S = 5.0  # after a phase start: staging and guidance engagement transients
MIN_GUIDANCE_MARGIN_S = 2.0


@pytest.fixture(scope="module", params=EXAMPLES, ids=[p.stem for p in EXAMPLES])
def example(request):
    return engine.load_scenario(str(request.param))


@pytest.fixture(scope="module")
def runs(example):
    return {3: engine.simulate(example), 6: engine.simulate6(example)}


def _guided(scn) -> bool:
    return any(g.mode == "peg" for g in scn.gnc.guidance.phases)


@pytest.mark.parametrize("dof", [3, 6])
def test_own_requirements_met(example, runs, dof):
    assert example.requirements, f"{example.name}: no requirements"
    res = runs[dof]
    assert res.summary["status"] == "completed"
    failed = [(v.name, v.values, v.margin) for v in evaluate_all(example.requirements, res)
              if not v.passed]
    assert not failed, f"{example.name} {dof}-DoF: {failed}"


@pytest.mark.parametrize("dof", [3, 6])
def test_audit_has_no_error(example, runs, dof):
    errors = [(f.code, f.message) for f in audit_flight(runs[dof]) if f.severity == "error"]
    assert not errors, f"{example.name} {dof}-DoF: {errors}"


@pytest.mark.parametrize("dof", [3, 6])
def test_boosters_burn_out_before_jettison(example, runs, dof):
    left = runs[dof].summary["propellant_remaining_kg"]
    for el in example.vehicle.elements:
        if el.kind == "booster_group":
            loaded = el.propellant_mass_kg * el.count
            assert left[el.name] <= 1e-3 * loaded, (el.name, left[el.name])


def test_guidance_margin(example, runs):
    if not _guided(example):
        pytest.skip("no phase guided by PEG")
    margin = runs[6].summary["guidance_margin_s"]
    assert margin is not None and margin >= MIN_GUIDANCE_MARGIN_S, margin


def test_tvc_rate_under_limit_outside_transients(example, runs):
    df = runs[6].to_pandas()
    limit = example.gnc.actuator.rate_limit_deg_s
    rate = np.max(np.abs(df[["tvc_rate_pitch_deg_s", "tvc_rate_yaw_deg_s"]].to_numpy()), axis=1)
    checked = 0
    for _, g in df.groupby("phase_index"):
        r = rate[g.index]
        t = g["time_s"].to_numpy()
        if len(t) < 20 or not np.any(r > 0):
            continue
        late = t > t[0] + TRANSIENT_S
        assert np.mean(r >= 0.999 * limit) <= 0.05, (t[0], np.mean(r >= 0.999 * limit))
        assert not np.any(r[late] >= 0.999 * limit), (t[0], float(r[late].max()))
        checked += 1
    assert checked, "no powered, gimballed phase recorded"


def test_a_burn_after_a_coast_lights_oriented(example, runs):
    """A stage that lights after a coast is already pointing where its burn starts (the coast
    tracks the burn's attitude): an unguided kick stage that lit 24-39 deg off, held inertially
    through its coast, swung +-55 deg for 10 s under reaction control, spending its burn off
    the velocity (6-DoF; attitude errors within 5 deg over the first 5 s of the burn)."""
    res, phases = runs[6], example.mission.phases
    err = np.maximum(np.abs(res.channel("att_err_pitch_deg")), np.abs(res.channel("att_err_yaw_deg")))
    for i in range(1, len(phases)):
        if not phases[i].burning or phases[i - 1].burning:
            continue
        rows = np.nonzero(res.phase_index == i)[0]
        if not rows.size:
            continue
        first = rows[res.time_s[rows] <= res.time_s[rows[0]] + TRANSIENT_S]
        assert err[first].max() < 5.0, (phases[i].name, float(err[first].max()))


def test_peg_engages_without_a_step(example, runs):
    """Where PEG takes over from an open-loop phase, the commanded axis passes onto its first
    direction over ``gnc.guidance.engagement_blend_s`` instead of stepping onto it (6-DoF):
    stepping, the small example's command reached 31.9 deg against the 6 deg stop. The
    smoothstep blend asks for at most 6 theta / T^2 of angular acceleration over an angle theta
    in T s, so an example whose engagement turns farther blends longer (boosted: 8 s). TVC
    command within 1 deg over the first 10 s of the engagement."""
    from engine.gnc.peg_onboard import peg_phases

    guided = peg_phases(example)
    engaging = [i for i in guided if i - 1 not in guided]
    if not engaging:
        pytest.skip("no phase guided by PEG")
    res = runs[6]
    cmd = np.maximum(np.abs(res.channel("tvc_cmd_pitch_deg")), np.abs(res.channel("tvc_cmd_yaw_deg")))
    for i in engaging:
        rows = np.nonzero(res.phase_index == i)[0]
        first = rows[res.time_s[rows] <= res.time_s[rows[0]] + 10.0]
        assert cmd[first].max() < 1.0, (example.mission.phases[i].name, float(cmd[first].max()))
