"""Engine failures (``mission.failures``, ``engine.vehicle.failures``): an engine-out of a
two-engine stage against the closed forms in 3-DoF and 6-DoF, a failure at an event, PEG
re-targeting on a degraded upper stage, and the validation errors with their field paths."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from builders import G0, one_stage

from engine.simulation.run import Simulator
from engine.spec import ScenarioError, scenario_from_dict
from engine.vehicle.failures import FAILURE_RAMP_S
from engine.vehicle.model import N_KINEMATIC, VehicleModel

EXAMPLE = Path(__file__).resolve().parents[3] / "examples" / "small_launcher_2stage.json"
F, ISP, DRY, PROP, T_FAIL = 1.5e5, 280.0, 2000.0, 6000.0, 30.0


def _two_engines(failure: dict | None = None, phases=None) -> dict:
    """One stage of two 75 kN engines on a flat Earth under constant gravity, flown
    vertically without air, with ``failure`` as mission.failures[0]."""
    data = one_stage(
        thrust=F,
        isp=ISP,
        dry=DRY,
        prop=PROP,
        planet={"model": "flat"},
        gravity="constant",
        phases=phases,
    ).model_dump(mode="json")
    data["vehicle"]["elements"][0]["engines"] = [
        {"count": 2, "thrust_vac_N": F / 2, "isp_vac_s": ISP}
    ]
    data["mission"]["failures"] = [failure] if failure else []
    return data


def _closed_form(t, t_fail):
    """Propellant, thrust and vertical speed of the engine-out stage at times t.

    Flow: mdot = F / (Isp g0) before the failure, half after it (an engine of two: thrust and
    flow add over independent nozzles, Sutton & Biblarz, Rocket Propulsion Elements, 9th ed.,
    ch. 2, the thrust equation per nozzle), the loss ramping linearly over FAILURE_RAMP_S (so 3/4 of the flow on average
    across the ramp). Speed: at constant Isp the rocket equation holds whatever the flow's
    schedule (dv = -v_e dm / m - g dt): v = v_e ln(m0 / m) - g0 t (Sutton sec. 4.3)."""
    ve, tau = ISP * G0, FAILURE_RAMP_S
    mdot = F / ve
    s = np.clip((t - t_fail) / tau, 0.0, 1.0)
    burned = np.where(
        t <= t_fail,
        mdot * t,
        mdot * t_fail
        + mdot * np.minimum(t - t_fail, tau)
        - 0.25 * mdot * np.minimum(t - t_fail, tau) ** 2 / tau
        + 0.5 * mdot * np.maximum(t - t_fail - tau, 0.0),
    )
    m = DRY + PROP - burned
    return PROP - burned, F * (1 - 0.5 * s), ve * np.log((DRY + PROP) / m) - G0 * t


def _check_engine_out(res, t_fail, tol):
    t, prop = res.time_s, res.states[:, N_KINEMATIC]
    keep = prop > 0
    left, thrust, v = _closed_form(t[keep], t_fail)
    assert np.max(np.abs(prop[keep] - left)) < tol * PROP
    assert np.max(np.abs(res.channel("thrust_N")[keep] - thrust)) < tol * F
    assert np.max(np.abs(res.channel("v_I_z_m_s")[keep] - v)) < tol * np.max(np.abs(v))
    after = keep & (t > t_fail + FAILURE_RAMP_S)
    assert np.count_nonzero(after) > 10 and np.allclose(res.channel("thrust_N")[after], F / 2)


@pytest.mark.parametrize("compiled", [False, True], ids=["interpreted", "compiled"])
def test_engine_out_of_two_halves_thrust_and_flow_from_its_time_3dof(compiled):
    """3-DoF, on the interpreted CasADi functions and on their generated C: from 30 s the
    stage flies on one engine; thrust channel, propellant and speed follow the closed form
    to 1e-9, and the burn lasts the closed form's time. The event and the audit's warning
    record the failure with the 75 kN lost."""
    data = _two_engines(
        {"name": "engine 1 out", "element": "stage", "engine": 1, "at": {"time_s": T_FAIL}}
    )
    data["simulation"]["compiled"] = compiled
    res = Simulator(scenario_from_dict(data)).run()
    assert res.stats["compiled"] is compiled
    _check_engine_out(res, T_FAIL, 1e-9)
    mdot = F / (ISP * G0)
    t_burnout = (
        T_FAIL + FAILURE_RAMP_S + (PROP - mdot * (T_FAIL + 0.75 * FAILURE_RAMP_S)) / (mdot / 2)
    )
    assert res.time_s[-1] == pytest.approx(t_burnout, abs=1e-6)
    ev = [e for e in res.events if e["kind"] == "failure"]
    assert [(e["name"], e["time_s"], e["thrust_lost_N"]) for e in ev] == [
        ("failure: engine 1 out", T_FAIL, F / 2)
    ]
    found = [f for f in res.summary["audit"] if f["code"] == "engine_failure"]
    assert (
        len(found) == 1 and found[0]["severity"] == "warning" and "75.0 kN" in found[0]["message"]
    )


def test_failure_at_an_event_happens_at_the_event_time():
    """A failure tied to a phase-end event fails when that event fires (20 s here), with
    the same closed form; half thrust (thrust_fraction 0.5) of both engines is the engine-out
    of one, and the failure can be spared (probability 0: no loss, no event)."""
    phases = [
        {
            "name": "first",
            "configuration": "all",
            "burning": ["stage"],
            "attitude": {"law": "vertical"},
            "end": {"condition": {"kind": "time", "value": 20.0}},
            "event": {"name": "mark"},
        },
        {
            "name": "second",
            "configuration": "all",
            "burning": ["stage"],
            "attitude": {"law": "vertical"},
            "end": {"condition": {"kind": "burnout", "element": "stage"}},
        },
    ]
    data = _two_engines(
        {"name": "at mark", "element": "stage", "engine": 0, "at": {"event": "mark"}}, phases
    )
    res = Simulator(scenario_from_dict(data)).run()
    _check_engine_out(res, 20.0, 1e-9)
    assert [e["phase"] for e in res.events if e["kind"] == "failure"] == ["second"]
    data["mission"]["failures"] = [
        {
            "name": "both at half",
            "element": "stage",
            "engine": 0,
            "at": {"event": "mark"},
            "thrust_fraction": 0.5,
        },
        {
            "name": "other half",
            "element": "stage",
            "engine": 1,
            "at": {"event": "mark"},
            "thrust_fraction": 0.5,
        },
    ]
    scn = scenario_from_dict(data)
    p = VehicleModel(scn).nominal_params()
    L = VehicleModel(scn).layout
    assert p[L.f(0, "thrust_loss")] + p[L.f(1, "thrust_loss")] == pytest.approx(0.5)
    data["mission"]["failures"] = [data["mission"]["failures"][0] | {"probability": 0.0}]
    spared = Simulator(scenario_from_dict(data)).run()
    assert not [e for e in spared.events if e["kind"] == "failure"]
    assert np.allclose(spared.channel("thrust_N")[spared.states[:, N_KINEMATIC] > 0], F)


def _sixdof_two_engines(compiled: bool):
    """The sounding rocket's body, its motor replaced by two liquid 75 N engines (1/1000 of
    the 3-DoF stage), flat Earth, constant gravity, 6 s; its failure at 1.003 s (off the
    sub-step grid)."""
    from sounding import sounding_rocket

    data = sounding_rocket(aero=False).model_dump(mode="json")
    data["environment"] = {"planet": {"model": "flat"}, "gravity": {"model": "constant"}}
    el = data["vehicle"]["elements"][0]
    el.update(
        {
            "solid_motor": None,
            "dry_mass_kg": DRY / 1000,
            "propellant_mass_kg": PROP / 1000,
            "engines": [{"count": 2, "thrust_vac_N": F / 2000, "isp_vac_s": ISP}],
        }
    )
    data["mission"]["max_duration_s"] = 6.0
    data["mission"]["failures"] = [
        {"name": "out", "element": "motor", "engine": 0, "at": {"time_s": 1.003}}
    ]
    data["simulation"]["compiled"] = compiled
    return scenario_from_dict(data)


def _check_sixdof(res, t_fail):
    """Thrust and propellant of a 6-DoF engine-out against ``_closed_form`` (scaled)."""
    t, prop = res.time_s, res.states[:, N_KINEMATIC]
    left, thrust, _ = _closed_form(t, t_fail)
    assert np.allclose(res.channel("thrust_N"), thrust / 1000, rtol=1e-9, atol=0)
    assert np.max(np.abs(prop - left / 1000)) < 1e-9 * PROP / 1000


def test_engine_out_in_sixdof_follows_the_same_closed_form():
    """6-DoF (fixed RK4 sub-steps ending on the ramp's corners): the engine-out of
    ``_sixdof_two_engines``, thrust and propellant to 1e-9."""
    from engine.simulation.sixdof.run import Simulator6

    scn = _sixdof_two_engines(False)
    sim = Simulator6(scn)
    res = sim.result(sim.run_batch(VehicleModel(scn).nominal_params()[:, None], record=True), 0)
    _check_sixdof(res, 1.003)
    assert [e["name"] for e in res.events if e["kind"] == "failure"] == ["failure: out"]


def test_sixdof_compiled_lanes_fly_each_sample_s_own_failure_time():
    """The batched 6-DoF on its generated C (SIMD lanes, four samples): each sample's failure
    time is its own entry of p (a dispersed failure time on the fast path), the last one's
    never comes; each lane meets the closed form (about 5 s of compiling)."""
    from engine.simulation.sixdof.run import Simulator6

    scn = _sixdof_two_engines(True)
    L = VehicleModel(scn).layout
    p = np.tile(VehicleModel(scn).nominal_params()[:, None], (1, 4))
    times = [1.003, 2.0, 3.5, 1e20]
    p[L.f(0, "t_s"), :] = times
    sim = Simulator6(scn)
    batch = sim.run_batch(p, record=True)
    assert batch.stats["compiled"] is True
    for j, t_fail in enumerate(times):
        res = sim.result(batch, j)
        _check_sixdof(res, t_fail)
        assert len([e for e in res.events if e["kind"] == "failure"]) == (j < 3)


def test_peg_retargets_after_an_upper_stage_engine_drops_to_90_percent():
    """The two-stage example's upper stage (PEG from 170 km) keeps 90 % thrust from 400 s,
    12 s before its nominal cutoff. At one Isp the same velocity gain takes the same
    propellant (rocket equation), so PEG, seeing the reduced thrust and flow, burns the rest
    1/0.9 times longer (to 0.1 s, the longer burn's gravity loss aside) to the same orbit
    (1 km), and the guidance margin (propellant left, in seconds of nominal flow) drops."""
    data = json.loads(EXAMPLE.read_text())
    data["simulation"] = {"compiled": False}
    nominal = Simulator(scenario_from_dict(data)).run()
    data["mission"]["failures"] = [
        {
            "name": "upper at 90",
            "element": "stage2",
            "engine": 0,
            "at": {"time_s": 400.0},
            "thrust_fraction": 0.9,
        }
    ]
    failed = Simulator(scenario_from_dict(data)).run()

    def cutoff(res):
        ev = next(e for e in res.events if e["name"] == "stage 2 separation")
        j = int(np.searchsorted(res.time_s, ev["time_s"]))
        return ev["time_s"], res.channel("perigee_alt_m")[j], res.channel("apogee_alt_m")[j]

    t_nom, rp_nom, ra_nom = cutoff(nominal)
    t_f, rp_f, ra_f = cutoff(failed)
    assert t_f == pytest.approx(400.0 + (t_nom - 400.0) / 0.9, abs=0.1)
    assert abs(rp_f - rp_nom) < 1e3 and abs(ra_f - ra_nom) < 1e3
    m_nom, m_f = nominal.summary["guidance_margin_s"], failed.summary["guidance_margin_s"]
    assert 0 < m_f < m_nom
    assert "engine_failure" in {f["code"] for f in failed.summary["audit"]}


def test_sixdof_peg_retargets_after_an_upper_stage_engine_drops_to_half_thrust():
    """6-DoF, the two-stage example (its upper stage on PEG), one batch of two samples: the
    nominal (its failure time beyond the flight) and the upper stage at 50 % thrust from
    390 s, 22 s before its nominal cutoff. At one Isp the same velocity gain takes the same
    propellant (rocket equation, Sutton & Biblarz, Rocket Propulsion Elements, 9th ed.,
    sec. 4.1), so the cutoff comes at t_f + (t_nom - t_f) / 0.5 at the earliest; the longer
    burn's gravity loss makes it later (0.65 s measured; bound 1.5 s). PEG still reaches the
    target orbit (2 km, 0.02 deg, as the nominal closed-loop test), and the guidance margin
    (propellant left, in seconds of nominal flow) drops by exactly that extra burn's
    propellant: 0.5 (t_cut - t_bound) (mass conservation, 0.01 s)."""
    from engine.simulation.sixdof.run import Simulator6

    data = json.loads(EXAMPLE.read_text())
    t_fail, frac = 390.0, 0.5
    data["mission"]["failures"] = [{"name": "upper at half", "element": "stage2",
                                    "engine": 0, "at": {"time_s": t_fail},
                                    "thrust_fraction": frac}]
    scn = scenario_from_dict(data)
    model = VehicleModel(scn)
    p = np.tile(model.nominal_params()[:, None], (1, 2))
    p[model.layout.f(0, "t_s"), 0] = 1e20  # sample 0: the failure never comes
    sim = Simulator6(scn, compiled=False)
    batch = sim.run_batch(p, record=True)
    target = next(pg.target for pg in scn.gnc.guidance.phases if pg.mode == "peg")
    out = []
    for s in range(2):
        res = sim.result(batch, s)
        cut = [e for e in res.events if e["reason"] == "guidance cutoff"][-1]
        j = int(np.nonzero(np.isclose(res.time_s, cut["time_s"]))[0][-1])
        assert abs(res.channel("perigee_alt_m")[j] - target.perigee_alt_m) < 2000.0
        assert abs(res.channel("apogee_alt_m")[j] - target.apogee_alt_m) < 2000.0
        assert abs(res.channel("inc_deg")[j] - target.inclination_deg) < 0.02
        failed = [e["name"] for e in res.events if e["kind"] == "failure"]
        assert failed == ([] if s == 0 else ["failure: upper at half"])
        out.append((cut["time_s"], res.summary["guidance_margin_s"]))
    (t_nom, m_nom), (t_cut, m_f) = out
    t_bound = t_fail + (t_nom - t_fail) / frac
    assert t_bound < t_cut < t_bound + 1.5
    assert 0 < m_f < m_nom
    assert m_nom - m_f == pytest.approx(frac * (t_cut - t_bound), abs=0.01)


@pytest.mark.parametrize(
    ("failure", "path"),
    [
        ({"element": "nope"}, "mission.failures[0].element"),
        ({"engine": 2}, "mission.failures[0].engine"),
        ({"thrust_fraction": 1.5}, "mission.failures[0].thrust_fraction"),
        ({"thrust_fraction": -0.1}, "mission.failures[0].thrust_fraction"),
        ({"at": {"event": "no such event"}}, "mission.failures[0].at.event"),
        ({"at": {}}, "mission.failures[0].at"),
        ({"probability": 2.0}, "mission.failures[0].probability"),
    ],
)
def test_invalid_failures_name_their_field(failure, path):
    data = _two_engines(
        {"name": "f", "element": "stage", "engine": 0, "at": {"time_s": 1.0}} | failure
    )
    with pytest.raises(ScenarioError) as err:
        scenario_from_dict(data)
    assert any(str(p).startswith(path) for p in err.value.problems), err.value.problems


def test_peg_stage_with_its_engine_out_falls_back_to_an_impact_finding():
    """The example's upper stage loses its only engine at 300 s, in the PEG phase: guidance
    has nothing to steer, the stage falls back, and the flight ends in an impact (status and
    audit), not in an exception of the guidance (which needs |r| above the equatorial radius,
    crossed before the impact at 70 deg of latitude)."""
    data = json.loads(EXAMPLE.read_text())
    data["simulation"] = {"compiled": False}
    data["mission"]["failures"] = [
        {"name": "upper out", "element": "stage2", "engine": 0, "at": {"time_s": 300.0}}
    ]
    res = Simulator(scenario_from_dict(data)).run()
    assert res.status == "impact"
    assert {"impact", "engine_failure"} <= {f["code"] for f in res.summary["audit"]}
