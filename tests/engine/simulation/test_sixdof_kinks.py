"""6-DoF burning phases step at the dynamics rate and end their RK4 sub-steps on the thrust
table's corners (``engine.simulation.sixdof.kink_steps``).

A solid motor's mass flow is F_vac / (Isp_vac g0) (Sutton & Biblarz, Rocket Propulsion
Elements, 9th ed., ch. 2), so the propellant it has burned by time t, times Isp_vac g0, is the
vacuum impulse of its table up to t: the trapezoid of the piecewise-linear table, exactly. RK4
integrates a flow linear in time exactly on a step that holds no corner; across one it does
not. The rocket (``sounding``) has its corners off the 0.01 s grid and its propellant equal
to the table's impulse over Isp_vac g0. Stepped at the 10 Hz coast rate across the corners,
it burned 6.0 N s too much in its first 0.1 s and its propellant went 1.5 g below zero; at
100 Hz without ending on the corners, 0.0099 N s and 4.4 mg.
"""

from __future__ import annotations

import numpy as np
import pytest
from sounding import G0, ISP_S, TIME_S, sounding_rocket, table_impulse

from engine.simulation.run import simulate
from engine.simulation.sixdof.functions import Rates
from engine.simulation.sixdof.run import Simulator6
from engine.vehicle.model import N_KINEMATIC

ROUNDING_KG = 1e-9  # the sum of a few hundred RK4 increments of a few kg, rounded


@pytest.fixture(scope="module")
def flights():
    scn = sounding_rocket()
    return scn, simulate(scn, compiled=False), Simulator6(scn, compiled=False).run()


def _burnout(res) -> float:
    return next(e["time_s"] for e in res.events if e["name"] == "end of burn")


def test_burning_phases_step_at_the_dynamics_rate_and_coasts_at_the_coast_rate(flights):
    """The schema: gnc.sixdof.dynamics_rate_hz is the RK4 rate, coast_rate_hz the rate where
    nothing burns; a burn without a gimbal is no coast."""
    scn = flights[0]
    rates = Rates.of(scn)
    six = scn.gnc.sixdof
    n_sub = round(six.dynamics_rate_hz / scn.gnc.autopilot.rate_hz)
    assert rates.phase_step(scn, 0) == (pytest.approx(1 / scn.gnc.autopilot.rate_hz), n_sub)
    assert rates.phase_step(scn, 1) == (pytest.approx(1 / six.coast_rate_hz), 1)


def test_a_solid_motor_burns_its_table_impulse_at_every_sample(flights):
    """At every recorded time of the burn, and at burnout, the 6-DoF's burned propellant
    times Isp_vac g0 is the table's trapezoid up to that time, to 1e-6 N s (of 6,290 N s)."""
    scn, _, r6 = flights
    m0 = scn.vehicle.elements[0].propellant_mass_kg
    t_b = _burnout(r6)
    assert t_b == pytest.approx(TIME_S[-1], abs=1e-7)
    burn = r6.time_s <= t_b + 1e-12
    assert burn.sum() >= 20
    for t, prop in zip(r6.time_s[burn], r6.states[burn, N_KINEMATIC], strict=True):
        assert (m0 - prop) * ISP_S * G0 == pytest.approx(table_impulse(t), abs=1e-6), t


def test_a_solid_motor_propellant_never_goes_below_zero(flights):
    """The propellant equals the table's impulse over Isp_vac g0, so it reaches zero at the
    table's end and stays there; it never goes below zero (beyond rounding)."""
    _, r3, r6 = flights
    for res in (r3, r6):
        prop = res.states[:, N_KINEMATIC]
        assert prop.min() >= -ROUNDING_KG
        assert prop[-1] == pytest.approx(0.0, abs=ROUNDING_KG)


def test_sixdof_flies_the_3dof_trajectory_of_an_unguided_solid_rocket(flights):
    """A second method: the 3-DoF (adaptive Dormand-Prince, rtol 1e-10, its steps ending on
    the same corners) flies the same rocket, fin-stabilized at zero angle of attack. Burnout
    at the table's end, apogee altitude within 5 cm and its time within 1 ms (the 6-DoF
    weathercocks into the Earth-rotation crosswind that the 3-DoF's fixed vertical does not:
    1.6e-5 rad). Stepped at the coast rate across the corners, the 6-DoF's apogee was 2.9 m
    higher."""
    _, r3, r6 = flights
    assert _burnout(r6) == pytest.approx(_burnout(r3), abs=1e-7)
    assert r6.channel("alt_m")[-1] == pytest.approx(r3.channel("alt_m")[-1], abs=0.05)
    assert r6.time_s[-1] == pytest.approx(r3.time_s[-1], abs=1e-3)
    assert r3.channel("alt_m")[-1] > 4000.0  # the flight is a real one


def test_a_batch_ends_every_sample_on_its_corners(flights):
    """Two samples of a batch (mapped functions) fly exactly the single run's burn."""
    scn, _, r6 = flights
    sim = Simulator6(scn, compiled=False)
    p = sim.model.nominal_params()
    batch = sim.run_batch(np.column_stack([p, p]))
    a_end = batch.state.a
    assert np.allclose(a_end[:, 0], a_end[:, 1], rtol=0, atol=0)
    prop_end = a_end[1 + N_KINEMATIC, 0]
    assert prop_end == pytest.approx(r6.states[-1, N_KINEMATIC], abs=1e-15)
    assert a_end[0, 0] == pytest.approx(r6.time_s[-1], abs=1e-12)


def test_a_phase_that_starts_off_the_output_grid_is_recorded_at_its_output_step():
    """The coast starts at burnout (2.4235 s, off any 0.1 s grid): its time series has a sample
    every output step from its start (``simulation.coast_output_step_s``), as the burn has
    every ``gnc.sixdof.output_step_s``. Counted from mission time 0, it had none but its end."""
    data_scn = sounding_rocket()
    scn = data_scn.model_copy(update={"simulation": data_scn.simulation.model_copy(
        update={"coast_output_step_s": 1.0})})
    res = Simulator6(scn, compiled=False).run()
    t_b = _burnout(res)
    coast = res.time_s[(res.phase_index == 1) & (res.time_s > t_b + 1e-9)]
    steps = np.diff(np.concatenate([[t_b], coast]))
    assert coast.size >= 25
    assert np.allclose(steps[:-1], 1.0, atol=1e-9)  # the last one ends at apogee
    assert 0 < steps[-1] <= 1.0 + 1e-9


def test_a_compiled_batch_on_simd_lanes_ends_on_the_corners_as_a_single_run():
    """Four samples on SIMD lanes (``engine.simulation.lanes``) fly the compiled single run's
    flight to the last bit: the corners' periods are flown again the same way on both paths."""
    scn = sounding_rocket()
    sim = Simulator6(scn, compiled=True)
    if not sim.prepare().compiled:
        pytest.skip("no C compiler")
    single = sim.run()
    p = sim.model.nominal_params()
    batch = sim.run_batch(np.tile(p[:, None], (1, 4)))
    if batch.state.a.shape[1] >= 3 and sim.prepare().lanes()[0] is None:
        pytest.skip("lane blocks could not be built")
    a = batch.state.a
    n3 = single.states.shape[1]
    assert np.array_equal(a[1:1 + n3], np.tile(single.states[-1][:, None], (1, 4)))
    assert np.all(a[0] == single.time_s[-1])
