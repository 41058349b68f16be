"""Points of interest at exact times on the whole flight of the two-stage example: flown from
the last recorded sample with the simulator's own control periods, never snapped to a sample;
events in the phase that starts there; effects a point cannot have dropped out."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from lin_cases import EXAMPLE

from engine.linearization.effects import Effects
from engine.linearization.from_trajectory import effects_at, poi_requests
from engine.linearization.point import PlantPoint
from engine.linearization.trajectory import Trajectory6, states_at
from engine.linearization.verify import saturated_at
from engine.spec import scenario_from_dict


@pytest.fixture(scope="module")
def flight() -> Trajectory6:
    """The example's whole 6-DoF flight as shipped (lift-off to payload coast)."""
    import json

    from engine.linearization.trajectory import fly

    return fly(scenario_from_dict(json.loads(EXAMPLE.read_text())))


def _without(tr: Trajectory6, k: int) -> Trajectory6:
    keep = np.ones(tr.time_s.size, dtype=bool)
    keep[k] = False
    return replace(tr, time_s=tr.time_s[keep], phase=tr.phase[keep], x=tr.x[keep],
                   z=tr.z[keep], g=tr.g[keep])


def test_every_phase_is_sampled_on_its_output_grid(flight):
    """The 6-DoF records every output step counted from each phase's start: the upper stage
    (which starts at an event off the lift-off grid) is sampled every 0.1 s like stage 1."""
    for i in (2, 3, 4):
        t = flight.time_s[flight.phase == i]
        assert t.size > 100 and np.allclose(np.diff(t)[:-1], 0.1, atol=1e-9)  # last: the event


@pytest.mark.parametrize("phase, offsets", [(2, (3, 7, 11)), (4, (3, 7, 11))])
def test_flying_to_a_sample_time_reproduces_the_simulators_sample(flight, phase, offsets):
    """With a recorded sample removed, ``states_at`` flies to its time from the sample before
    (controller, then RK4 steps with the command held, the guidance command in force) and
    lands on the state the simulator's compiled blocks recorded (phase 4 is PEG-guided)."""
    k0 = flight.start_index(phase)
    for off in offsets:
        k = k0 + off
        pts = states_at(_without(flight, k), [(float(flight.time_s[k]), phase)])
        scale = np.maximum(np.abs(flight.x[k]), 1.0)
        assert np.max(np.abs(pts.x[0] - flight.x[k]) / scale) < 1e-9


def test_a_time_between_samples_is_flown_with_a_partial_last_step(flight):
    """A point 1e-7 s before the next sample differs from it in position and velocity by
    about 1e-7 s times their rates (the partial last step continues the full periods); at
    0.05 s it is a new state between the two samples (not snapped to either)."""
    k = flight.start_index(4) + 5
    t_next = float(flight.time_s[k + 1])
    near = states_at(flight, [(t_next - 1e-7, 4)]).x[0]
    rv = slice(0, 6)  # position and velocity: smooth over a sample interval
    rate = (flight.x[k + 1][rv] - flight.x[k][rv]) / 0.1
    assert np.all(np.abs(near[rv] - flight.x[k + 1][rv]) < 2e-7 * np.abs(rate) + 1e-9)
    mid = states_at(flight, [(t_next - 0.05, 4)]).x[0]
    r = slice(0, 3)  # position
    assert 0 < np.linalg.norm(mid[r] - flight.x[k][r]) < np.linalg.norm(flight.x[k + 1][r]
                                                                        - flight.x[k][r])


def test_points_are_every_5_s_and_at_the_events_over_the_gimballed_burns(flight):
    """Reference 000 §3.4: a point every 5 s; here from lift-off (the pad point left out: no
    airspeed) to the end of the last gimballed burn, at exact times; the stage 1 separation
    is a point of stage 2 (the stage that ignites there), not of the burnt-out stage 1."""
    req, notes = poi_requests(flight)
    t = np.array([r[0] for r in req])
    spans = flight.spans()
    assert t[0] == 5.0 and np.max(np.diff(t)) <= 5.0 + 1e-9
    assert t[-1] == pytest.approx(spans[4][1], abs=1e-9)  # stage 2 burnout
    grid = t[np.isclose(t % 5.0, 0.0) | np.isclose(t % 5.0, 5.0)]
    assert np.allclose(grid, np.round(grid), atol=1e-12)  # 135.0, not a sample near it
    sep = flight.event_times()["stage 1 separation"]
    (at,) = [r for r in req if abs(r[0] - sep) < 1e-6]
    assert at == (spans[3][0], 3)
    assert any("circularization" in n and "gimballed" in n for n in notes)


def test_requested_times_outside_the_burns_are_left_out_with_a_note(flight):
    req, notes = poi_requests(flight, times=[12.34, 133.3, 500.0, 2800.0], events=False)
    assert [r[0] for r in req] == [12.34, 133.3]
    assert any("2 requested time(s)" in n for n in notes)


def test_an_effect_a_point_cannot_have_drops_out_with_a_note():
    pt = PlantPoint(time_s=300.0, mass_kg=2000.0, pitch_inertia_kg_m2=3e3,
                    yaw_inertia_kg_m2=3e3, cg_station_m=3.0, thrust_n=2e4,
                    hinge_station_m=4.4, dynamic_pressure_pa=0.0, speed_m_s=3000.0,
                    reference_area_m2=1.0, cn_alpha_per_rad=0.0, cp_station_m=1.0)
    eff, notes = effects_at(Effects(slosh=True, tail_wags_dog=True, actuator=True), pt)
    assert not eff.slosh and not eff.tail_wags_dog and eff.actuator
    assert any("slosh off" in n for n in notes) and any("gimballed" in n for n in notes)


def test_saturation_is_found_on_the_reference_run():
    """The first sample at the stop, at the rate limit, or with the command beyond the stop."""

    class Lay:
        delta, delta_dot = slice(0, 3), slice(3, 6)

    x = np.zeros((5, 6))
    x[3, 0] = np.radians(6.0)  # at the 6 deg stop at sample 3
    limit, rate = np.radians(6.0), np.radians(40.0)
    assert saturated_at(x, np.zeros(3), Lay, limit, rate) == 3
    assert saturated_at(x[:3], np.zeros(3), Lay, limit, rate) is None
    assert saturated_at(x[:3], np.array([0.2, 0, 0]), Lay, limit, rate) == 0  # cmd beyond
    x[1, 4] = np.radians(40.0)
    assert saturated_at(x, np.zeros(3), Lay, limit, rate) == 1
