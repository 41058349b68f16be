"""A Monte Carlo chunk with loads: its part files carry the per-station indicators, so the
merged campaign (service fan-out) has the loads envelope and its report figure."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from engine.montecarlo import merge, run_campaign
from engine.spec import scenario_from_dict
from presentation.figures.montecarlo import TITLE_LOADS
from worker.runners.montecarlo import load_part, save_part, write_campaign

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_parts_with_loads_round_trip_and_merge(tmp_path):
    d = json.loads((EXAMPLES / "small_launcher_2stage.json").read_text())
    disp = json.loads((EXAMPLES / "small_launcher_montecarlo.json").read_text())["dispersions"]
    disp["envelopes"].update(t_max_s=100.0, step_s=5.0)
    d.update(dispersions={**disp, "samples": 4}, simulation={"compiled": False})
    scn = scenario_from_dict(d)
    parts = [load_part(save_part(run_campaign(scn, chunk=c), tmp_path / f"{c[0]}"), scn)
             for c in ((0, 2), (2, 4))]
    whole = run_campaign(scn)
    merged = merge(parts, "fixed")
    assert np.array_equal(merged.station_indicator, whole.station_indicator, equal_nan=True)
    assert np.array_equal(merged.station_m, whole.station_m)
    out = write_campaign(merged, tmp_path / "campaign")
    names = [Path(p).name for p, _ in out.files]
    assert "loads_envelope.parquet" in names
    assert out.summary["loads"]["indicator"]["p99"]
    assert TITLE_LOADS in (tmp_path / "campaign" / "report.html").read_text()
