"""The pitch kick's rate-shaped onset (``engine.gnc.attitude_laws.kick_angle``).

A commanded pitch rate that steps from 0 at the kick's start asks the autopilot for an
unbounded angular acceleration (the boosted example's optimum flown in 6-DoF held its TVC at the
8 deg stop for 5 % of the kick). The law ramps the rate in and out along cosines; these tests
check the commanded attitude, taken from the vehicle axis the phase's attitude law gives, against
the closed form of that rate profile integrated by hand, and against a quadrature of the rate.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import quad

from engine.dynamics.params import ParamLayout
from engine.gnc.attitude_laws import (
    angles_from_axis,
    attitude_law,
    kick_angle,
    kick_onset_s,
    kick_rate_to_reach,
)
from engine.spec import scenario_from_dict
from engine.vehicle.model import VehicleModel
from tests.support.scenarios import small

T_START = 8.0


def _step(tau: float, onset: float) -> float:
    """The cosine ramp from 0 to 1 over [0, onset] (a unit step at onset 0)."""
    if tau <= 0:
        return 0.0
    return 1.0 if tau >= onset else 0.5 * (1 - math.cos(math.pi * tau / onset))


def _rate_profile(tau: float, rate: float, kick: float, onset: float) -> float:
    """The stated rate: rate (S(tau) - S(tau - kick / rate)), S the cosine ramp; it rises as
    (1 - cos(pi tau / onset)) / 2 of ``rate``, holds, and falls to 0 at kick / rate + onset."""
    return rate * (_step(tau, onset) - _step(tau - kick / rate, onset))


def _closed_form(tau: float, rate: float, kick: float, onset: float) -> float:
    """The integral of ``_rate_profile`` by hand, for a hold of kick / rate - onset >= 0:
    rate (tau/2 - onset/(2 pi) sin(pi tau/onset)) while rising, rate (tau - onset/2) during the
    hold, kick - (the rising form at the time left) while falling, kick after."""
    end = kick / rate + onset

    def rising(s: float) -> float:
        return rate * (s / 2 - onset / (2 * math.pi) * math.sin(math.pi * s / onset))

    if tau <= onset:
        return rising(tau)
    if tau <= end - onset:
        return rate * (tau - onset / 2)
    if tau <= end:
        return kick - rising(end - tau)
    return kick


@pytest.fixture(scope="module")
def kick_phase():
    """The small example's pitch-over (6 s, ends by time) with the attitude law as a function
    of the time since the phase's start: (scenario, phase index, pitch(tau) in rad)."""
    scn = scenario_from_dict(small())
    i = next(k for k, ph in enumerate(scn.mission.phases) if ph.attitude.law == "kick")
    model = VehicleModel(scn)
    L: ParamLayout = model.layout
    t = ca.SX.sym("t")
    p = ca.DM(model.nominal_params())
    law = scn.mission.phases[i].attitude
    p[L.ph("t_start_s")] = T_START
    p[L.ph("kick_rad")] = math.radians(law.kick_deg)
    p[L.ph("kick_rate_rad_s")] = math.radians(law.rate_deg_s)
    c_il = ca.DM.eye(3)
    u = attitude_law(scn, model, i, t, ca.DM.zeros(model.n_states), p, c_il, ca.DM.zeros(3), 0.0)
    pitch, _ = angles_from_axis(c_il, u[0:3])
    f = ca.Function("pitch", [t], [pitch])
    return scn, i, lambda tau: float(f(T_START + tau))


def test_the_example_kick_reaches_its_angle_at_the_phase_end(kick_phase):
    scn, i, pitch = kick_phase
    ph = scn.mission.phases[i]
    law, duration = ph.attitude, ph.end.condition.value
    onset = kick_onset_s(ph)
    assert onset > 0
    # the example states the rate that ends the pitch-over with the phase
    assert math.radians(law.rate_deg_s) == pytest.approx(
        kick_rate_to_reach(math.radians(law.kick_deg), duration, onset))
    assert math.pi / 2 - pitch(duration) == pytest.approx(math.radians(law.kick_deg), abs=1e-9)


def test_the_commanded_rate_is_continuous_at_the_kick_start(kick_phase):
    """The vertical rise before the kick commands no rate; the kick's rate starts at 0 and
    rises as rate (pi tau / onset)^2 / 4, with no jump at tau = 0."""
    scn, i, pitch = kick_phase
    ph = scn.mission.phases[i]
    rate, onset = math.radians(ph.attitude.rate_deg_s), kick_onset_s(ph)
    h = 1e-4
    assert pitch(0.0) == pytest.approx(math.pi / 2, abs=1e-12)
    assert abs(pitch(h) - pitch(0.0)) / h < 1e-5 * rate
    for tau in (0.05, 0.2, 0.5):
        fd = -(pitch(tau + h) - pitch(tau - h)) / (2 * h)
        assert fd == pytest.approx(_rate_profile(tau, rate, math.radians(ph.attitude.kick_deg),
                                                 onset), rel=1e-5)
        assert fd < rate * (math.pi * tau / onset) ** 2 / 4 * 1.001


def test_the_pitch_over_is_the_closed_form_integral_of_its_rate(kick_phase):
    """From the law through the vehicle axis: the pitch-over angle against the closed form, and
    the closed form against a quadrature of the stated rate profile, over the whole kick."""
    scn, i, pitch = kick_phase
    ph = scn.mission.phases[i]
    kick, rate = math.radians(ph.attitude.kick_deg), math.radians(ph.attitude.rate_deg_s)
    onset = kick_onset_s(ph)
    end = kick / rate + onset
    for tau in np.linspace(0.0, end + 1.0, 29):
        exact = _closed_form(tau, rate, kick, onset)
        numeric, _ = quad(_rate_profile, 0.0, tau, args=(rate, kick, onset),
                          points=[onset, end - onset, end], limit=200)
        assert exact == pytest.approx(numeric, abs=1e-10)
        assert math.pi / 2 - pitch(tau) == pytest.approx(exact, abs=1e-9)


def test_overlapping_ramps_and_a_rate_step_still_reach_the_angle():
    """A kick shorter than two onsets never holds its rate, and onset 0 is the stepped law
    min(rate tau, kick); both end on the kick angle at kick / rate + onset."""
    kick, rate = math.radians(5.0), math.radians(4.0)
    for onset in (0.0, 3.0):
        end = kick / rate + onset
        for tau in (end, end + 2.0):
            assert float(kick_angle(tau, kick, rate, onset)) == pytest.approx(kick, abs=1e-12)
        if onset == 0:
            assert float(kick_angle(0.5, kick, rate, onset)) == pytest.approx(rate * 0.5)
        else:
            mid, _ = quad(_rate_profile, 0.0, 0.5 * end, args=(rate, kick, onset))
            assert float(kick_angle(0.5 * end, kick, rate, onset)) == pytest.approx(mid)


def test_the_onset_of_a_short_time_ended_kick_is_half_its_duration():
    data = small()
    ph = next(p for p in data["mission"]["phases"] if p["attitude"]["law"] == "kick")
    ph["end"]["condition"]["value"] = 3.0
    scn = scenario_from_dict(data)
    kick = next(p for p in scn.mission.phases if p.attitude.law == "kick")
    assert kick.attitude.onset_s == 2.0
    assert kick_onset_s(kick) == 1.5
