"""Loads figure builders: strict-JSON figure dicts from a loads result's files."""

from __future__ import annotations

import json

import pytest

from contract.jobtypes import JOB_TYPES, resolve
from presentation.figures.loads import (
    TITLE_INDICATOR,
    envelope_vs_station,
    indicator_vs_station,
    loads_figures,
    result_figures,
)
from support.scenarios import small


@pytest.fixture(scope="module")
def loads_result():
    from engine.loads.run import compute_loads
    from engine.simulation.run import simulate
    from engine.spec import scenario_from_dict

    scn = scenario_from_dict(small())
    return compute_loads(scn, simulate(scn))


def test_dashboard_is_strict_json_and_registered(loads_result):
    res = loads_result
    figs = loads_figures(res.table(), res.envelopes(), res.summary)
    assert resolve(JOB_TYPES["loads"].figures[0]) is result_figures
    titles = [t for t, _ in figs]
    assert TITLE_INDICATOR in titles and len(titles) == 9
    for _, fig in figs:
        json.dumps(fig, allow_nan=False)


def test_axial_envelope_draws_the_equivalent_allowable(loads_result):
    fig = envelope_vs_station(loads_result.envelopes(), "axial_N")
    names = [tr["name"] for tr in fig["data"]]
    assert "allowable P + 2M/R" in names and "combined max" in names
    allow = next(tr for tr in fig["data"] if tr["name"] == "allowable P + 2M/R")
    assert max(v for v in allow["y"] if v is not None) == pytest.approx(480.0)  # kN


def test_indicator_bars_turn_red_above_one():
    summary = {"stations": [
        {"station_m": 1.0, "peak_indicator": 0.5, "margin_of_safety": 1.0, "time_s": 10.0,
         "label": "max q", "kind": "bending", "gust_case": "g"},
        {"station_m": 2.0, "peak_indicator": 1.2, "margin_of_safety": -1 / 6, "time_s": 11.0,
         "label": "", "kind": "axial", "gust_case": "g"}]}
    fig = indicator_vs_station(summary)
    colors = fig["data"][0]["marker"]["color"]
    assert colors[0] != colors[1]
    assert any(s.get("y0") == 1.0 for s in fig["layout"].get("shapes", []))
