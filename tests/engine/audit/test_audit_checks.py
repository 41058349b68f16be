"""Each audit check on a constructed flight that has (or just avoids) its flaw.

The flights are the small two-stage example's phases with chosen samples
(``audit_flights.flight``); every test states why the flaw is physically wrong.
"""

from __future__ import annotations

import json

import numpy as np
from audit_flights import (
    EXAMPLES,
    GRAVITY_TURN,
    R_EQ,
    STAGE2,
    flight,
    scenario,
    small_data,
    whole_flight,
)

from engine.audit import CODES, audit_dicts, audit_flight, counts, has_errors
from engine.audit.finding import Finding
from engine.simulation.sixdof.channels6 import _BASE as SIXDOF_CHANNELS
from engine.summary import summarize

G0 = 9.80665  # standard gravity, the Isp definition's (ISO 80000-3)


def codes(res, severity=None) -> list[str]:
    return [f.code for f in audit_flight(res) if severity is None or f.severity == severity]


def test_nominal_flight_is_clean():
    """The constructed nominal flight (vacuum, 500 km orbit, tanks empty at separations,
    propellant never negative) has nothing to find: a check that fires here is wrong."""
    assert audit_flight(flight(scenario(), whole_flight())) == []


def test_q_without_aerodynamics_is_an_error():
    """'coast to apogee' flies configuration 'kick stage', which has no aerodynamics: at 50 Pa
    drag would act (issue 18's boosted optimum dived at 2 MPa with none), at 5 Pa it is
    below the 10 Pa threshold."""
    scn = scenario()
    dense = flight(scn, whole_flight(), channels={
        "q_Pa": lambda t: np.where((t > 500) & (t < 600), 50.0, 0.0)})
    found = [f for f in audit_flight(dense) if f.code == "no_aero_q"]
    assert len(found) == 1 and found[0].severity == "error" and found[0].channel == "q_Pa"
    assert 500 < found[0].time_s < 600 and "coast to apogee" in found[0].message
    thin = flight(scn, whole_flight(), channels={"q_Pa": lambda t: np.where(t > 500, 5.0, 0.0)})
    assert "no_aero_q" not in codes(thin)
    # the same q in a configuration with aerodynamics ('lift-off') is fine
    ascent = flight(scn, whole_flight(), channels={"q_Pa": lambda t: np.where(t < 100, 4e4, 0)})
    assert "no_aero_q" not in codes(ascent)


def test_negative_propellant_is_an_error():
    """Propellant below zero means the mass flow was integrated past burnout: the vehicle got
    impulse from propellant it never had (issue 18: a solid 2.7 g below zero)."""
    scn = scenario()
    below = flight(scn, whole_flight(), propellant={"kick stage": lambda t: np.where(
        t > 2900, -2.7e-3, 1.0)})
    found = [f for f in audit_flight(below) if f.code == "negative_propellant"]
    assert len(found) == 1 and found[0].severity == "error" and "kick stage" in found[0].message
    tolerance = flight(scn, whole_flight(), propellant={"kick stage": lambda t: np.where(
        t > 2900, -1e-5, 1.0)})  # the integrator's tolerance at a burnout crossing
    assert "negative_propellant" not in codes(tolerance)
    # six 11,765 kg boosters: 1.1 g under is 1.6e-8 of their load (their thrust tables'
    # rounding, the boosted example today); 10 g (1.4e-7) is impulse they did not have
    boosted = scenario(json.loads((EXAMPLES / "boosted_3stage.json").read_text()))
    spans = [(0, 0, 8), (1, 8, 14), (2, 14, 66)]
    for left, found in ((-1.1e-3, False), (-1e-2, True)):
        res = flight(boosted, spans, propellant={"ground-lit boosters": lambda t, v=left:
                                                 np.where(t > 60, v, 100.0)})
        assert ("negative_propellant" in codes(res, "error")) is found, left


def test_jettison_with_propellant_is_an_error():
    """Stage 1 is dropped at 'stage 1 separation' (its phase ends on a 200 s back-up timer
    here): 200 kg of its 9250 kg (2.2 %) thrown away is performance lost and a burning stage
    at separation; 50 kg (0.5 %) is within residuals."""
    scn = scenario()
    wasted = flight(scn, whole_flight(), reasons={GRAVITY_TURN: "back-up timer"},
                    propellant={"stage1": lambda t: np.full_like(t, 200.0)})
    found = [f for f in audit_flight(wasted) if f.code == "jettison_with_propellant"]
    assert len(found) == 1 and found[0].severity == "error"
    assert "stage1" in found[0].message and abs(found[0].time_s - 131) < 1e-9
    residual = flight(scn, whole_flight(), propellant={"stage1": lambda t: np.full_like(t, 50.0)})
    assert "jettison_with_propellant" not in codes(residual)


