"""Monte Carlo with loads: each sample's loads on its own trajectory, the per-station percentile
envelope of the peak load indicator, and requirements on the load indicator."""

from __future__ import annotations

import json
import math
from functools import lru_cache
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from engine.loads.run import compute_loads
from engine.montecarlo import SampleRunner, merge, rerun_sample, run_campaign
from engine.montecarlo.parameters import apply, targets
from engine.simulation.run import simulate
from engine.spec import scenario_from_dict

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
N, SEED = 5, 11
GUST = {"name": "gust factor", "path": "loads.uncertainty.gust", "mode": "absolute",
        "distribution": {"kind": "uniform", "low": 1.3, "high": 1.8}}


def data(max_duration_s: float | None = None) -> dict:
    """The two-stage example (it has a loads section) with the Monte Carlo example's
    dispersions, plus a dispersed gust uncertainty factor."""
    d = json.loads((EXAMPLES / "small_launcher_2stage.json").read_text())
    disp = json.loads((EXAMPLES / "small_launcher_montecarlo.json").read_text())["dispersions"]
    disp.update(samples=N, seed=SEED, parameters=[*disp["parameters"], GUST])
    disp["envelopes"].update(t_max_s=200.0, step_s=2.0)
    d["dispersions"] = disp
    d["simulation"] = {"compiled": False}
    if max_duration_s is not None:
        d["mission"]["max_duration_s"] = max_duration_s
    return d


@lru_cache(maxsize=1)
def nominal_indicator() -> float:
    scn = scenario_from_dict(data())
    return float(compute_loads(scn, simulate(scn)).summary["max_indicator"])


@lru_cache(maxsize=1)
def campaign():
    d = data()
    d["requirements"] = [
        {"name": "loads", "expression": "loads.max_indicator <= 1", "probability": 0.9},
        {"name": "tight", "expression": f"loads.max_indicator <= {nominal_indicator():.6f}",
         "probability": 0.5}]
    scn = scenario_from_dict(d)
    return scn, run_campaign(scn)


def sample_scenario(scn, rerun):
    """The scenario of a re-run sample, from the values its summary records."""
    values = rerun.summary["montecarlo"]["values"]
    tgts = targets(scn)
    return apply(scn.model_dump(mode="json"), tgts, [values[t.label] for t in tgts])


def peaks_of(summary: dict) -> np.ndarray:
    return np.array([math.nan if r["peak_indicator"] is None else r["peak_indicator"]
                     for r in summary["stations"]], dtype=float)


def test_each_sample_has_the_loads_of_its_rerun():
    scn, res = campaign()
    assert res.info.with_loads and res.info.fast_path  # a loads field needs no new simulator
    j = res.output_names.index("loads.max_indicator")
    nominal_factor = []
    for i, k in enumerate(res.sample):
        rerun = rerun_sample(scn, int(k), SEED, samples=N)
        direct = compute_loads(sample_scenario(scn, rerun), rerun).summary
        assert abs(res.outputs[i, j] - direct["max_indicator"]) <= 1e-9
        assert rerun.summary["loads"]["max_indicator"] == res.outputs[i, j]
        assert np.allclose(res.station_indicator[i], peaks_of(direct), rtol=0, atol=1e-9,
                           equal_nan=True)
        assert np.array_equal(res.station_m, np.array([r["station_m"] for r in direct["stations"]]))
        nominal_factor.append(compute_loads(scn, rerun).summary["max_indicator"])
    # the dispersed gust factor reaches the samples' loads, and the samples differ
    assert not np.allclose(nominal_factor, res.outputs[:, j], rtol=1e-6)
    assert np.ptp(res.outputs[:, j]) > 1e-3


