"""The bundled examples fly to orbit, and the compiled and interpreted paths agree."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from engine.simulation.compiled import compiler
from engine.simulation.run import Simulator, simulate
from engine.spec import load_scenario

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


@pytest.mark.parametrize("name", ["small_launcher_2stage.json", "boosted_3stage.json"])
def test_example_reaches_closed_orbit(name):
    res = simulate(load_scenario(EXAMPLES / name), compiled=False)
    inj = res.summary["injection"]
    assert res.status == "completed"
    assert inj["perigee_alt_m"] > 150e3
    assert inj["ecc"] < 1
    assert inj["orbit_closed"]
    # mass never increases within a phase (monotone mass)
    for i in np.unique(res.phase_index):
        m = res.channel("mass_kg")[res.phase_index == i]
        assert np.all(np.diff(m) <= 1e-9)


def test_small_launcher_summary_is_physical():
    res = simulate(load_scenario(EXAMPLES / "small_launcher_2stage.json"), compiled=False)
    s = res.summary
    assert 10e3 < s["max_q"]["value_Pa"] < 80e3
    assert 30 < s["max_q"]["time_s"] < 90
    assert 1.0 < s["max_axial_load_g"] < 10
    names = [e["name"] for e in s["events"]]
    assert names[0] == "lift-off" and "stage 1 separation" in names
    assert abs(s["injection"]["inclination_deg"] - 97.4) < 0.1


@pytest.mark.skipif(compiler() is None, reason="no C compiler on this machine")
def test_compiled_and_interpreted_agree(tmp_path, monkeypatch):
    monkeypatch.setenv("ASCENT_CACHE_DIR", str(tmp_path))
    scn = load_scenario(EXAMPLES / "small_launcher_2stage.json")
    a = Simulator(scn, compiled=False).run()
    sim = Simulator(scn, compiled=True)
    b = sim.run()
    assert sim.prepare().compiled
    assert list(tmp_path.glob("ascent_*.so"))
    assert a.outputs.shape == b.outputs.shape
    scale = np.maximum(np.abs(a.outputs), 1.0)
    assert np.max(np.abs(a.outputs - b.outputs) / scale) < 1e-9