def test_propellant_left_at_a_cutoff_on_target_is_not_waste():
    """The kick stage is cut when the perigee reaches 495 km (an orbit condition, the open-loop
    stand-in of guidance cutoff): what it keeps is its reserve, not propellant thrown away."""
    res = flight(scenario(), whole_flight(), propellant={"kick stage": lambda t: np.full_like(
        t, 30.0)})
    assert "jettison_with_propellant" not in codes(res)


def test_reentry_between_burns_is_an_error():
    """Stage 2 cuts off at 200 km; a coast that falls to 80 km before the kick burn has
    re-entered (below the 100 km Karman line no orbit survives a revolution). So has a stage
    that dives back under 100 km while it burns (the boosted optimum's SECO-1 at 150 kPa)."""
    scn = scenario()
    coast_alt = {"alt_m": lambda t: np.where((t > 412) & (t < 2717), 80e3 + 0 * t, 200e3)}
    found = [f for f in audit_flight(flight(scn, whole_flight(), channels=coast_alt))
             if f.code == "reentry_between_burns"]
    assert len(found) == 1 and found[0].severity == "error" and found[0].channel == "alt_m"
    dive = {"alt_m": lambda t: np.where(t < 175, 50e3 + t * 500, np.where(t < 412, 40e3,
                                                                            200e3))}
    assert "reentry_between_burns" in codes(flight(scn, whole_flight(), channels=dive))
    high = {"alt_m": lambda t: np.where((t > 412) & (t < 2717), 150e3, 200e3)}
    assert "reentry_between_burns" not in codes(flight(scn, whole_flight(), channels=high))


def test_reentry_window_opens_when_the_flight_first_reaches_space():
    """Stage 1's flight below 100 km comes before the vehicle ever reached space: it is the
    ascent, not a re-entry."""
    alt = {"alt_m": lambda t: np.where(t < 175, 50e3, 200e3)}
    assert "reentry_between_burns" not in codes(flight(scenario(), whole_flight(), channels=alt))


def test_scenario_limits_exceeded():
    """The example states optimization.path.max_q_Pa = 60 kPa and a loads Q-alpha allowable
    of 60 kPa*deg; its structure is sized to them. 70 kPa is an error, 60.3 kPa (+0.5 %,
    between an optimum's nodes) a warning."""
    scn = scenario()
    over = flight(scn, whole_flight(), channels={
        "q_Pa": lambda t: 70e3 * np.exp(-((t - 60) / 20) ** 2),
        "qalpha_Pa_deg": lambda t: 65e3 * np.exp(-((t - 60) / 20) ** 2)})
    found = [f for f in audit_flight(over) if f.code == "limit_exceeded"]
    assert {(f.channel, f.severity) for f in found} == {("q_Pa", "error"),
                                                        ("qalpha_Pa_deg", "error")}
    near = flight(scn, whole_flight(), channels={
        "q_Pa": lambda t: np.where((t > 30) & (t < 100), 60.3e3, 1e3)})
    assert [f.severity for f in audit_flight(near) if f.code == "limit_exceeded"] == ["warning"]


def test_impact_is_an_error_for_an_orbital_mission():
    """The mission targets a 500 km orbit: hitting the ground misses it. Without a target
    (a sounding rocket) the impact is how the flight ends: information."""
    data = small_data()
    ground = [(0, 0, 10), (1, 10, 16), (2, 16, 131)]
    res = flight(scenario(data), ground, status="impact",
                 channels={"alt_m": lambda t: 0 * t, "perigee_alt_m": lambda t: -R_EQ + 1e5})
    assert [f.severity for f in audit_flight(res) if f.code == "impact"] == ["error"]
    data["mission"].pop("target_orbit")
    data.pop("optimization")
    sub = flight(scenario(data), ground, status="impact",
                 channels={"alt_m": lambda t: 0 * t, "perigee_alt_m": lambda t: -R_EQ + 1e5})
    assert [f.severity for f in audit_flight(sub) if f.code == "impact"] == ["info"]


