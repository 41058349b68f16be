"""Combination rules (reference 002 eq. 3 and 4), uncertainty factors (Table 1) and load
indicators (Appendix G item 5) on hand-computed cases, and their use by ``compute_loads``."""

from __future__ import annotations

import json

import numpy as np
import pytest
from loads_examples import example

from engine.loads import combine as cb
from engine.loads.indicators import allowables_at, indicator, margin_of_safety
from engine.spec import scenario_from_dict
from engine.spec.loadcases import UncertaintyFactors
from engine.spec.structure import Allowables


def test_jsc_65829_eq_3_by_hand():
    """STEL 100, gust 30, buffet 20, mean TO 5, TO - mean TO 10:
    100 + 30/3 + 0.335*20 + 5 + sqrt(20^2 + 13.3^2 + 10^2) = 121.7 + sqrt(676.89)
    = 121.7 + 26.017110 = 147.717110."""
    assert cb.jsc_65829(100.0, 30.0, 20.0, 5.0, 10.0) == pytest.approx(147.717110, abs=1e-6)


def test_titan_iv_eq_4_by_hand():
    """M_STEL 100, gust 30, buffet 20, dispersions 10:
    100 + 10 + 0.415*20 + sqrt(20^2 + 11.7^2 + 10^2) = 118.3 + sqrt(636.89) = 118.3 + 25.236680
    = 143.536680."""
    assert cb.titan_iv(100.0, 30.0, 20.0, 10.0) == pytest.approx(143.536680, abs=1e-6)


def test_lateral_combination_uses_the_static_magnitude_and_axial_bounds():
    """A negative STEL moment combines by its magnitude; the axial bounds are STEL + mean TO
    plus and minus the oscillation (eq. 3 with no gust or buffet)."""
    assert cb.combine_lateral("jsc_65829", -100.0, 30.0, 20.0) == pytest.approx(
        cb.jsc_65829(100.0, 30.0, 20.0))
    assert cb.combine_lateral("titan_iv", -100.0, 30.0, 20.0, 0.1) == pytest.approx(143.536680,
                                                                                   abs=1e-6)
    hi, lo = cb.combine_axial("jsc_65829", 1000.0, 20.0, 50.0)
    assert (hi, lo) == (pytest.approx(1070.0), pytest.approx(970.0))


def test_uncertainty_factor_defaults_are_table_1():
    """Reference 002 Table 1: maneuvering 1.5, STEL 1.25, gust 1.3, buffet loads 1.2, buffet
    acceleration 1.5; and the user can override them."""
    uf = UncertaintyFactors()
    assert (uf.maneuvering, uf.stel, uf.gust, uf.buffet_loads, uf.buffet_acceleration) == (
        1.5, 1.25, 1.3, 1.2, 1.5)
    assert UncertaintyFactors(gust=1.5).gust == 1.5


def test_indicator_and_margin_by_hand():
    """Allowables at x = 1 m, linear between 0 and 2 m: compression 1000 -> 2000 N gives 1500;
    equivalent axial 1000 N, R = 0.5 m. Loads 300 N compression, 100 N m: axial ratio 0.2,
    P + 2M/R = 300 + 400 = 700 -> 0.7 (governs); MS = 1/0.7 - 1 = 0.428571."""
    allow = allowables_at(Allowables(station_m=[0.0, 2.0], axial_compression_N=[1000, 2000],
                                     equivalent_axial_N=[1000, 1000], radius_m=[0.5, 0.5]),
                          np.array([1.0, 3.0]))
    ind = indicator(allow, np.array([300.0, 300.0]), np.array([0.0, 0.0]),
                    np.array([-100.0, 100.0]))
    assert ind.value[0] == pytest.approx(0.7)
    assert np.isnan(ind.value[1]) and ind.kind[1] == -1  # outside the allowables: unchecked
    assert margin_of_safety(ind.value[:1])[0] == pytest.approx(1 / 0.7 - 1)


def test_compute_loads_combines_with_the_factors(example_runs):
    """The combined moment of the example is eq. (3) of the factored STEL, worst gust and
    buffet, point by point."""
    scn, traj = example_runs["small_launcher_2stage.json"]
    from engine.loads.run import compute_loads

    res = compute_loads(scn, traj)
    uf = scn.loads.uncertainty
    g = np.take_along_axis(res.gust_bending_Nm, res.critical_gust[None], axis=0)[0]
    expected = cb.jsc_65829(uf.stel * np.abs(res.bending_Nm), uf.gust * g,
                            uf.buffet_loads * res.buffet_bending_Nm)
    assert np.allclose(res.combined_bending_Nm, expected, rtol=1e-12, atol=1e-9)
    assert 0 < res.summary["max_indicator"] < 1 and res.summary["passed"] is True


def test_indicators_above_one_fail_requirements(example_runs):
    """Allowables cut to a third: stations above 1.0 are listed and reported as failed
    verdicts, with the overall load-indicator verdict failed and its margin 1 - max."""
    from engine.loads.run import compute_loads

    scn0, traj = example_runs["small_launcher_2stage.json"]
    data = example("small_launcher_2stage.json")
    allow = data["loads"]["allowables"]
    allow["equivalent_axial_N"] = [v / 3 for v in allow["equivalent_axial_N"]]
    scn = scenario_from_dict(data)
    res = compute_loads(scn, traj)
    s = res.summary
    assert s["max_indicator"] > 1 and s["passed"] is False and s["failed_stations"]
    overall = next(v for v in s["verdicts"] if v["name"] == "load indicator")
    assert overall["passed"] is False
    assert overall["margin"] == pytest.approx(1 - s["max_indicator"])
    failing = [v for v in s["verdicts"] if v["name"].startswith("load indicator at")]
    assert len(failing) == len(s["failed_stations"]) and not any(v["passed"] for v in failing)
    base = compute_loads(scn0, traj).summary["max_indicator"]
    assert s["max_indicator"] == pytest.approx(3 * base, rel=1e-9)


def test_result_files_and_table(example_runs, tmp_path):
    """to_pandas is time x case x station; save writes the Parquet (units in the metadata),
    the indicator table and a JSON summary with the critical station."""
    import pyarrow.parquet as pq

    from engine.loads.run import compute_loads

    scn, traj = example_runs["boosted_3stage.json"]
    res = compute_loads(scn, traj)
    df = res.to_pandas()
    T, S = res.axial_N.shape
    assert len(df) == T * S * (4 + len(res.gust_names))
    assert set(df["case"]) >= {"stel", "combined", "buffet", "thrust oscillation"}
    paths = res.save(tmp_path)
    schema = pq.read_schema(paths["parquet"])
    assert schema.field("bending_Nm").metadata[b"unit"] == b"N*m"
    summary = json.loads(paths["summary"].read_text())
    assert summary["critical"]["station_m"] in res.station_m.tolist()
    assert summary["max_indicator"] == pytest.approx(np.nanmax(res.indicator))
    assert paths["stations"].read_text().splitlines()[0].startswith("station_m,")
