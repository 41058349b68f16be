"""Monte Carlo in 6-DoF: a chunk is one batched run; any sample re-runs alone to the same row."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from engine.montecarlo import rerun_sample, run_campaign
from engine.montecarlo.outputs import scalar_row
from engine.spec import scenario_from_dict

EXAMPLE = Path(__file__).resolve().parents[3] / "examples" / "small_launcher_montecarlo.json"


def _short() -> dict:
    data = json.loads(EXAMPLE.read_text())
    data["mission"]["max_duration_s"] = 45.0
    data["simulation"] = {**data.get("simulation", {}), "compiled": False}
    data["requirements"] = [{"name": "max q", "expression": "max(q) <= 45 kPa",
                             "probability": 0.9}]
    return data


def test_batched_6dof_chunk_equals_samples_run_alone():
    """The batched path (every sample of a chunk stepping together with its own p) gives the
    same scalars as each sample re-run alone on the single-trajectory path, to 1e-9."""
    scn = scenario_from_dict(_short())
    res = run_campaign(scn, samples=3, seed=7, chunk=(0, 3), dof=6)
    assert res.info.dof == 6 and res.info.fast_path
    names = res.output_names
    for k in range(3):
        alone = rerun_sample(scn, k, 7, samples=3, dof=6)
        assert alone.summary["dof"] == 6
        row = res.outputs[k]
        for j, name in enumerate(names):
            expected = scalar_row(alone.summary, [name])[0]
            assert np.isclose(row[j], expected, rtol=1e-9, atol=1e-9, equal_nan=True), name
    assert np.ptp(res.outputs[:, names.index("max_q.value_Pa")]) > 0  # the samples differ
    assert "max_tvc_deflection_deg" in names


def test_compiled_chunk_on_simd_lanes_is_reproduced_exactly_by_the_rerun():
    """Compiled, a chunk of 5 steps on SIMD lanes (two groups of 4, the second padded) and a
    re-run steps one trajectory on CasADi's generated C: the same operations, so the re-run
    reproduces every scalar of its row to the last bit (the issue's "exactly")."""
    data = _short()
    data["simulation"]["compiled"] = True
    scn = scenario_from_dict(data)
    res = run_campaign(scn, samples=5, seed=11, chunk=(0, 5), dof=6)
    assert res.info.compiled
    for k in (0, 4):
        alone = rerun_sample(scn, k, 11, samples=5, dof=6)
        expected = np.array(scalar_row(alone.summary, res.output_names))
        assert np.array_equal(res.outputs[k], expected, equal_nan=True)
