"""The 6-DoF flies the autopilot's latency ``gnc.autopilot.delay_s`` (``engine.gnc.autopilot``:
a queue of commands in the controller state; ``functions.substeps``: the period's sub-step
split where the command switches).

- Whole periods: the controller's commands with a latency of d periods are its commands
  without it, d calls later (zero before: the queue starts empty), every other controller
  state unchanged; in a coast the commands pass straight through.
- A fraction of a period: the flight is continuous in delay_s across a whole number of
  periods. Just below d periods (d - 1 whole and a fraction eps -> Ts, the previous command
  acting for almost the whole period) and just above (d whole, the fraction's first sub-step
  1e-8 s long) it flies the whole-period flight to ~1e-8, through the other code path: a
  queue one longer, the early command, the split sub-step.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from engine.simulation.sixdof.functions import Rates, Sizes, controller_function
from engine.simulation.sixdof.run import Simulator6
from engine.simulation.sixdof.start import body_axis
from engine.spec import scenario_from_dict
from engine.vehicle.model import VehicleModel

EXAMPLE = Path(__file__).resolve().parents[3] / "examples" / "small_launcher_2stage.json"


def _scenario(delay_s: float, duration_s: float = 20.0):
    data = json.loads(EXAMPLE.read_text())
    data["mission"]["max_duration_s"] = duration_s
    data["simulation"] = {"compiled": False}
    data.setdefault("gnc", {}).setdefault("autopilot", {})["delay_s"] = delay_s
    return scenario_from_dict(data)


@pytest.mark.parametrize("burning", [True, False])
def test_commands_with_whole_periods_of_latency_are_the_commands_d_calls_later(burning):
    d = 2
    plain, late = _scenario(0.0), _scenario(d / 100.0)  # the example's autopilot: 100 Hz
    assert Sizes.of(late, VehicleModel(late)).ctl.delay == d
    # the lift-off burn, or the last coast (it holds its axis; the state is the pad's)
    i = [k for k, b in enumerate(Rates.of(plain).burning) if b == burning][0 if burning else -1]
    sim = Simulator6(plain)
    st = sim.initial_batch(VehicleModel(plain).nominal_params()[:, None], record=False)
    lay = sim.prepare().sizes.lay
    x0, p = st.a[1:1 + lay.size, 0], st.p[:, 0].copy()
    L = VehicleModel(plain).layout
    p[L.ph("hold_x"):L.ph("hold_z") + 1] = body_axis(sim.prepare(), st.a[:, 0])  # a coast holds
    rng = np.random.default_rng(5)
    f0, f1 = controller_function(plain, VehicleModel(plain), i), \
        controller_function(late, VehicleModel(late), i)
    z0, z1 = np.zeros(f0.size1_in(2)), np.zeros(f1.size1_in(2))
    assert z1.size == z0.size + 3 * d
    u0, u1 = [], []
    for k in range(7):
        x = x0.copy()
        x[lay.omega] += 0.02 * rng.standard_normal(3)
        q = x[lay.q] + 0.01 * rng.standard_normal(4)
        x[lay.q] = q / np.linalg.norm(q)
        args = (0.01 * k, x)
        g = np.zeros(f0.size1_in(3))
        z0n, c0, _ = (np.array(v).ravel() for v in f0(*args, z0, g, p))
        z1n, c1, _ = (np.array(v).ravel() for v in f1(*args, z1, g, p))
        np.testing.assert_array_equal(z1n[:z0.size], z0n)  # the rest of the state as before
        z0, z1 = z0n, z1n
        u0.append(c0)
        u1.append(c1)
    u0, u1 = np.array(u0), np.array(u1)
    assert np.abs(u0).max() > 1e-4  # the commands do move
    if burning:
        np.testing.assert_array_equal(u1[d:], u0[:-d])
        np.testing.assert_array_equal(u1[:d], 0.0)
    else:
        np.testing.assert_array_equal(u1, u0)


def _end(delay_s: float) -> np.ndarray:
    scn = _scenario(delay_s)
    p = VehicleModel(scn).nominal_params()[:, None]
    return Simulator6(scn).run_batch(p, record=False).state.a[:, 0]


def test_flight_is_continuous_in_the_latency_across_whole_periods():
    lay = Sizes.of(_scenario(0.0), VehicleModel(_scenario(0.0))).lay
    xs = slice(1, 1 + lay.size)  # t and x (the queues differ in length)
    whole = _end(0.02)[xs]

    def off(a):  # each state's difference against its size (1e-3 floor: the small ones)
        return float(np.max(np.abs(a - whole) / np.maximum(np.abs(whole), 1e-3)))

    for tau in (0.02 - 1e-8, 0.02 + 1e-8):
        assert off(_end(tau)[xs]) < 1e-5, tau
    # and the latency does change the flight, far beyond that tolerance
    assert off(_end(0.0)[xs]) > 0.1