def test_no_orbit_is_an_error():
    """Injection with a 50 km perigee: the payload re-enters within a revolution, whatever
    the simulation's 'completed' says."""
    res = flight(scenario(), whole_flight(), channels={"perigee_alt_m": lambda t: 50e3 + 0 * t})
    found = [f for f in audit_flight(res) if f.code == "no_orbit"]
    assert len(found) == 1 and found[0].severity == "error"


def test_target_missed_is_a_warning():
    """Apogee 900 km against a 500 km target is 80 % off, no dispersion; 510 km is within 5 %."""
    far = flight(scenario(), whole_flight(), channels={"apogee_alt_m": lambda t: 900e3 + 0 * t})
    assert [f.severity for f in audit_flight(far) if f.code == "target_missed"] == ["warning"]
    assert "target_missed" not in codes(flight(scenario(), whole_flight()))


def test_vertical_flight_elements_are_null_and_flagged():
    """A vertical flight has zero angular momentum: r_p = h^2 / (mu (1 + e)) = 0, so the
    perigee altitude reads -R and the apsis function's unbound sentinel 1e12 m stands for the
    apogee (issue 18: 9.99e11 m). Neither is an altitude: the summary gives null."""
    data = small_data()
    data["mission"].pop("target_orbit")
    data.pop("optimization")
    res = flight(scenario(data), [(0, 0, 10)], channels={
        "perigee_alt_m": lambda t: -R_EQ + 0 * t, "apogee_alt_m": lambda t: 1e12 + 0 * t,
        "ecc": lambda t: 1.0 + 0 * t, "alt_m": lambda t: 100.0 * t})
    s = summarize(res)
    for key in ("perigee_alt_m", "apogee_alt_m", "inclination_deg", "sma_m"):
        assert s["injection"][key] is None and s["final"][key] is None
    json.dumps(s, allow_nan=False)
    assert {f["code"] for f in s["audit"]} == {"orbit_undefined"}


def test_unbound_orbit_has_no_apogee():
    """e > 1 (hyperbolic): there is no apogee and no positive semi-major axis; the perigee is
    still defined."""
    res = flight(scenario(), whole_flight(), channels={
        "ecc": lambda t: 1.2 + 0 * t, "apogee_alt_m": lambda t: 1e12 + 0 * t})
    inj = summarize(res)["injection"]
    assert inj["apogee_alt_m"] is None and inj["sma_m"] is None
    assert inj["perigee_alt_m"] == 495e3
    assert "no_orbit" in codes(res, "error")


def _stage2_margin_s(left_kg: float) -> float:
    """Burn time of stage 2's propellant at full thrust: m * Isp * g0 / F (the example's one
    engine, 25.8 kN at 343 s)."""
    return left_kg * 343.0 * G0 / 25_800.0


def _guided(left_kg: float, reason: str = "guidance cutoff", summary=None):
    data = small_data()
    res = flight(scenario(data), whole_flight(), dof=6, reasons={STAGE2: reason},
                 propellant={"stage2": lambda t: np.full_like(t, left_kg)})
    res.guided_phases = (STAGE2,)  # PEG flew stage 2, as the example's gnc section says
    res.summary = summary or {}
    return res


def test_guidance_margin_below_2_s_is_an_error():
    """Reference 001 §14: a guided stage keeps about 3 s of burn at cutoff, so dispersions do
    not deplete it first. 1 kg of stage 2 (0.13 s, the example today) is an error; 80 kg
    (10.4 s) is not."""
    low = [f for f in audit_flight(_guided(1.0)) if f.code == "guidance_margin_low"]
    assert len(low) == 1 and low[0].severity == "error"
    assert f"{_stage2_margin_s(1.0):.2f} s" in low[0].message
    assert "guidance_margin_low" not in codes(_guided(80.0))


def test_guided_flight_without_cutoff_is_an_error():
    """PEG flies stage 2 but the phase ended on burnout: the orbit is whatever the propellant
    gave, not what guidance aimed at."""
    assert "guidance_no_cutoff" in codes(_guided(0.0, reason="burnout of stage2"), "error")


