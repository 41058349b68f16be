"""Slosh (reference 001 §2.2): the frequency follows the sensed acceleration and vanishes in
free flight, where the slosh amplitude grows."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sixdof_builders import twin_engine_stage

from engine.simulation.sixdof.run import Simulator6
from engine.spec import scenario_from_dict
from engine.vehicle.propulsion import G0

F1G = 1.0  # Hz at 1 g


def _rig(model: str) -> dict:
    data = twin_engine_stage(thrust_N=1.5e5, wn=60.0)
    data["gnc"]["actuator"]["rate_limit_deg_s"] = 40.0
    data["mission"]["launch_site"]["altitude_m"] = 300_000.0  # vacuum: only thrust is sensed
    data["vehicle"]["flexibility"] = {"slosh": [{
        "name": "tank", "element": "stage", "fill": [0.0, 1.0], "mass_fraction": [0.1, 0.1],
        "station_m": [5.0, 5.0], "frequency_1g_hz": [F1G, F1G], "damping": [0.002, 0.002],
        "model": model}]}
    data["mission"]["phases"] = [
        {"name": "burn", "configuration": "stage", "burning": ["stage"],
         "attitude": {"law": "table", "schedule": "time", "x": [0.0, 1.0, 3.0, 8.0],
                      "pitch_deg": [90.0, 90.0, 84.0, 84.0]},
         "end": {"condition": {"kind": "time", "value": 8.0}}},
        {"name": "coast", "configuration": "stage", "attitude": {"law": "coast"},
         "end": {"condition": {"kind": "time", "value": 20.0}}}]
    data["gnc"]["sixdof"]["coast_rate_hz"] = 100.0
    data["gnc"]["sixdof"]["output_step_s"] = 0.05
    data["simulation"] = {"coast_output_step_s": 0.05}
    return data


@pytest.mark.parametrize("model", ["vertical", "inclined"])
def test_slosh_frequency_vanishes_and_amplitude_grows_in_free_flight(model):
    """Eq. (4): w_s^2 is set by the sensed acceleration normal to the free surface, so it is
    f_1g sqrt(a/g0) under thrust and 0 in free flight; there the slosh mass is unrestrained
    and its displacement grows, while under thrust it stays a bounded, lightly damped
    oscillation."""
    res = Simulator6(scenario_from_dict(_rig(model)), compiled=False).run()
    t, ph = res.time_s, res.phase_index
    freq = res.channel("slosh0_frequency_hz")
    amp = res.channel("slosh0_amplitude_m")
    accel = res.channel("thrust_N") / res.channel("mass_kg")
    burn = (ph == 0) & (t > 4.0)
    expected = F1G * np.sqrt(accel[burn] / G0)
    assert np.allclose(freq[burn], expected, rtol=0.02)
    coast = ph == 1
    # the inclined model's free surface follows the acceleration averaged over 0.3 s (its
    # Pade window decays as exp(-3 t / 0.3 s), and the frequency as its square root, down to
    # the centripetal terms of the residual rates)
    assert np.all(freq[coast & (t > 11.0)] < 1e-2 * F1G)
    assert freq[coast][-1] < 1e-3 * F1G
    late_burn = amp[(ph == 0) & (t > 6.0)].max()
    assert late_burn > 1e-5  # the pitch manoeuvre excited it
    amp_coast = amp[coast]
    assert amp_coast[-1] > 3 * late_burn
    # unrestrained, |lambda| = |lambda_0 + v t| grows without bound once past the centre
    assert amp_coast[-1] > 1.5 * amp_coast[len(amp_coast) // 2]


def test_slosh_spring_force_turns_the_vehicle():
    """The slosh spring force acts on the tank, so it makes a moment about the CG: with slosh
    the attitude history under the same command differs from the rigid run."""
    on = Simulator6(scenario_from_dict(_rig("vertical")), compiled=False).run()
    data = _rig("vertical")
    data["gnc"]["sixdof"]["blocks"]["slosh"] = False
    off = Simulator6(scenario_from_dict(data), compiled=False).run()
    burn = on.phase_index == 0
    diff = np.abs(on.channel("q_deg_s")[burn] - off.channel("q_deg_s")[burn]).max()
    assert diff > 1e-3 and math.isfinite(diff)