def test_the_station_envelope_is_ordered_and_saved(tmp_path):
    scn, res = campaign()
    env = res.loads_envelope()
    assert set(env) >= {"station_m", "indicator.p1", "indicator.p50", "indicator.p99",
                        "indicator.max"}
    ok = np.isfinite(env["indicator.p50"])
    assert ok.sum() > 10  # stations with allowables
    p1, p50, p99, top = (env[f"indicator.{q}"][ok] for q in ("p1", "p50", "p99", "max"))
    assert np.all(p1 <= p50) and np.all(p50 <= p99) and np.all(p99 <= top)
    assert np.any(p1 < p99)
    assert np.allclose(p99, np.percentile(res.station_indicator[:, ok], 99, axis=0))
    assert np.isclose(top.max(), res.outputs[:, res.output_names.index(
        "loads.max_indicator")].max(), rtol=0, atol=1e-12)

    paths = res.save(tmp_path)
    table = pq.read_table(paths["loads_envelope"])
    assert table.schema.field("indicator.p99").metadata[b"unit"] == b"1"
    assert np.allclose(table.column("indicator.p99").to_numpy(zero_copy_only=False)[ok], p99)
    summary = json.loads(paths["summary"].read_text())
    assert summary["loads"]["station_m"] == pytest.approx(env["station_m"].tolist())
    assert summary["loads"]["critical_p99"]["indicator"] == pytest.approx(p99.max())
    assert summary["outputs"]["loads.max_indicator"]["n"] == N


def test_requirements_on_the_load_indicator_get_probabilities():
    scn, res = campaign()
    values = res.outputs[:, res.output_names.index("loads.max_indicator")]
    reqs = {r["name"]: r for r in res.summary()["requirements"]}
    for j, (name, limit) in enumerate((("loads", 1.0), ("tight", float(
            f"{nominal_indicator():.6f}")))):
        assert res.passed[:, j].tolist() == (values <= limit).tolist()
        assert reqs[name]["n"] == N
        assert reqs[name]["probability"] == pytest.approx(float(np.mean(values <= limit)))
    assert reqs["loads"]["probability"] == 1.0  # the example has margins of about +0.35


def test_chunks_merge_their_station_rows():
    scn, whole = campaign()
    merged = merge([run_campaign(scn, chunk=(2, N)), run_campaign(scn, chunk=(0, 2))])
    assert np.array_equal(merged.station_indicator, whole.station_indicator, equal_nan=True)
    assert np.array_equal(merged.outputs, whole.outputs, equal_nan=True)


def test_without_a_loads_section_nothing_changes(tmp_path):
    plain = json.loads((EXAMPLES / "small_launcher_montecarlo.json").read_text())
    plain["simulation"] = {"compiled": False}
    plain["mission"]["max_duration_s"] = 30.0
    plain["dispersions"]["envelopes"].update(t_max_s=30.0, step_s=5.0)
    scn = scenario_from_dict(plain)
    res = run_campaign(scn, samples=2, chunk=(0, 2))
    assert not res.info.with_loads and res.station_indicator is None
    assert not any(n.startswith("loads.") for n in res.output_names)
    assert "loads" not in res.summary() and "loads_s" not in res.stats
    assert "loads_envelope" not in res.save(tmp_path)
    with pytest.raises(ValueError, match="no loads section"):
        SampleRunner(scn, loads=True)
    off = SampleRunner(scenario_from_dict(data()), loads=False)
    assert not off.with_loads and not any(n.startswith("loads.") for n in off.output_names)


def test_batched_6dof_samples_get_the_loads_of_their_rerun():
    scn = scenario_from_dict(data(max_duration_s=45.0))
    res = run_campaign(scn, samples=3, seed=7, chunk=(0, 3), dof=6)
    assert res.info.dof == 6 and res.info.with_loads
    j = res.output_names.index("loads.max_indicator")
    for k in range(3):
        alone = rerun_sample(scn, k, 7, samples=3, dof=6)
        direct = compute_loads(sample_scenario(scn, alone), alone).summary
        assert abs(res.outputs[k, j] - direct["max_indicator"]) <= 1e-9
        assert np.allclose(res.station_indicator[k], peaks_of(direct), rtol=0, atol=1e-9,
                           equal_nan=True)
