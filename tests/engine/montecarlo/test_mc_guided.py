"""A 3-DoF Monte Carlo campaign measures the vehicle as it flies: guided by PEG where the
scenario guides."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest

from engine.montecarlo.outputs import scalar_row
from engine.montecarlo.run import rerun_sample, run_campaign
from engine.spec import scenario_from_dict

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
SAMPLES, SEED = 5, 7


def _scenarios():
    """The Monte Carlo example's vehicle and dispersions, with 40 kg (5 s) more stage-2
    propellant so that PEG keeps a margin in every sample, open loop and with the two-stage
    example's PEG on its stage 2."""
    data = json.loads((EXAMPLES / "small_launcher_montecarlo.json").read_text())
    data["vehicle"]["elements"][1]["propellant_mass_kg"] += 40.0
    guided = copy.deepcopy(data)
    two = json.loads((EXAMPLES / "small_launcher_2stage.json").read_text())
    guided["gnc"] = {"guidance": two["gnc"]["guidance"]}
    return scenario_from_dict(data), scenario_from_dict(guided)


@pytest.fixture(scope="module")
def campaigns():
    open_loop, guided = _scenarios()
    return {"open": (open_loop, run_campaign(open_loop, samples=SAMPLES, seed=SEED)),
            "guided": (guided, run_campaign(guided, samples=SAMPLES, seed=SEED))}


def _column(c, name):
    return c.outputs[:, c.output_names.index(name)]


def test_a_guided_campaign_is_tighter_in_injection_apogee(campaigns):
    """Closed loop rejects the dispersions the open-loop program flies through: the same
    samples' injection apogee spreads at least three times less (measured: 5.2 km against
    1.15 km standard deviation over these 5 samples); each guided sample ends its PEG burn
    with propellant left (0.1 to 1.9 s)."""
    open_c, guided_c = campaigns["open"][1], campaigns["guided"][1]
    assert all(s == "completed" for s in open_c.status + guided_c.status)
    spread = [np.std(_column(c, "injection.apogee_alt_m")) for c in (open_c, guided_c)]
    assert spread[1] < spread[0] / 3, spread
    assert np.all(_column(guided_c, "guidance_margin_s") > 0)


def test_the_rerun_of_a_guided_sample_equals_its_row(campaigns):
    scn, c = campaigns["guided"]
    k = 3
    res = rerun_sample(scn, k, seed=SEED, samples=SAMPLES)
    row = scalar_row(res.summary, c.output_names)
    assert res.stats["guidance_updates"] > 100  # PEG steered its stage 2
    assert np.array_equal(row, c.outputs[list(c.sample).index(k)], equal_nan=True)
