"""Tail-wags-dog in roll (reference 001 §4): a pair of zeros on the imaginary axis."""

from __future__ import annotations

import math

import numpy as np
from sixdof_builders import rk4, twin_engine_stage

from engine.simulation.fastcall import FastCall
from engine.simulation.sixdof.functions import rhs_function
from engine.simulation.sixdof.run import Simulator6
from engine.spec import scenario_from_dict
from engine.vehicle.model import VehicleModel

T, SE, ARM, N_ENG = 2.0e5, 40.0, 0.5, 2


def _rig():
    data = twin_engine_stage(T, SE, ARM)
    data["vehicle"]["elements"][0]["engines"][0]["isp_vac_s"] = 1.0e4  # ~constant mass (2 kg/s)
    scn = scenario_from_dict(data)
    model = VehicleModel(scn)
    sim = Simulator6(scn, compiled=False)
    p = model.nominal_params()
    p[model.layout.ph("throttle")] = 1.0
    st = sim.initial_batch(p[:, None], record=False)
    lay = sim.prepare().sizes.lay
    x0 = st.a[1:1 + lay.size, 0]
    f = rhs_function(scn, model, 0)
    return f, x0, p, lay


def _roll_rate_swing(f, x0, p, lay, w: float, amp: float = 1e-3) -> float:
    """Peak-to-peak roll rate over the last two cycles of a sinusoidal differential
    deflection command delta_r = amp sin(w t)."""
    cycles = 4
    h = min(2e-4, 2 * math.pi / w / 200)
    n = int(cycles * 2 * math.pi / w / h)
    fc = FastCall(f)
    fc.args[3][:] = p

    def rhs(t, x, u):
        fc.args[0][0], fc.args[1][:], fc.args[2][:] = t, x, u
        fc()
        return fc.res[0].copy()

    ts, xs = rk4(rhs, 0.0, x0, h, n, u=lambda t: np.array([0.0, 0.0, amp * math.sin(w * t)]))
    tail = ts > ts[-1] - 2 * 2 * math.pi / w
    roll = xs[tail, lay.omega.start]
    return float(np.ptp(roll))


def test_roll_antiresonance_at_the_tail_wags_dog_zero():
    """p/delta_r = (2 e S_e / I_xx) (s^2 + T/(2 S_e)) / s (reference 001 §4, with S_e the
    first moment of each engine of the pair): the roll response to a sinusoidal differential
    deflection vanishes at w0 = sqrt(T / (2 S_e)) and follows |T/w - 2 S_e w| elsewhere.
    I_xx of the rig in closed form: dry 600 kg m^2 plus the full liquid slug m R^2 / 2."""
    f, x0, p, lay = _rig()
    w0 = math.sqrt(T / (N_ENG * SE))
    ixx = 600.0 + 0.5 * 8000.0 * 0.7**2
    amp = 1e-3
    swings = {k: _roll_rate_swing(f, x0, p, lay, k * w0, amp)
              for k in (0.5, 0.95, 1.0, 1.05, 2.0)}
    for k in (0.5, 2.0):
        w = k * w0
        expected = 2 * ARM * amp / ixx * abs(T / w - N_ENG * SE * w)
        assert abs(swings[k] - expected) < 0.03 * expected, (k, swings[k], expected)
    assert min(swings, key=swings.get) == 1.0
    assert swings[1.0] < 0.05 * swings[0.5]


def test_no_antiresonance_without_the_block():
    """With tail-wags-dog off, the response is the rigid T e / (I w) at w0 as well."""
    data = twin_engine_stage(T, SE, ARM)
    data["vehicle"]["elements"][0]["engines"][0]["isp_vac_s"] = 1.0e4
    data["gnc"]["sixdof"]["blocks"]["tail_wags_dog"] = False
    scn = scenario_from_dict(data)
    model = VehicleModel(scn)
    sim = Simulator6(scn, compiled=False)
    p = model.nominal_params()
    p[model.layout.ph("throttle")] = 1.0
    lay = sim.prepare().sizes.lay
    x0 = sim.initial_batch(p[:, None], record=False).a[1:1 + lay.size, 0]
    w0 = math.sqrt(T / (N_ENG * SE))
    swing = _roll_rate_swing(rhs_function(scn, model, 0), x0, p, lay, w0)
    ixx = 600.0 + 0.5 * 8000.0 * 0.7**2
    expected = 2 * ARM * 1e-3 / ixx * T / w0
    assert abs(swing - expected) < 0.03 * expected