def test_margin_reported_where_nothing_guides_is_an_error():
    """The Monte Carlo example reported 876 s: the unburned propellant of an unguided kick
    stage. Without guidance there is no guidance margin to report."""
    data = small_data()
    data["gnc"]["guidance"]["phases"] = []  # open loop, as the Monte Carlo example flies
    res = flight(scenario(data), whole_flight(), dof=6)
    res.summary = {"guidance_margin_s": 876.0}
    assert "guidance_margin_unguided" in codes(res, "error")
    res.summary = {"guidance_margin_s": None}
    assert "guidance_margin_unguided" not in codes(res)


def test_tvc_at_its_rate_limit_too_long_is_an_error():
    """Saturated, the loop is not the linear one whose margins were designed (reference 000
    §4). Stage 2 at its 40 deg/s rate limit for 10 % of its burn is an error, a 2 % transient
    is not; the deflection stop (6 deg) likewise."""
    extra = SIXDOF_CHANNELS
    spans = whole_flight()

    def at_limit(share, name, value):
        def f(t):
            t0, t1 = 175.0, 412.0
            return np.where((t >= t0) & (t < t0 + share * (t1 - t0)), value, 0.0)
        return {name: f}

    res = flight(scenario(), spans, dof=6, per_phase=201, extra=extra,
                 channels=at_limit(0.10, "tvc_rate_pitch_deg_s", 40.0))
    found = [f for f in audit_flight(res) if f.code == "tvc_rate_saturation"]
    assert len(found) == 1 and found[0].channel == "tvc_rate_pitch_deg_s"
    assert "'stage 2'" in found[0].message
    short = flight(scenario(), spans, dof=6, per_phase=201, extra=extra,
                   channels=at_limit(0.02, "tvc_rate_pitch_deg_s", -40.0))
    assert "tvc_rate_saturation" not in codes(short)
    stop = flight(scenario(), spans, dof=6, per_phase=201, extra=extra,
                  channels=at_limit(0.10, "tvc_yaw_deg", -6.0))
    assert "tvc_deflection_saturation" in codes(stop, "error")


def test_tvc_past_its_stop_is_an_error():
    """The stop is mechanical: 6.04 deg against a 6 deg stop (issue 18) means the actuator
    model let the engine swing further than the hardware can."""
    res = flight(scenario(), whole_flight(), dof=6)
    res.summary = {"max_tvc_deflection_deg": 6.04}
    assert "tvc_beyond_stop" in codes(res, "error")
    res.summary = {"max_tvc_deflection_deg": 6.0}
    assert "tvc_beyond_stop" not in codes(res)


def test_findings_are_json_errors_first_with_known_codes():
    """summary.json holds the findings as plain dicts, errors first; every code is listed in
    CODES (Monte Carlo counts each one)."""
    res = flight(scenario(), whole_flight(), status="completed", channels={
        "perigee_alt_m": lambda t: 50e3 + 0 * t,
        "q_Pa": lambda t: np.where((t > 500) & (t < 600), 50.0, 0.0),
        "apogee_alt_m": lambda t: 400e3 + 0 * t})
    found = audit_dicts(res)
    assert json.loads(json.dumps(found)) == found
    assert [f["severity"] for f in found] == sorted(
        (f["severity"] for f in found), key=["error", "warning", "info"].index)
    assert {f["code"] for f in found} <= set(CODES) and has_errors(found)
    assert counts(found)["by_code"]["no_aero_q"] == 1
    assert Finding("info", "x", "y", float("nan")).as_dict()["time_s"] is None


def test_a_run_stopped_at_max_duration_is_a_slice_not_a_missed_orbit():
    """Stopped by mission.max_duration_s during stage 1, the flight has no injection: the audit
    says the run is truncated (a warning) rather than 'no orbit' (an error)."""
    res = flight(scenario(), [(0, 0, 10), (1, 10, 16), (2, 16, 60)], status="max_duration",
                 channels={"perigee_alt_m": lambda t: -R_EQ + 1e5 + 0 * t})
    assert codes(res) == ["truncated"] and codes(res, "warning") == ["truncated"]


def test_a_run_stopped_mid_phase_separates_nothing():
    """The end event of a phase stopped by the mission's time limit lists the phase's drops,
    but nothing separated: no jettison finding, and no 'guidance never cut off' for a guided
    phase the run never reached."""
    res = flight(scenario(), [(0, 0, 10), (1, 10, 16), (2, 16, 60)], status="max_duration",
                 dof=6, reasons={2: "maximum mission duration"},
                 propellant={"stage1": lambda t: np.full_like(t, 5000.0)})
    res.summary = {}
    assert codes(res) == ["truncated"]
