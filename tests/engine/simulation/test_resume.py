"""``Simulator.run(resume_at=i)``: a run that differs from the last one only from phase i on
starts there, and gives what a full run gives, to the last bit."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from engine.simulation.run import Simulator
from engine.spec import load_scenario

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


@pytest.fixture(scope="module")
def sim():
    """Open loop, as the optimizer's re-targeting flies it (PEG would undo a pitch bias)."""
    return Simulator(load_scenario(EXAMPLES / "small_launcher_2stage.json"), compiled=False,
                     guidance=False)


def _same(a, b):
    assert np.array_equal(a.time_s, b.time_s)
    assert np.array_equal(a.states, b.states)
    assert np.array_equal(a.outputs, b.outputs, equal_nan=True)
    assert a.events == b.events
    assert a.summary["injection"] == b.summary["injection"]


@pytest.mark.parametrize("samples", [False, True])
def test_a_resumed_run_equals_a_full_one(sim, samples):
    k = [ph.name for ph in sim.scenario.mission.phases].index("stage 2")  # a table law
    bias = {k: {"pitch_bias_rad": 1e-3}}
    sim.run(samples=samples)  # the uncorrected flight, kept at each phase start
    resumed = sim.run(phase_params=bias, samples=samples, resume_at=k)
    fresh = Simulator(sim.scenario, compiled=False, guidance=False).run(
        phase_params=bias, samples=samples)
    _same(resumed, fresh)
    assert resumed.summary["injection"] != sim.run(samples=samples).summary["injection"]


def test_a_guided_run_resumed_at_its_peg_phase_equals_a_full_one():
    """PEG's state is the phase's own (a cold start at the phase start), so resuming at the
    guided phase, or after it, flies what a full guided run flies."""
    scn = load_scenario(EXAMPLES / "small_launcher_2stage.json")
    names = [ph.name for ph in scn.mission.phases]
    guided = Simulator(scn, compiled=False)
    full = guided.run(samples=False)
    assert any(e["reason"] == "guidance cutoff" for e in full.events)
    for k in (names.index("stage 2"), names.index("coast to apogee")):
        _same(guided.run(samples=False, resume_at=k), full)


def test_resuming_a_different_flight_is_refused(sim):
    coast = [ph.name for ph in sim.scenario.mission.phases].index("coast to apogee")
    sim.run(samples=False)
    p = sim.model.nominal_params()
    p[sim.model.layout.g("ca_scale")] *= 1.1  # changes the ascent before the coast
    with pytest.raises(ValueError, match="resume_at"):
        sim.run(params=p, samples=False, resume_at=coast)
    with pytest.raises(ValueError, match="resume_at"):
        sim.run(samples=True, resume_at=coast)  # the kept states have no samples
    with pytest.raises(ValueError, match="resume_at"):
        sim.run(phase_params={1: {"pitch_bias_rad": 1e-3}}, samples=False, resume_at=coast)
