"""Campaigns: re-running sample k reproduces its row bit for bit; chunks agree with one run."""

from __future__ import annotations

import copy
import json
import math
from functools import lru_cache
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from engine.montecarlo import SampleRunner, merge, rerun_sample, run_campaign, split
from engine.montecarlo.outputs import scalar_row
from engine.spec import scenario_from_dict

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
N = 20


def data(**dispersions) -> dict:
    d = json.loads((EXAMPLES / "small_launcher_montecarlo.json").read_text())
    d["simulation"] = {"compiled": False}
    d["dispersions"]["samples"] = N
    d["dispersions"]["envelopes"]["t_max_s"] = 200.0
    d["dispersions"]["envelopes"]["step_s"] = 2.0
    d["dispersions"].update(dispersions)
    return d


@lru_cache(maxsize=2)
def campaign(sampling: str = "lhs"):
    scn = scenario_from_dict(data(sampling=sampling))
    return scn, run_campaign(scn)


def same(a: np.ndarray, b: np.ndarray) -> bool:
    """Bitwise equality, NaN equal to NaN."""
    return a.shape == b.shape and bool(np.all((a == b) | (np.isnan(a) & np.isnan(b))))


@pytest.mark.parametrize("sampling", ["lhs", "random"])
def test_rerun_of_sample_k_reproduces_its_row_bit_for_bit(sampling):
    scn, res = campaign(sampling)
    assert res.n == N and list(res.sample) == list(range(N))
    for k in ((0, 7, N - 1) if sampling == "lhs" else (N - 1,)):
        alone = rerun_sample(scn, k, scn.dispersions.seed)
        i = int(np.nonzero(res.sample == k)[0][0])
        assert same(scalar_row(alone.summary, res.output_names), res.outputs[i])
        values = alone.summary["montecarlo"]["values"]
        assert [values[n] for n in res.input_names] == res.inputs[i].tolist()
        verdicts = alone.summary["requirements"]
        assert [v["passed"] for v in verdicts] == res.passed[i].tolist()


def test_chunks_give_the_same_result_as_one_run():
    scn, whole = campaign()
    parts = [run_campaign(scn, chunk=c) for c in reversed(split(0, N, 3))]
    merged = merge(parts)
    assert np.array_equal(merged.sample, whole.sample)
    for name in ("inputs", "outputs", "margins"):
        assert same(getattr(merged, name), getattr(whole, name)), name
    assert np.array_equal(merged.passed, whole.passed)
    assert merged.status == whole.status
    for a, b in zip(merged.envelopes, whole.envelopes, strict=True):
        assert same(a, b)
    assert merged.summary()["requirements"] == whole.summary()["requirements"]
    with pytest.raises(ValueError, match="two chunks"):
        merge([parts[0], parts[0]])


def test_summary_statistics_tornado_and_files(tmp_path):
    scn, res = campaign()
    s = res.summary()
    assert s["samples"] == N and s["seed"] == scn.dispersions.seed
    assert s["scenario_hash"] == scn.content_hash() and s["fast_path"] is True
    q = s["outputs"]["max_q.value_Pa"]
    ok = np.array([st == "completed" for st in res.status])
    col = res.outputs[ok, res.output_names.index("max_q.value_Pa")]
    assert q["mean"] == pytest.approx(col.mean()) and q["std"] == pytest.approx(col.std(ddof=1))
    assert q["max"] == col.max() and res.row(q["max_sample"])["max_q.value_Pa"] == col.max()
    assert set(q["percentiles"]) >= {"p1", "p50", "p99"}
    assert q["unit"] == "Pa"
    # density drives max q: the top of its tornado, strongly positive
    top = s["tornado"]["max_q.value_Pa"][0]
    assert top["parameter"] == "density scale" and top["spearman"] > 0.7
    reqs = {r["name"]: r for r in s["requirements"]}
    assert reqs["max q"]["unit"] == "kPa" and reqs["max q"]["n"] == N
    lo, hi = reqs["max q"]["interval_95"]
    assert 0 <= lo <= reqs["max q"]["probability"] <= hi <= 1
    paths = res.save(tmp_path)
    table = pq.read_table(paths["samples"])
    assert table.num_rows == N and table.column_names[0] == "sample"
    assert table.schema.field("max_q.value_Pa").metadata[b"unit"] == b"Pa"
    assert table.schema.field("stage1 thrust").metadata[b"unit"] == b"N"
    env = pq.read_table(paths["envelopes"]).to_pydict()
    assert len(env["time_s"]) == 101 and "q_Pa.p99" in env
    assert np.all(np.array(env["q_Pa.p1"]) <= np.array(env["q_Pa.p99"]) + 1e-9)
    meta = json.loads(paths["campaign"].read_text())
    assert meta["seed"] == scn.dispersions.seed and meta["n_strata"] == N
    summary = json.loads(paths["summary"].read_text())  # strict JSON (no NaN)
    assert summary["requirements"][0]["name"] == "perigee"
    df = res.to_pandas()
    assert df.attrs["units"]["injection.perigee_alt_m"] == "m"
    assert "req.max q.margin" in df.columns and len(df) == N


