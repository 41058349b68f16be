"""Closed loop to orbit with Powered Explicit Guidance on both examples (6-DoF)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from engine.simulation.sixdof.run import Simulator6
from engine.spec import scenario_from_dict

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


@pytest.mark.parametrize("name", ["small_launcher_2stage.json", "boosted_3stage.json"])
def test_peg_closes_the_loop_to_its_target_orbit(name):
    """Issue acceptance: the examples fly their atmospheric ascent on tables from their 3-DoF
    run and their upper-stage burn on PEG; at the guidance cutoff the osculating perigee and
    apogee are within 2 km of the burn's target orbit and the inclination within 0.02 deg
    (the target is the guidance spec's, an orbit element set the run did not produce)."""
    scn = scenario_from_dict(json.loads((EXAMPLES / name).read_text()))
    res = Simulator6(scn, compiled=True).run()
    cut = [e for e in res.events if e["reason"] == "guidance cutoff"]
    assert cut, [(e["name"], e["reason"]) for e in res.events]
    phase = cut[-1]["phase"]
    target = next(pg.target for pg in scn.gnc.guidance.phases if pg.phase == phase)
    j = int(np.nonzero(np.isclose(res.time_s, cut[-1]["time_s"]))[0][-1])
    assert abs(res.channel("perigee_alt_m")[j] - target.perigee_alt_m) < 2000.0
    assert abs(res.channel("apogee_alt_m")[j] - target.apogee_alt_m) < 2000.0
    assert abs(res.channel("inc_deg")[j] - target.inclination_deg) < 0.02
    assert res.summary["guidance_margin_s"] > 0