def test_slow_path_field_rebuilds_and_matches_the_fast_path():
    d = data()
    d["dispersions"]["samples"] = 3
    d["dispersions"]["correlations"] = []
    d["dispersions"]["parameters"] = [
        {"name": "stage1 thrust", "path": "vehicle.elements[0].engines[0].thrust_vac_N",
         "distribution": {"kind": "normal", "three_sigma": 0.01}}]
    fast = SampleRunner(scenario_from_dict(d))
    slow = SampleRunner(scenario_from_dict(d))
    slow.fast = False  # force the rebuild path on a field that could take the fast one
    for k in range(3):
        a, b = fast.run_sample(k), slow.run_sample(k)
        assert same(a.outputs, b.outputs)
    d["dispersions"]["parameters"].append(
        {"name": "C_A at Mach 1.1", "path": "vehicle.aerodynamics[0].slope.ca[3]",
         "distribution": {"kind": "uniform", "low": 0.9, "high": 1.1}})
    res = run_campaign(scenario_from_dict(d))
    assert res.info.fast_path is False and res.status == ["completed"] * 3
    ca = res.inputs[:, res.input_names.index("C_A at Mach 1.1")]
    assert np.all((ca > 0.63) & (ca < 0.77)) and len(set(ca)) == 3


def test_invalid_draws_are_recorded_per_sample():
    d = data(samples=4)
    d["dispersions"]["correlations"] = []
    d["dispersions"]["parameters"] = [
        {"name": "kick dry mass", "path": "vehicle.elements[3].dry_mass_kg", "mode": "delta",
         "distribution": {"kind": "discrete", "values": [-1000.0, 0.0]}}]
    res = run_campaign(scenario_from_dict(d), samples=6)
    assert set(res.status) == {"invalid", "completed"}
    bad = res.status.index("invalid")
    assert "dry_mass_kg: must be >= 0" in res.messages[bad]
    assert math.isnan(res.outputs[bad, 0]) and not res.passed[bad].any()
    assert res.summary()["status_counts"]["invalid"] == res.status.count("invalid")


def test_cancel_and_bounds():
    scn = scenario_from_dict(data())
    with pytest.raises(InterruptedError):
        run_campaign(scn, chunk=(0, 3), should_cancel=lambda: True)
    with pytest.raises(ValueError, match="chunk"):
        run_campaign(scn, chunk=(5, N + 1))
    seen = []
    run_campaign(scn, chunk=(0, 2), progress=lambda f, m: seen.append(f))
    assert seen == [0.5, 1.0]


def test_two_processes_agree_with_one():
    d = copy.deepcopy(data(samples=4))
    scn = scenario_from_dict(d)
    one = run_campaign(scn)
    two = run_campaign(scn, workers=2)
    assert same(one.outputs, two.outputs) and same(one.inputs, two.inputs)
